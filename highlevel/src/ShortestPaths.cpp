#include "highlevel/ShortestPaths.h"

namespace gantryplan {

ShortestPaths::ShortestPaths(const Instance& instance)
    : n_(instance.numNodes()), dist_(instance.flatMatrix()), next_(static_cast<size_t>(n_) * n_), closed_(instance) {
    for (int i = 0; i < n_; ++i)
        for (int j = 0; j < n_; ++j) next_[static_cast<size_t>(i) * n_ + j] = j;
    for (int k = 0; k < n_; ++k)
        for (int i = 0; i < n_; ++i) {
            const double dik = dist_[static_cast<size_t>(i) * n_ + k];
            for (int j = 0; j < n_; ++j) {
                double& dij = dist_[static_cast<size_t>(i) * n_ + j];
                // Relative tolerance: floating-point noise in a metric matrix must not create detours.
                if (dik + dist_[static_cast<size_t>(k) * n_ + j] < dij - 1e-12 * (1.0 + dij)) {
                    dij = dik + dist_[static_cast<size_t>(k) * n_ + j];
                    next_[static_cast<size_t>(i) * n_ + j] = next_[static_cast<size_t>(i) * n_ + k];
                    changed_ = true;
                }
            }
        }
    if (changed_) {
        std::vector<std::vector<double>> rows(n_, std::vector<double>(n_));
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < n_; ++j) rows[i][j] = cost(i, j);
        closed_ = instance.withCostMatrix(std::move(rows), instance.costSource() + "+closure");
    }
}

std::vector<int> ShortestPaths::intermediates(int from, int to) const {
    std::vector<int> out;
    int at = from;
    while (at != to) {
        at = next_[static_cast<size_t>(at) * n_ + to];
        if (at != to) out.push_back(at);
    }
    return out;
}

std::vector<Tour> ShortestPaths::expandTour(const Tour& tour) const {
    std::vector<Tour> out(1);
    int at = 0;
    auto walkTo = [&](int to) {
        for (int via : intermediates(at, to)) {
            if (via == 0) {
                if (!out.back().visits.empty()) out.emplace_back();
            } else {
                out.back().visits.push_back(Visit::passingThrough(via));
            }
        }
        at = to;
    };
    for (const Visit& v : tour.visits) {
        walkTo(v.task);
        out.back().visits.push_back(v);
    }
    walkTo(0);
    // Shortest paths are simple (strict improvement in Floyd–Warshall), so a piece between two
    // depot passes always delivers; the filter only guards the degenerate zero-cost case.
    std::vector<Tour> kept;
    for (Tour& t : out) {
        bool delivers = false;
        for (const Visit& v : t.visits) delivers |= !v.passThrough;
        if (delivers) kept.push_back(std::move(t));
    }
    return kept;
}

Solution ShortestPaths::expand(const Solution& solution) const {
    if (!changed_) return solution;
    Solution out;
    for (const Tour& t : solution.tours)
        for (Tour& piece : expandTour(t)) out.tours.push_back(std::move(piece));
    return out;
}

}  // namespace gantryplan
