#include "gantryplan/highlevel/LineInstance.h"

#include <cmath>
#include <limits>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

LineInstance LineInstance::make(std::string name, std::vector<LineTask> tasks, std::vector<std::vector<double>> matrix,
                                int capacityNails, std::optional<LineStart> start) {
    LineInstance in;
    in.name_ = std::move(name);
    auto fail = [&](const std::string& what) { throw InputError("line instance '" + in.name_ + "': " + what); };
    if (tasks.empty()) fail("no tasks");
    if (static_cast<int>(tasks.size()) > maxTasks) fail("more than " + std::to_string(maxTasks) + " tasks");
    if (capacityNails < 1 || capacityNails > InstanceBounds::maxCapacityNails) fail("magazine capacity must be 1..1e9 nails");
    in.nodes_ = static_cast<int>(matrix.size());
    if (in.nodes_ < 2) fail("the matrix needs the storage and at least one line end");
    in.matrix_.reserve(static_cast<size_t>(in.nodes_) * in.nodes_);
    for (size_t i = 0; i < matrix.size(); ++i) {
        if (static_cast<int>(matrix[i].size()) != in.nodes_) fail("matrix row " + std::to_string(i) + " is not " + std::to_string(in.nodes_) + " long");
        for (double c : matrix[i]) {
            if (!std::isfinite(c) || c < 0 || c > InstanceBounds::maxCostMetres) fail("matrix row " + std::to_string(i) + " holds a cost that is not in [0, 1e9]");
            in.matrix_.push_back(c);
        }
    }
    long long total = 0;
    for (size_t t = 0; t < tasks.size(); ++t) {
        const LineTask& task = tasks[t];
        const std::string which = "task " + std::to_string(t + 1);
        if (task.endA < 1 || task.endA >= in.nodes_ || task.endB < 1 || task.endB >= in.nodes_) fail(which + ": an end is not a node 1.." + std::to_string(in.nodes_ - 1));
        if (task.offsets.empty()) fail(which + ": no nails");
        if (task.offsets.front() != 0) fail(which + ": its first nail's offset is not 0");
        for (size_t k = 1; k < task.offsets.size(); ++k)
            if (!(task.offsets[k] >= task.offsets[k - 1]) || !std::isfinite(task.offsets[k]) || task.offsets[k] > InstanceBounds::maxCostMetres)
                fail(which + ": offsets are not finite and nondecreasing");
        if ((task.endA == task.endB) != (task.length() == 0)) fail(which + ": a line of length 0 has one end node, a longer one two");
        total += task.nails();
        if (total > maxNails) fail("more than " + std::to_string(maxNails) + " nails");
    }
    in.tasks_ = std::move(tasks);
    in.totalNails_ = static_cast<int>(total);
    in.capacity_ = capacityNails;
    if ((in.totalNails_ + static_cast<long long>(capacityNails) - 1) / capacityNails > InstanceBounds::maxTours)
        fail("asks for more than " + std::to_string(InstanceBounds::maxTours) + " tours");
    if (start) {
        if (start->magazineNails < 0 || start->magazineNails > capacityNails) fail("the start's magazine is not 0..Q");
        if (static_cast<int>(start->costToNodeMetres.size()) != in.nodes_) fail("the start's costs do not cover every node");
        for (double c : start->costToNodeMetres)
            if (!std::isfinite(c) || c < 0 || c > InstanceBounds::maxCostMetres) fail("a cost from the start is not in [0, 1e9]");
    }
    in.start_ = std::move(start);
    return in;
}

double LineInstance::along(int t, int from, int to) const {
    const LineTask& l = task(t);
    return std::abs(l.offsets[static_cast<size_t>(to)] - l.offsets[static_cast<size_t>(from)]);
}

LineRoute LineInstance::route(const LinePlace& from, const LinePlace& to) const {
    struct Exit {
        int node;
        double along;
    };
    auto exits = [&](const LinePlace& p, Exit out[2]) {
        if (p.task <= 0) {
            out[0] = {0, 0};
            return 1;
        }
        const LineTask& l = task(p.task);
        const double s = l.offsets[static_cast<size_t>(p.station)];
        out[0] = {l.endA, s};
        if (l.endA == l.endB) return 1;
        out[1] = {l.endB, l.length() - s};
        return 2;
    };
    Exit a[2], b[2];
    const int na = exits(from, a), nb = exits(to, b);
    LineRoute best;
    best.metres = std::numeric_limits<double>::infinity();
    if (from.task > 0 && from.task == to.task) best = {along(from.task, from.station, to.station), 0, 0, true};
    for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j) {
            const double c = a[i].along + (from.task < 0 ? startCost(b[j].node) : cost(a[i].node, b[j].node)) + b[j].along;
            if (c < best.metres - 1e-12) best = {c, a[i].node, b[j].node, false};
        }
    if (from.task < 0) best.fromNode = -1;
    return best;
}

std::vector<int> visitStations(const LineInstance& in, int task, int station, int nails, bool reversed) {
    if (task < 1 || task > in.numTasks()) throw InputError("a visit names task " + std::to_string(task) + "; there are 1.." + std::to_string(in.numTasks()));
    const int m = in.task(task).nails();
    const long long last = reversed ? static_cast<long long>(station) - nails + 1 : static_cast<long long>(station) + nails - 1;
    if (nails < 1 || station < 0 || station >= m || last < 0 || last >= m)
        throw InputError("a visit of task " + std::to_string(task) + " sets nails " + std::to_string(station) + ".." + std::to_string(last) +
                         " of its 0.." + std::to_string(m - 1));
    std::vector<int> out;
    for (int k = 0; k < nails; ++k) out.push_back(reversed ? station - k : station + k);
    return out;
}

}  // namespace gantryplan
