#include "gantryplan/highlevel/GeneticSolver.h"

#include <algorithm>
#include <numeric>

#include "gantryplan/core/Random.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/ShortestPaths.h"

namespace gantryplan {

namespace {
using Chromosome = std::vector<int>;

// A continued plan (StartState.h) spends the nails left in the magazine first: its first tour
// leaves from the start and ends when they are used up (at once when there are none).
Solution decode(const Instance& g, const Chromosome& order) {
    Solution sol;
    Tour tour;
    bool first = g.hasStart();
    int magazine = g.firstTourCapacity();
    auto closeTour = [&] {
        sol.tours.push_back(std::move(tour));
        tour = Tour{};
        magazine = g.capacity();
        first = false;
    };
    if (magazine == 0) closeTour();
    for (int task : order) {
        int remaining = g.demand(task);
        while (remaining > 0) {
            const int nails = std::min(remaining, magazine);
            tour.visits.push_back(Visit::delivery(task, nails));
            remaining -= nails;
            magazine -= nails;
            if (magazine == 0) closeTour();
        }
    }
    if (!tour.visits.empty() || first) sol.tours.push_back(std::move(tour));
    return sol;
}

Chromosome orderCrossover(const Chromosome& a, const Chromosome& b, Rng& rng) {
    const int n = static_cast<int>(a.size());
    int i = rng.uniformInt(0, n - 1), j = rng.uniformInt(0, n - 1);
    if (i > j) std::swap(i, j);
    Chromosome child(n, -1);
    std::vector<char> used(*std::max_element(a.begin(), a.end()) + 1, 0);
    for (int k = i; k <= j; ++k) child[k] = a[k], used[a[k]] = 1;
    int pos = (j + 1) % n;
    for (int k = 0; k < n; ++k) {
        const int gene = b[(j + 1 + k) % n];
        if (used[gene]) continue;
        child[pos] = gene;
        pos = (pos + 1) % n;
    }
    return child;
}

void mutate(Chromosome& c, Rng& rng) {
    const int n = static_cast<int>(c.size());
    if (n < 2) return;
    int i = rng.uniformInt(0, n - 1), j = rng.uniformInt(0, n - 1);
    if (rng.bernoulli(0.5)) std::swap(c[i], c[j]);
    else {
        if (i > j) std::swap(i, j);
        std::reverse(c.begin() + i, c.begin() + j + 1);
    }
}
}  // namespace

SolveResult GeneticSolver::solve(const Instance& instance, const SolveOptions& options) const {
    Stopwatch clock;
    SolveResult result;
    result.stats.solver = name();
    const ShortestPaths paths(instance);
    const Instance& g = options.passThrough ? paths.closedInstance() : instance;
    Rng rng(options.seed, 0x6A);
    Chromosome tasks;
    for (int i = 1; i <= g.numTasks(); ++i)
        if (g.demand(i) > 0) tasks.push_back(i);
    if (tasks.empty()) {
        result.solution = paths.expand(decode(g, tasks));  // with a start: the way home
        result.cost = solutionCost(instance, result.solution);
        result.stats.status = SolveStatus::Feasible;
        return result;
    }
    auto fitness = [&](const Chromosome& c) { return solutionCost(g, decode(g, c)); };
    std::vector<Chromosome> population;
    std::vector<double> cost;
    // Seed one chromosome with the nearest-neighbour order, the rest at random.
    {
        Chromosome nn;
        std::vector<char> done(g.numTasks() + 1, 0);
        int at = 0;
        auto cost = [&](int to) { return at == 0 && nn.empty() && g.hasStart() ? g.startCost(to) : g.cost(at, to); };
        for (size_t k = 0; k < tasks.size(); ++k) {
            int next = -1;
            for (int t : tasks)
                if (!done[t] && (next < 0 || cost(t) < cost(next))) next = t;
            done[next] = 1;
            nn.push_back(next);
            at = next;
        }
        population.push_back(nn);
    }
    while (static_cast<int>(population.size()) < kPopulation) {
        Chromosome c = tasks;
        std::shuffle(c.begin(), c.end(), rng);
        population.push_back(c);
    }
    for (const auto& c : population) cost.push_back(fitness(c));
    auto tournament = [&]() -> const Chromosome& {
        int best = rng.uniformInt(0, kPopulation - 1);
        for (int k = 0; k < 2; ++k) {
            const int other = rng.uniformInt(0, kPopulation - 1);
            if (cost[other] < cost[best]) best = other;
        }
        return population[best];
    };
    const long long generations = options.iterationLimit > 0 ? options.iterationLimit : kDefaultGenerations;
    const double timeLimit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 1e18;
    long long gen = 0;
    for (; gen < generations; ++gen) {
        if (clock.seconds() > timeLimit) {
            result.stats.hitTimeLimit = true;
            break;
        }
        std::vector<int> rank(kPopulation);
        std::iota(rank.begin(), rank.end(), 0);
        std::partial_sort(rank.begin(), rank.begin() + 2, rank.end(), [&](int a, int b) { return cost[a] < cost[b]; });
        std::vector<Chromosome> next{population[rank[0]], population[rank[1]]};
        std::vector<double> nextCost{cost[rank[0]], cost[rank[1]]};
        while (static_cast<int>(next.size()) < kPopulation) {
            Chromosome child = rng.bernoulli(0.9) ? orderCrossover(tournament(), tournament(), rng) : tournament();
            if (rng.bernoulli(0.2)) mutate(child, rng);
            nextCost.push_back(fitness(child));
            next.push_back(std::move(child));
        }
        population = std::move(next);
        cost = std::move(nextCost);
    }
    const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
    result.solution = (options.passThrough ? paths.expand(decode(g, population[best])) : decode(g, population[best]));
    result.cost = solutionCost(instance, result.solution);
    result.stats.status = SolveStatus::Feasible;
    result.stats.iterations = gen;
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan
