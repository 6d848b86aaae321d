#pragma once
// The descent and the kick the line solvers share (LineLocalSearch.cpp, LineGeneticSolver.cpp):
// internal to highlevel, one definition of the moves on pass sequences.
#include <algorithm>
#include <limits>
#include <vector>

#include "gantryplan/core/Random.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/LineSolvers.h"

namespace gantryplan::passdescent {

inline bool flips(const LineInstance& in, const PassStep& s) { return in.task(s.task).endA != in.task(s.task).endB; }

inline void flipAll(const LineInstance& in, PassOrder& order, int lo, int hi) {
    for (int k = lo; k <= hi; ++k)
        if (flips(in, order[static_cast<size_t>(k)])) order[static_cast<size_t>(k)].reversed = !order[static_cast<size_t>(k)].reversed;
}

// Each line's nearest other lines, by the cheapest move between their ends: the only lines a move
// tries to make it a neighbour of (moves next to far lines are rarely cheaper).
inline std::vector<std::vector<int>> nearestLines(const LineInstance& in, int count) {
    const int n = in.numTasks();
    std::vector<std::vector<int>> out(static_cast<size_t>(n) + 1);
    for (int a = 1; a <= n; ++a) {
        std::vector<std::pair<double, int>> by;
        const LineTask& la = in.task(a);
        for (int b = 1; b <= n; ++b) {
            if (b == a) continue;
            const LineTask& lb = in.task(b);
            by.push_back({std::min({in.cost(la.endA, lb.endA), in.cost(la.endA, lb.endB), in.cost(la.endB, lb.endA), in.cost(la.endB, lb.endB)}), b});
        }
        const size_t keep = std::min(by.size(), static_cast<size_t>(count));
        std::partial_sort(by.begin(), by.begin() + static_cast<long>(keep), by.end());
        for (size_t k = 0; k < keep; ++k) out[static_cast<size_t>(a)].push_back(by[k].second);
    }
    return out;
}

class Descent {
public:
    Descent(const PassPricer& pricer, Rng& rng, const Stopwatch& clock, double timeLimit)
        : pricer_(pricer), in_(pricer.instance()), rng_(rng), clock_(clock), timeLimit_(timeLimit), near_(nearestLines(in_, 10)) {
        // The moves between every two line ends, kept when they fit in a modest table (a descent
        // asks for them far more often than it prices a sequence).
        const int n = in_.numTasks();
        if (n > kMaxJoinTable) return;
        const size_t ends = 2 * static_cast<size_t>(n);
        join_.resize(ends * ends);
        for (size_t a = 0; a < ends; ++a)
            for (size_t b = 0; b < ends; ++b) join_[a * ends + b] = in_.travel(exitPlace(a), entryPlace(b));
    }

    // To a local optimum from the lines in `queue` (don't-look bits: a line is looked at again
    // only when a move changed what is next to it): the first of these that lowers the price is
    // made: the line flipped; moved just before or after one of its nearest lines, either way
    // round; the run between it and one of its nearest lines reversed (each line flipped).
    void run(PassOrder& order, double& cost, std::vector<int> queue) {
        const int n = static_cast<int>(order.size());
        std::vector<int> pos(static_cast<size_t>(n) + 1);
        auto place = [&] {
            for (int k = 0; k < n; ++k) pos[static_cast<size_t>(order[static_cast<size_t>(k)].task)] = k;
        };
        place();
        std::vector<char> queued(static_cast<size_t>(n) + 1, 0);
        for (int t : queue) queued[static_cast<size_t>(t)] = 1;
        for (size_t k = queue.size(); k > 1; --k) std::swap(queue[k - 1], queue[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(k) - 1))]);
        auto wake = [&](int position) {
            if (position < 0 || position >= n) return;
            const int t = order[static_cast<size_t>(position)].task;
            if (!queued[static_cast<size_t>(t)]) queued[static_cast<size_t>(t)] = 1, queue.push_back(t);
        };
        PassOrder c;
        while (!queue.empty() && clock_.seconds() < timeLimit_) {
            const int a = queue.back();
            queue.pop_back();
            queued[static_cast<size_t>(a)] = 0;
            int changedLo = -1, changedHi = -1;
            auto accept = [&](int lo, int hi) {
                // Priced with its refills only when it shortens the moves between the lines it
                // changes (the refills move little with a local change; docs/experiments/line-search.md).
                if (joins(c, lo, hi) >= joins(order, lo, hi) - 1e-12) return false;
                const double price = pricer_.cost(c);
                if (!(price < cost - 1e-9)) return false;
                order.swap(c), cost = price, changedLo = lo, changedHi = hi;
                return true;
            };
            const int i = pos[static_cast<size_t>(a)];
            bool moved = false;
            if (flips(in_, order[static_cast<size_t>(i)])) {
                c = order;
                c[static_cast<size_t>(i)].reversed = !c[static_cast<size_t>(i)].reversed;
                moved = accept(i, i);
            }
            for (size_t nb = 0; nb < near_[static_cast<size_t>(a)].size() && !moved; ++nb) {
                const int j = pos[static_cast<size_t>(near_[static_cast<size_t>(a)][nb])];
                // The run reversed so that a and b become neighbours.
                const int runs[2][2] = {{std::min(i, j) + 1, std::max(i, j)}, {std::min(i, j), std::max(i, j) - 1}};
                for (const auto& r : runs) {
                    if (moved || r[0] >= r[1]) continue;
                    c = order;
                    std::reverse(c.begin() + r[0], c.begin() + r[1] + 1);
                    flipAll(in_, c, r[0], r[1]);
                    moved = accept(r[0], r[1]);
                }
                // a moved next to b, either way round.
                for (int side = 0; side < 2 && !moved; ++side)
                    for (int flip = 0; flip < 2 && !moved; ++flip) {
                        if (flip && !flips(in_, order[static_cast<size_t>(i)])) continue;
                        c = order;
                        PassStep s = c[static_cast<size_t>(i)];
                        if (flip) s.reversed = !s.reversed;
                        c.erase(c.begin() + i);
                        int at = j > i ? j - 1 : j;
                        at += side;
                        if (at == i && !flip) continue;
                        c.insert(c.begin() + at, s);
                        moved = accept(std::min(i, at), std::max(i, at));
                    }
            }
            if (!moved) continue;
            place();
            for (int p : {changedLo - 1, changedLo, changedLo + 1, changedHi - 1, changedHi, changedHi + 1}) wake(p);
            wake(pos[static_cast<size_t>(a)]);
        }
    }

    // A kick out of a local optimum: a short run of lines reversed and one line moved a few places;
    // returns the lines whose neighbours changed.
    std::vector<int> kick(PassOrder& order) {
        const int n = static_cast<int>(order.size());
        std::vector<int> touched;
        if (n < 2) return {order[0].task};
        const int length = rng_.uniformInt(2, std::min(n, 8));
        const int lo = rng_.uniformInt(0, n - length), hi = lo + length - 1;
        std::reverse(order.begin() + lo, order.begin() + hi + 1);
        flipAll(in_, order, lo, hi);
        const int from = rng_.uniformInt(0, n - 1);
        const int to = std::clamp(from + rng_.uniformInt(-10, 10), 0, n - 1);
        const PassStep s = order[static_cast<size_t>(from)];
        order.erase(order.begin() + from);
        order.insert(order.begin() + to, s);
        for (int p : {lo - 1, lo, hi, hi + 1, from - 1, from, from + 1, to - 1, to, to + 1})
            if (p >= 0 && p < n) touched.push_back(order[static_cast<size_t>(p)].task);
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        return touched;
    }

private:
    static constexpr int kMaxJoinTable = 1000;  // lines: a table of (2n)^2 costs, 32 MB at most

    // A line's end as the step leaving by it (id 2(t-1) + 1: its last nail) or entering by it.
    LinePlace exitPlace(size_t id) const {
        const int t = static_cast<int>(id / 2) + 1;
        return {t, id % 2 ? in_.task(t).nails() - 1 : 0};
    }
    LinePlace entryPlace(size_t id) const { return exitPlace(id); }
    static size_t exitId(const PassStep& s) { return 2 * static_cast<size_t>(s.task - 1) + (s.reversed ? 0 : 1); }
    static size_t entryId(const PassStep& s) { return 2 * static_cast<size_t>(s.task - 1) + (s.reversed ? 1 : 0); }

    // The moves between consecutive lines k, k + 1 for k in [lo - 1, hi] (from the storage, or the
    // start, before the first; to the storage after the last), refills left out.
    double joins(const PassOrder& order, int lo, int hi) const {
        const int n = static_cast<int>(order.size());
        const LinePlace first = in_.hasStart() ? LinePlace::start() : LinePlace::storage();
        const size_t ends = 2 * static_cast<size_t>(n);
        double sum = 0;
        for (int k = lo - 1; k <= hi; ++k) {
            if (k < 0) sum += in_.travel(first, entryPlace(entryId(order[static_cast<size_t>(k + 1)])));
            else if (k + 1 >= n) sum += in_.travel(exitPlace(exitId(order[static_cast<size_t>(k)])), LinePlace::storage());
            else if (!join_.empty()) sum += join_[exitId(order[static_cast<size_t>(k)]) * ends + entryId(order[static_cast<size_t>(k + 1)])];
            else sum += in_.travel(exitPlace(exitId(order[static_cast<size_t>(k)])), entryPlace(entryId(order[static_cast<size_t>(k + 1)])));
        }
        return sum;
    }

    const PassPricer& pricer_;
    const LineInstance& in_;
    Rng& rng_;
    const Stopwatch& clock_;
    double timeLimit_;
    std::vector<std::vector<int>> near_;
    std::vector<double> join_;  // [exit end][entry end], or empty
};


// The result of a search that ended on `best`: its solution with the refills placed best.
inline SolveResult searchResult(const PassPricer& pricer, const PassOrder& best, double cost, const char* solver, long long iterations,
                                const Stopwatch& clock, double timeLimit) {
    SolveResult result;
    result.solution = pricer.split(best);
    result.cost = cost;
    result.stats.solver = solver;
    result.stats.status = SolveStatus::Feasible;
    result.stats.hitTimeLimit = clock.seconds() >= timeLimit;
    result.stats.iterations = iterations;
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan::passdescent
