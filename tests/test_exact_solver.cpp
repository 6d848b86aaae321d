#include <gtest/gtest.h>

#include <map>
#include <queue>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/ExactSolver.h"
#include "gantryplan/highlevel/SolverRegistry.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

namespace {
// Brute force written for the test: Dijkstra over every state (position, nails in the magazine,
// remaining demand of every task) where a move goes to a task and delivers any amount, or
// returns to the depot to refill. This is the SDVRP with no assumption on the optimal structure.
// From a start state the search begins at the start (position n + 1) with its magazine.
double bruteForceOptimum(const Instance& inst) {
    const int n = inst.numTasks(), Q = inst.capacity();
    const int startNode = n + 1;
    auto move = [&](int from, int to) { return from == startNode ? inst.startCost(to) : inst.cost(from, to); };
    using State = std::vector<int>;  // [position, magazine, remaining_1..n]
    std::map<State, double> best;
    using Item = std::pair<double, State>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    State start(n + 2, 0);
    start[0] = inst.hasStart() ? startNode : 0;
    start[1] = inst.firstTourCapacity();
    for (int i = 1; i <= n; ++i) start[i + 1] = inst.demand(i);
    best[start] = 0;
    open.push({0.0, start});
    while (!open.empty()) {
        auto [cost, s] = open.top();
        open.pop();
        if (cost > best[s]) continue;
        bool done = true;
        for (int i = 1; i <= n; ++i) done &= s[i + 1] == 0;
        if (done && s[0] == 0) return cost;
        auto relax = [&](State t, double c) {
            auto it = best.find(t);
            if (it == best.end() || c < it->second - 1e-12) {
                best[t] = c;
                open.push({c, t});
            }
        };
        if (s[0] != 0) {  // back to the depot, refill
            State t = s;
            t[0] = 0;
            t[1] = Q;
            relax(t, cost + move(s[0], 0));
        }
        for (int i = 1; i <= n; ++i)
            for (int amount = 1; amount <= std::min(s[1], s[i + 1]); ++amount) {
                State t = s;
                t[0] = i;
                t[1] -= amount;
                t[i + 1] -= amount;
                relax(t, cost + move(s[0], i));
            }
    }
    return -1;
}
}  // namespace

TEST(ExactSolver, ProvesTheBruteForceOptimumOnTinyInstances) {
    Rng rng(99);
    int splitsForced = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int n = rng.uniformInt(1, 4);
        const int q = rng.uniformInt(2, 7);
        const Instance inst = test::randomInstance(rng, n, q, rng.uniformInt(1, 5));
        for (int i = 1; i <= n; ++i) splitsForced += inst.demand(i) > q;
        SolveOptions options;
        options.timeLimitSeconds = 30;
        const SolveResult r = ExactSolver().solve(inst, options);
        ASSERT_EQ(r.stats.status, SolveStatus::Optimal) << "trial " << trial;
        ASSERT_TRUE(validateSolution(inst, r.solution).valid()) << validateSolution(inst, r.solution).summary();
        const double brute = bruteForceOptimum(inst);
        EXPECT_NEAR(r.cost, brute, 1e-6) << "trial " << trial << "\n" << formatSolution(r.solution);
        EXPECT_NEAR(*r.stats.lowerBound, r.cost, 1e-6);
    }
    EXPECT_GT(splitsForced, 0);  // some instances had a task above Q
}

TEST(ExactSolver, FromAStartStateProvesTheBruteForceOptimum) {
    Rng rng(41);
    int emptyMagazines = 0, refillFirst = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int n = rng.uniformInt(1, 4);
        const int q = rng.uniformInt(2, 7);
        const Instance inst = test::withRandomStart(rng, test::randomInstance(rng, n, q, rng.uniformInt(1, 5)));
        emptyMagazines += inst.firstTourCapacity() == 0;
        SolveOptions options;
        options.timeLimitSeconds = 30;
        const SolveResult r = ExactSolver().solve(inst, options);
        ASSERT_EQ(r.stats.status, SolveStatus::Optimal) << "trial " << trial;
        ASSERT_TRUE(validateSolution(inst, r.solution).valid()) << validateSolution(inst, r.solution).summary();
        refillFirst += r.solution.tours.front().visits.empty();
        EXPECT_NEAR(r.cost, bruteForceOptimum(inst), 1e-6) << "trial " << trial << "\n" << formatSolution(r.solution, true);
        EXPECT_NEAR(*r.stats.lowerBound, r.cost, 1e-6);
    }
    EXPECT_GT(emptyMagazines, 0);  // some starts had nothing left to deliver with
    EXPECT_GT(refillFirst, 0);     // and some optima went to refill first
}

TEST(ExactSolver, FromAStartStateOnANonMetricStartRow) {
    // From the start, task 1 is 10 away directly but 3 through task 2; task 1 to the storage is 4
    // directly, 2 through task 2. Every cheapest continuation costs 5 (e.g. start -> 2 -> 1 -> 2 -> 0).
    Instance inst = Instance::fromMatrix("detour", {{0, 4, 1}, {4, 0, 1}, {1, 1, 0}}, {3, 3}, 10);
    inst = inst.withStart(StartState{6, {1, 10, 2}, std::nullopt});
    const SolveResult r = ExactSolver().solve(inst, {});
    ASSERT_EQ(r.stats.status, SolveStatus::Optimal);
    EXPECT_TRUE(validateSolution(inst, r.solution).valid()) << validateSolution(inst, r.solution).summary();
    EXPECT_NEAR(r.cost, 5.0, 1e-9) << formatSolution(r.solution, true);
    EXPECT_NEAR(r.cost, solutionCost(inst, r.solution), 1e-12);
}

TEST(ExactSolver, NonMetricMatrixUsesPassThroughs) {
    // Going 1 -> 2 directly costs 10, through task 3 it costs 2.
    const Instance inst = Instance::fromMatrix("detour", {{0, 1, 1, 1}, {1, 0, 10, 1}, {1, 10, 0, 1}, {1, 1, 1, 0}},
                                               {5, 5, 0}, 10);
    const SolveResult r = ExactSolver().solve(inst, {});
    ASSERT_EQ(r.stats.status, SolveStatus::Optimal);
    EXPECT_TRUE(validateSolution(inst, r.solution).valid()) << validateSolution(inst, r.solution).summary();
    EXPECT_NEAR(r.cost, bruteForceOptimum(inst.withCostMatrix({{0, 1, 1, 1}, {1, 0, 2, 1}, {1, 2, 0, 1}, {1, 1, 1, 0}}, "closed")), 1e-9);
    EXPECT_NEAR(r.cost, solutionCost(inst, r.solution), 1e-12);
}

TEST(ExactSolver, NeverWorseThanAnyHeuristicOnRandomSmallInstances) {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    Rng rng(5);
    for (int trial = 0; trial < 30; ++trial) {
        const Instance inst = test::randomInstance(rng, rng.uniformInt(3, 9), rng.uniformInt(5, 30), rng.uniformInt(2, 20));
        const SolveResult exact = ExactSolver().solve(inst, {});
        ASSERT_EQ(exact.stats.status, SolveStatus::Optimal);
        ASSERT_TRUE(validateSolution(inst, exact.solution).valid());
        for (const auto& name : registry.names()) {
            const SolveResult h = registry.create(name)->solve(inst, {});
            EXPECT_LE(exact.cost, h.cost + 1e-9) << name << " trial " << trial;
        }
    }
}

TEST(ExactSolver, FirstPaperInstanceIsProvenAndWarmStartIsAccepted) {
    const Instance inst = FloorFrameGenerator().instance(123, 0);
    SolveOptions options;
    options.timeLimitSeconds = 120;
    const SolveResult r = ExactSolver().solve(inst, options);
    ASSERT_EQ(r.stats.status, SolveStatus::Optimal);
    EXPECT_TRUE(validateSolution(inst, r.solution).valid());
    options.warmStart = r.solution;
    const SolveResult again = ExactSolver().solve(inst, options);
    EXPECT_EQ(again.stats.status, SolveStatus::Optimal);
    EXPECT_NEAR(again.cost, r.cost, 1e-9);
}

TEST(ExactSolver, RefusesTooManyTasks) {
    Rng rng(1);
    const Instance inst = test::randomInstance(rng, 21, 10, 5);
    EXPECT_THROW(ExactSolver().solve(inst, {}), InputError);
}
