#pragma once
// Optimal depot-to-depot tour cost of every subset of up to 20 customers (Held–Karp dynamic
// programme), with tour recovery. Used by the exact solver; needs a metric matrix for the
// "visit exactly S" costs to equal "visit at least S".
#include <cstdint>
#include <vector>

#include "highlevel/Instance.h"

namespace gantryplan {

class SubsetTsp {
public:
    static constexpr int kMaxCustomers = 20;

    // `customers`: node ids (1..n) of the instance, at most kMaxCustomers.
    SubsetTsp(const Instance& instance, std::vector<int> customers);

    int size() const { return m_; }
    double tourCost(std::uint32_t subset) const { return tour_[subset]; }
    const std::vector<double>& tourCosts() const { return tour_; }
    // Node ids of `subset` in an optimal visiting order (depot implicit at both ends).
    std::vector<int> tourOrder(std::uint32_t subset) const;

private:
    const Instance& instance_;
    std::vector<int> customers_;
    int m_;
    std::vector<double> path_;  // path_[S * m + j]: depot -> all of S, ending at j
    std::vector<double> tour_;
};

}  // namespace gantryplan
