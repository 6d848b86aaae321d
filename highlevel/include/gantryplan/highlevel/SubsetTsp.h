#pragma once
// Optimal depot-to-depot tour cost of every subset of up to 20 customers (Held–Karp dynamic
// programme), with tour recovery. Used by the exact solver; needs a metric matrix for the
// "visit exactly S" costs to equal "visit at least S". Optionally the tours leave from another
// origin instead (a start state's first tour) and still end at the depot.
#include <cstdint>
#include <vector>

#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

class SubsetTsp {
public:
    static constexpr int kMaxCustomers = 20;

    // `customers`: node ids (1..n) of the instance, at most kMaxCustomers. `costFromOrigin`, when
    // given, holds the cost from the tours' origin to every node 0..n (else the origin is the depot).
    SubsetTsp(const Instance& instance, std::vector<int> customers, const std::vector<double>* costFromOrigin = nullptr);

    int size() const { return m_; }
    double tourCost(std::uint32_t subset) const { return tour_[subset]; }
    const std::vector<double>& tourCosts() const { return tour_; }
    // Node ids of `subset` in an optimal visiting order (depot implicit at both ends).
    std::vector<int> tourOrder(std::uint32_t subset) const;

private:
    const Instance& instance_;
    std::vector<int> customers_;
    int m_;
    std::vector<double> path_;  // path_[S * m + j]: origin -> all of S, ending at j
    std::vector<double> tour_;
};

}  // namespace gantryplan
