#include "gantryplan/highlevel/ShortestPaths.h"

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
    std::optional<StartState> closedStart;
    if (instance.hasStart()) {
        closedStart = instance.start();
        std::vector<double>& fromStart = closedStart->costToNodeMetres;
        const std::vector<double> direct = fromStart;
        startVia_.resize(static_cast<size_t>(n_));
        for (int j = 0; j < n_; ++j) {
            startVia_[static_cast<size_t>(j)] = j;
            for (int k = 0; k < n_; ++k) {
                const double via = direct[static_cast<size_t>(k)] + cost(k, j);
                if (via < fromStart[static_cast<size_t>(j)] - 1e-12 * (1.0 + fromStart[static_cast<size_t>(j)])) {
                    fromStart[static_cast<size_t>(j)] = via;
                    startVia_[static_cast<size_t>(j)] = k;
                    changed_ = true;
                }
            }
        }
    }
    if (changed_) {
        std::vector<std::vector<double>> rows(n_, std::vector<double>(n_));
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < n_; ++j) rows[i][j] = cost(i, j);
        closed_ = instance.withCostMatrix(std::move(rows), instance.costSource() + "+closure");
        if (closedStart) closed_ = closed_.withStart(*closedStart);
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

std::vector<Tour> ShortestPaths::expandTour(const Tour& tour, bool fromStart) const {
    std::vector<Tour> out(1);
    int at = 0;
    bool atStart = fromStart;
    auto walkTo = [&](int to) {
        std::vector<int> hops;
        if (atStart) {
            // Straight to the node the start's cheapest way enters, then the closed path from there.
            atStart = false;
            const int entry = startVia_.at(static_cast<size_t>(to));
            if (entry != to) {
                hops.push_back(entry);
                for (int via : intermediates(entry, to)) hops.push_back(via);
            }
        } else {
            hops = intermediates(at, to);
        }
        for (int via : hops) {
            if (via == 0) {
                // The piece from the start ends at the depot even when it delivered nothing.
                if (!out.back().visits.empty() || (fromStart && out.size() == 1)) out.emplace_back();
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
    // A tour from the start keeps its first piece whatever it delivers: it is the way home.
    std::vector<Tour> kept;
    for (size_t k = 0; k < out.size(); ++k) {
        bool delivers = false;
        for (const Visit& v : out[k].visits) delivers |= !v.passThrough;
        if (delivers || (fromStart && k == 0)) kept.push_back(std::move(out[k]));
    }
    return kept;
}

Solution ShortestPaths::expand(const Solution& solution) const {
    if (!changed_) return solution;
    Solution out;
    for (size_t k = 0; k < solution.tours.size(); ++k)
        for (Tour& piece : expandTour(solution.tours[k], k == 0 && closed_.hasStart())) out.tours.push_back(std::move(piece));
    return out;
}

}  // namespace gantryplan
