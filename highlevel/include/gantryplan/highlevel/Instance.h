#pragma once
// The one SDVRP instance type: a storage location (depot, node 0) and n connection tasks
// (nodes 1..n), integer nail demands, an integer magazine capacity Q (nails), and a dense
// travel-cost matrix in metres. Solvers read cost only from the matrix; coordinates are optional
// and used by coordinate-based models and pictures. Immutable once built; every factory validates.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/core/Point3.h"
#include "gantryplan/highlevel/StartState.h"

namespace gantryplan {

// What an instance may ask of the solvers, so that every one of them (and CBC inside the exact
// solver) only ever sees numbers it handles and work that is bounded: every factory refuses an
// instance outside these (docs/formats.md, "Bounds").
struct InstanceBounds {
    static constexpr int maxTasks = 5000;                      // the matrix is (n+1)^2 doubles
    static constexpr long long maxCapacityNails = 1000000000;  // Q
    static constexpr long long maxDemandNails = 1000000000;    // per task and in total
    static constexpr long long maxTours = 10000;               // ceil(total demand / Q): bounds the visits
    static constexpr double maxCostMetres = 1e9;               // every matrix entry, finite and >= 0
    static constexpr double maxCoordinateMetres = 1e8;         // |x|, |y|, |z| of every node
};

// How a matrix was derived from coordinates. DIMACS/TSPLIB use round-half-away-from-zero.
enum class DistanceRounding { None, Nearest };

class Instance {
public:
    // Euclidean matrix from coordinates (node 0 = depot). `dimensions` is 2 (x, y; z ignored) or 3.
    static Instance fromCoordinates(std::string name, std::vector<Point3> nodes, std::vector<int> taskDemandsNails,
                                    int capacityNails, int dimensions = 2, DistanceRounding rounding = DistanceRounding::None);
    // Explicit matrix, (n+1)x(n+1), row-major `matrix[from][to]`. Coordinates may be empty.
    static Instance fromMatrix(std::string name, std::vector<std::vector<double>> costMatrixMetres,
                               std::vector<int> taskDemandsNails, int capacityNails, std::vector<Point3> nodes = {},
                               int dimensions = 2, std::string costSource = "matrix");

    // Same tasks and geometry, another cost matrix (e.g. a path-cost matrix from a workcell).
    Instance withCostMatrix(std::vector<std::vector<double>> costMatrixMetres, std::string costSource) const;
    Instance withCapacity(int capacityNails) const;
    Instance withMetadata(std::map<std::string, std::string> metadata) const;
    // The same instance with x and y swapped in every coordinate and the start's position: a
    // reflection, so the matrix, the Euclidean distances and every solution stay valid.
    Instance withAxesSwapped() const;
    // The same instance continued from `start` (StartState.h): its first tour begins there with
    // start.magazineNails (0..Q). InputError when the start does not fit the instance.
    Instance withStart(StartState start) const;

    const std::string& name() const { return name_; }
    int numTasks() const { return static_cast<int>(demands_.size()) - 1; }
    int numNodes() const { return static_cast<int>(demands_.size()); }
    int capacity() const { return capacity_; }
    int demand(int node) const { return demands_[node]; }  // node 0 (depot) has demand 0
    const std::vector<int>& demands() const { return demands_; }
    int totalDemand() const { return totalDemand_; }
    double cost(int from, int to) const { return matrix_[static_cast<size_t>(from) * numNodes() + to]; }
    const std::vector<double>& flatMatrix() const { return matrix_; }
    std::vector<std::vector<double>> matrixRows() const;

    bool hasCoordinates() const { return !nodes_.empty(); }
    const std::vector<Point3>& coordinates() const { return nodes_; }
    int dimensions() const { return dimensions_; }
    // "euclidean", "euclidean-rounded", or the builder that produced an explicit matrix.
    const std::string& costSource() const { return costSource_; }
    bool isEuclideanFromCoordinates() const { return euclidean_; }
    DistanceRounding rounding() const { return rounding_; }
    const std::map<std::string, std::string>& metadata() const { return metadata_; }
    // Lower bound on the number of tours: ceil(total demand / Q).
    int minimumTours() const { return (totalDemand_ + capacity_ - 1) / capacity_; }

    bool hasStart() const { return start_.has_value(); }
    const StartState& start() const;  // InternalError without a start
    // Nails the first tour may carry: the start's magazine, or Q.
    int firstTourCapacity() const { return start_ ? start_->magazineNails : capacity_; }
    double startCost(int node) const { return start().costToNodeMetres[static_cast<size_t>(node)]; }
    // True when no cost exceeds the cost of going through an intermediate node (within 1e-9 relative).
    bool satisfiesTriangleInequality() const;

private:
    Instance() = default;
    void validate();              // throws InputError naming the instance; both of:
    void validateSizes();         // capacity, task count, demands, tours, coordinates; computes totalDemand_
    void validateMatrix() const;  // every cost finite and within InstanceBounds

    std::string name_;
    std::vector<int> demands_;
    int capacity_ = 0;
    int totalDemand_ = 0;
    std::vector<double> matrix_;
    std::vector<Point3> nodes_;
    int dimensions_ = 2;
    bool euclidean_ = false;
    DistanceRounding rounding_ = DistanceRounding::None;
    std::string costSource_;
    std::map<std::string, std::string> metadata_;
    std::optional<StartState> start_;
};

// Round half away from zero (the DIMACS/TSPLIB "nint" convention for non-negative distances).
double roundHalfAwayFromZero(double value);

}  // namespace gantryplan
