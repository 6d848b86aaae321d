#include <gtest/gtest.h>

#include "TestHelpers.h"
#include "highlevel/CostEvaluator.h"
#include "highlevel/SolverRegistry.h"
#include "highlevel/Validator.h"

using namespace gantryplan;

// Every registered solver returns a valid solution, with the cost the one evaluator computes, on
// random instances of mixed sizes and capacities, including Q below one task's demand.
TEST(SolverProperties, EveryBuiltinSolverIsValidOnRandomInstances) {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    Rng rng(2024);
    for (const std::string& name : registry.names()) {
        const auto solver = registry.create(name);
        for (int trial = 0; trial < 1000; ++trial) {
            const int n = rng.uniformInt(1, 12);
            const int q = rng.uniformInt(1, 40);
            const Instance inst = test::randomInstance(rng, n, q, rng.uniformInt(1, 60));
            SolveOptions options;
            options.seed = static_cast<std::uint64_t>(trial);
            options.timeLimitSeconds = 1.0;
            const SolveResult r = solver->solve(inst, options);
            ASSERT_NE(r.stats.status, SolveStatus::NoSolution) << name;
            const ValidationReport report = validateSolution(inst, r.solution);
            ASSERT_TRUE(report.valid()) << name << " trial " << trial << ": " << report.summary();
            ASSERT_NEAR(r.cost, solutionCost(inst, r.solution), 1e-9);
        }
    }
}
