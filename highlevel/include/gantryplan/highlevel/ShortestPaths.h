#pragma once
// Metric closure of an instance's matrix (Floyd–Warshall) with path recovery. Solvers that assume
// the triangle inequality work on closedInstance(); expandTour() turns a tour on the closure back
// into tours on the original matrix with identical cost, inserting pass-through visits (and
// splitting the tour where the shortest path runs through the depot). A start state's costs are
// closed too: the cheapest way from the start to a node may run through other nodes.
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

class ShortestPaths {
public:
    explicit ShortestPaths(const Instance& instance);

    double cost(int from, int to) const { return dist_[static_cast<size_t>(from) * n_ + to]; }
    // Nodes strictly between `from` and `to` on a shortest path.
    std::vector<int> intermediates(int from, int to) const;
    bool changedAnything() const { return changed_; }
    // The instance with the closed matrix (the original instance when it was already metric).
    const Instance& closedInstance() const { return closed_; }
    // Tours on the original matrix; `fromStart`: the tour leaves from the start state (its first
    // piece is then kept even when it delivers nothing).
    std::vector<Tour> expandTour(const Tour& tour, bool fromStart = false) const;
    Solution expand(const Solution& solution) const;

private:
    int n_;
    std::vector<double> dist_;
    std::vector<int> next_;      // next hop from i towards j
    std::vector<int> startVia_;  // the node the start's cheapest way to j goes to directly
    bool changed_ = false;
    Instance closed_;
};

}  // namespace gantryplan
