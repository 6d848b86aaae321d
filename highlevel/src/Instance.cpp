#include "gantryplan/highlevel/Instance.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
InputError instanceError(const std::string& name, const std::string& what) {
    return InputError("instance '" + name + "': " + what);
}

std::string formatNumber(double value) {
    std::ostringstream os;
    os << value;
    return os.str();
}

std::vector<int> withDepotDemand(const std::vector<int>& taskDemands) {
    std::vector<int> demands;
    demands.reserve(taskDemands.size() + 1);
    demands.push_back(0);
    demands.insert(demands.end(), taskDemands.begin(), taskDemands.end());
    return demands;
}
}  // namespace

double roundHalfAwayFromZero(double value) { return std::round(value); }

Instance Instance::fromCoordinates(std::string name, std::vector<Point3> nodes,
                                   std::vector<int> taskDemandsNails, int capacityNails,
                                   int dimensions, DistanceRounding rounding) {
    Instance inst;
    inst.name_ = std::move(name);
    inst.demands_ = withDepotDemand(taskDemandsNails);
    inst.capacity_ = capacityNails;
    inst.dimensions_ = dimensions;
    inst.euclidean_ = true;
    inst.rounding_ = rounding;
    inst.costSource_ = rounding == DistanceRounding::Nearest ? "euclidean-rounded" : "euclidean";
    if (dimensions != 2 && dimensions != 3)
        throw instanceError(inst.name_, "coordinate dimensions must be 2 or 3");
    if (nodes.size() != inst.demands_.size()) {
        std::ostringstream os;
        os << "expected " << inst.demands_.size() << " node coordinates (depot + " << taskDemandsNails.size()
           << " tasks), got " << nodes.size();
        throw instanceError(inst.name_, os.str());
    }
    inst.nodes_ = std::move(nodes);
    inst.validateSizes();  // before the (n+1)^2 matrix is allocated
    const size_t count = inst.nodes_.size();
    inst.matrix_.assign(count * count, 0.0);
    for (size_t i = 0; i < count; ++i)
        for (size_t j = 0; j < count; ++j) {
            double d = euclideanDistance(inst.nodes_[i], inst.nodes_[j], dimensions);
            if (rounding == DistanceRounding::Nearest) d = roundHalfAwayFromZero(d);
            inst.matrix_[i * count + j] = d;
        }
    inst.validate();
    return inst;
}

Instance Instance::fromMatrix(std::string name, std::vector<std::vector<double>> costMatrixMetres,
                              std::vector<int> taskDemandsNails, int capacityNails,
                              std::vector<Point3> nodes, int dimensions, std::string costSource) {
    Instance inst;
    inst.name_ = std::move(name);
    inst.demands_ = withDepotDemand(taskDemandsNails);
    inst.capacity_ = capacityNails;
    inst.dimensions_ = dimensions;
    inst.costSource_ = std::move(costSource);
    const size_t count = inst.demands_.size();
    if (costMatrixMetres.size() != count) {
        std::ostringstream os;
        os << "cost matrix has " << costMatrixMetres.size() << " rows, expected " << count
           << " (depot + " << taskDemandsNails.size() << " tasks)";
        throw instanceError(inst.name_, os.str());
    }
    inst.matrix_.reserve(count * count);
    for (size_t i = 0; i < count; ++i) {
        if (costMatrixMetres[i].size() != count)
            throw instanceError(inst.name_, "cost matrix is not square: row " + std::to_string(i) + " has " +
                                                std::to_string(costMatrixMetres[i].size()) + " entries, expected " +
                                                std::to_string(count));
        inst.matrix_.insert(inst.matrix_.end(), costMatrixMetres[i].begin(), costMatrixMetres[i].end());
    }
    if (!nodes.empty()) {
        if (nodes.size() != count)
            throw instanceError(inst.name_, "expected " + std::to_string(count) + " node coordinates, got " +
                                                std::to_string(nodes.size()));
    }
    inst.nodes_ = std::move(nodes);
    inst.validate();
    return inst;
}

void Instance::validate() {
    validateSizes();
    validateMatrix();
}

void Instance::validateSizes() {
    using B = InstanceBounds;
    if (capacity_ <= 0 || capacity_ > B::maxCapacityNails)
        throw instanceError(name_, "capacity must be 1.." + std::to_string(B::maxCapacityNails) + " nails (got " +
                                       std::to_string(capacity_) + ")");
    if (demands_.size() < 2) throw instanceError(name_, "needs at least one task");
    if (demands_.size() - 1 > static_cast<size_t>(B::maxTasks))
        throw instanceError(name_, "has " + std::to_string(demands_.size() - 1) + " tasks, at most " +
                                       std::to_string(B::maxTasks) + " are supported");
    long long total = 0;
    for (size_t i = 1; i < demands_.size(); ++i) {
        if (demands_[i] < 0)
            throw instanceError(name_, "task " + std::to_string(i) + " has negative demand " + std::to_string(demands_[i]));
        total += demands_[i];
        if (total > B::maxDemandNails)
            throw instanceError(name_, "total demand exceeds " + std::to_string(B::maxDemandNails) + " nails");
    }
    const long long tours = (total + capacity_ - 1) / capacity_;
    if (tours > B::maxTours)
        throw instanceError(name_, "needs at least " + std::to_string(tours) + " tours (total demand " + std::to_string(total) +
                                       " / capacity " + std::to_string(capacity_) + "), at most " +
                                       std::to_string(B::maxTours) + " are supported");
    for (size_t i = 0; i < nodes_.size(); ++i)
        for (double c : {nodes_[i].x, nodes_[i].y, nodes_[i].z})
            if (!(std::fabs(c) <= B::maxCoordinateMetres))
                throw instanceError(name_, "coordinate of node " + std::to_string(i) + " is " + formatNumber(c) +
                                               ", must be finite and within +-" + formatNumber(B::maxCoordinateMetres) + " m");
    totalDemand_ = static_cast<int>(total);
}

void Instance::validateMatrix() const {
    using B = InstanceBounds;
    const size_t count = demands_.size();
    for (size_t i = 0; i < count; ++i)
        for (size_t j = 0; j < count; ++j) {
            const double c = matrix_[i * count + j];
            if (!(c >= 0 && c <= B::maxCostMetres))
                throw instanceError(name_, "cost(" + std::to_string(i) + "," + std::to_string(j) + ") is " + formatNumber(c) +
                                               ", must be finite, >= 0 and <= " + formatNumber(B::maxCostMetres) + " m");
        }
}

Instance Instance::withCostMatrix(std::vector<std::vector<double>> costMatrixMetres, std::string costSource) const {
    std::vector<int> tasks(demands_.begin() + 1, demands_.end());
    Instance inst = fromMatrix(name_, std::move(costMatrixMetres), std::move(tasks), capacity_, nodes_, dimensions_,
                               std::move(costSource));
    inst.metadata_ = metadata_;
    inst.start_ = start_;  // the start's own costs stay; ShortestPaths closes them with the matrix
    return inst;
}

Instance Instance::withCapacity(int capacityNails) const {
    Instance inst = *this;
    inst.capacity_ = capacityNails;
    inst.validate();
    if (inst.start_ && inst.start_->magazineNails > capacityNails)
        throw instanceError(name_, "the start's magazine holds " + std::to_string(inst.start_->magazineNails) +
                                       " nails, more than the capacity " + std::to_string(capacityNails));
    return inst;
}

Instance Instance::withStart(StartState start) const {
    if (start.magazineNails < 0 || start.magazineNails > capacity_)
        throw instanceError(name_, "the start's magazine holds " + std::to_string(start.magazineNails) +
                                       " nails, outside 0.." + std::to_string(capacity_));
    if (start.costToNodeMetres.size() != demands_.size())
        throw instanceError(name_, "the start has " + std::to_string(start.costToNodeMetres.size()) +
                                       " costs, expected one per node (" + std::to_string(demands_.size()) + ")");
    for (size_t j = 0; j < start.costToNodeMetres.size(); ++j) {
        const double c = start.costToNodeMetres[j];
        if (!std::isfinite(c) || c < 0)
            throw instanceError(name_, "cost(start," + std::to_string(j) + ") must be finite and non-negative");
    }
    if (start.position && (!std::isfinite(start.position->x) || !std::isfinite(start.position->y) ||
                           !std::isfinite(start.position->z)))
        throw instanceError(name_, "the start's position is not finite");
    Instance inst = *this;
    inst.start_ = std::move(start);
    return inst;
}

const StartState& Instance::start() const {
    if (!start_) throw InternalError("instance '" + name_ + "' has no start state");
    return *start_;
}

Instance Instance::withMetadata(std::map<std::string, std::string> metadata) const {
    Instance inst = *this;
    inst.metadata_ = std::move(metadata);
    return inst;
}

Instance Instance::withAxesSwapped() const {
    Instance inst = *this;
    for (Point3& p : inst.nodes_) std::swap(p.x, p.y);
    if (inst.start_ && inst.start_->position) std::swap(inst.start_->position->x, inst.start_->position->y);
    return inst;
}

std::vector<std::vector<double>> Instance::matrixRows() const {
    const int count = numNodes();
    std::vector<std::vector<double>> rows(count, std::vector<double>(count));
    for (int i = 0; i < count; ++i)
        for (int j = 0; j < count; ++j) rows[i][j] = cost(i, j);
    return rows;
}

bool Instance::satisfiesTriangleInequality() const {
    const int count = numNodes();
    for (int i = 0; i < count; ++i)
        for (int j = 0; j < count; ++j)
            for (int k = 0; k < count; ++k)
                if (cost(i, j) > cost(i, k) + cost(k, j) + 1e-9 * (1.0 + cost(i, j))) return false;
    return true;
}

}  // namespace gantryplan
