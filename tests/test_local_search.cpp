#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "TestHelpers.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

// A CVRP solution is a feasible SDVRP solution, so the local search must reach the proven CVRP
// optimum (optima.csv, the expected reference) or better.
TEST(LocalSearch, ReachesCvrpOptimumOrBetterOnSmallAugeratFiles) {
    const auto dir = test::testDataDir() / "benchmarks" / "cvrp";
    std::map<std::string, double> optimum;
    for (const auto& [name, row] : test::readCsvByFirstColumn(dir / "optima.csv")) optimum[name] = std::stod(row[6]);
    int checked = 0;
    for (const char* name : {"P-n16-k8", "P-n19-k2", "P-n20-k2", "P-n21-k2", "P-n22-k2", "P-n22-k8", "P-n23-k8"}) {
        const Instance inst = readInstanceFile(dir / (std::string(name) + ".vrp"));
        SolveOptions options;
        options.seed = 1;
        const SolveResult r = LocalSearchSolver().solve(inst, options);
        ASSERT_TRUE(validateSolution(inst, r.solution).valid()) << name;
        EXPECT_LE(r.cost, optimum.at(name) + 1e-9) << name;
        ++checked;
    }
    EXPECT_EQ(checked, 7);
}

TEST(LocalSearch, DeterministicBySeedAndExpandsPassThroughs) {
    Rng rng(3);
    const Instance inst = test::randomInstance(rng, 12, 15, 12);
    SolveOptions options;
    options.seed = 7;
    options.iterationLimit = 2000;
    const SolveResult a = LocalSearchSolver().solve(inst, options), b = LocalSearchSolver().solve(inst, options);
    EXPECT_EQ(a.solution, b.solution);
    // A non-metric matrix: the direct 1-2 leg is expensive, through task 3 it is cheap.
    const Instance detour = Instance::fromMatrix("detour", {{0, 1, 1, 1}, {1, 0, 10, 1}, {1, 10, 0, 1}, {1, 1, 1, 0}},
                                                 {5, 5, 1}, 11);
    const SolveResult d = LocalSearchSolver().solve(detour, options);
    EXPECT_TRUE(validateSolution(detour, d.solution).valid()) << validateSolution(detour, d.solution).summary();
    EXPECT_NEAR(d.cost, 4.0, 1e-9) << formatSolution(d.solution);
    EXPECT_NEAR(d.cost, solutionCost(detour, d.solution), 1e-12);
}

// A matrix that breaks the triangle inequality: 0 -> 2 costs 10, but 0 -> 1 -> 2 costs 2. With
// pass-through visits the route to task 2 runs through task 1 without delivering; strict mode
// forbids that, so its solutions deliver on every visit and cost what the matrix says.
TEST(LocalSearch, StrictModeNeverPassesThroughAndPricesTheMatrixAsItIs) {
    const std::vector<std::vector<double>> m{{0, 1, 10}, {1, 0, 1}, {10, 1, 0}};
    const Instance inst = Instance::fromMatrix("hub", m, {3, 3}, 3);  // Q = 3: one task per tour
    SolveOptions relaxed;
    relaxed.timeLimitSeconds = 1;
    const SolveResult r = LocalSearchSolver().solve(inst, relaxed);
    EXPECT_TRUE(validateSolution(inst, r.solution).valid());
    EXPECT_NEAR(r.cost, 2 + 4, 1e-9);  // 0-1-0 and 0-(1)-2-(1)-0
    SolveOptions strict = relaxed;
    strict.passThrough = false;
    const SolveResult s = LocalSearchSolver().solve(inst, strict);
    EXPECT_TRUE(validateSolution(inst, s.solution, /*allowPassThrough=*/false).valid()) << formatSolution(s.solution);
    EXPECT_NEAR(s.cost, solutionCost(inst, s.solution), 1e-9);
    EXPECT_GT(s.cost, r.cost + 1.0);  // the hub cannot be crossed for free
    EXPECT_FALSE(validateSolution(inst, r.solution, /*allowPassThrough=*/false).valid());
}

// The hedge: chains that do not take the warm start run as `ls` alone would, and with every chain
// on the warm start the solver is the default one.
TEST(LocalSearch, WarmStartChainsSplitTheChainsBetweenTheWarmAndTheOwnStart) {
    Rng rng(5);
    const Instance inst = test::randomInstance(rng, 25, 15, 30);
    SolveOptions options;
    options.seed = 3;
    options.iterationLimit = 4000;
    SolveOptions quick = options;
    quick.iterationLimit = 40;
    SolveOptions warm = options;
    warm.warmStart = LocalSearchSolver().solve(inst, quick).solution;
    const SolveResult alone = LocalSearchSolver().solve(inst, options);
    const SolveResult warmAll = LocalSearchSolver().solve(inst, warm);
    EXPECT_EQ(LocalSearchSolver({0}).solve(inst, warm).solution, alone.solution);
    EXPECT_EQ(LocalSearchSolver({LocalSearchSolver::kChains}).solve(inst, warm).solution, warmAll.solution);
    // Half the chains on the warm start: not the run of `ls` alone.
    const SolveResult half = LocalSearchSolver({2}).solve(inst, warm);
    EXPECT_TRUE(validateSolution(inst, half.solution).valid());
    EXPECT_FALSE(half.solution == alone.solution);
    EXPECT_LE(half.cost, solutionCost(inst, *warm.warmStart) + 1e-9);
}
