#include <algorithm>
#include <cmath>

#include "PassDescent.h"
#include "gantryplan/highlevel/LineSolvers.h"

namespace gantryplan {

using namespace passdescent;

namespace {
constexpr int kPopulation = 10;
constexpr int kDefaultChildren = 40;

// Order crossover: the run [lo, hi] of `a` kept where it is, the other positions filled with the
// rest of the lines in `b`'s order and directions.
PassOrder crossover(const PassOrder& a, const PassOrder& b, int lo, int hi, int tasks) {
    std::vector<char> kept(static_cast<size_t>(tasks) + 1, 0);
    for (int k = lo; k <= hi; ++k) kept[static_cast<size_t>(a[static_cast<size_t>(k)].task)] = 1;
    PassOrder child(a.size());
    size_t from = 0;
    for (int k = 0; k < static_cast<int>(a.size()); ++k) {
        if (k >= lo && k <= hi) {
            child[static_cast<size_t>(k)] = a[static_cast<size_t>(k)];
            continue;
        }
        while (kept[static_cast<size_t>(b[from].task)]) ++from;
        child[static_cast<size_t>(k)] = b[from++];
    }
    return child;
}
}  // namespace

// A memetic genetic algorithm over pass sequences: a population of sequences, each descended to a
// local optimum (the ls descent); a child of two parents picked by tournament (order crossover) is
// descended and takes the place of the worst member when it is cheaper than that and unlike every
// member. It stops after `iterationLimit` children (default 40) or at the time limit.
SolveResult solveLinesGenetically(const LineInstance& in, const SolveOptions& options) {
    Stopwatch clock;
    const PassPricer pricer(in);
    const double timeLimit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 1e18;
    Rng rng(options.seed);
    Descent descent(pricer, rng, clock, timeLimit);
    std::vector<int> all;
    for (int t = 1; t <= in.numTasks(); ++t) all.push_back(t);
    std::vector<PassOrder> members;
    std::vector<double> costs;
    const PassOrder start = options.warmStart ? passOrderOf(in, *options.warmStart) : nearestNeighbourOrder(in);
    for (int m = 0; m < kPopulation && clock.seconds() < timeLimit; ++m) {
        PassOrder order = start;
        for (int kick = 0; kick < 3 * m; ++kick) descent.kick(order);
        double cost = pricer.cost(order);
        descent.run(order, cost, all);
        members.push_back(std::move(order)), costs.push_back(cost);
    }
    const long long children = options.iterationLimit > 0 ? options.iterationLimit : kDefaultChildren;
    const int n = in.numTasks(), size = static_cast<int>(members.size());
    long long made = 0;
    auto tournament = [&] {
        const int a = rng.uniformInt(0, size - 1), b = rng.uniformInt(0, size - 1);
        return costs[static_cast<size_t>(a)] <= costs[static_cast<size_t>(b)] ? a : b;
    };
    for (; made < children && size >= 2 && n >= 2 && clock.seconds() < timeLimit; ++made) {
        const int p = tournament();
        int q = tournament();
        if (q == p) q = (p + 1) % size;
        int lo = rng.uniformInt(0, n - 1), hi = rng.uniformInt(0, n - 1);
        if (lo > hi) std::swap(lo, hi);
        PassOrder child = crossover(members[static_cast<size_t>(p)], members[static_cast<size_t>(q)], lo, hi, n);
        double cost = pricer.cost(child);
        descent.run(child, cost, all);
        const auto worst = std::max_element(costs.begin(), costs.end()) - costs.begin();
        const bool alike = std::any_of(costs.begin(), costs.end(), [&](double c) { return std::abs(c - cost) < 1e-9; });
        if (cost < costs[static_cast<size_t>(worst)] - 1e-9 && !alike) members[static_cast<size_t>(worst)] = std::move(child), costs[static_cast<size_t>(worst)] = cost;
    }
    const auto best = std::min_element(costs.begin(), costs.end()) - costs.begin();
    return searchResult(pricer, members[static_cast<size_t>(best)], costs[static_cast<size_t>(best)], "ga", made, clock, timeLimit);
}

}  // namespace gantryplan
