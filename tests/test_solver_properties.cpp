#include <gtest/gtest.h>

#include "TestHelpers.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/SolverRegistry.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

namespace {
std::vector<std::string> builtinSolverNames() {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    return registry.names();
}
}  // namespace

// Every registered solver returns a valid solution, with the cost the one evaluator computes, on
// random instances of mixed sizes and capacities, including Q below one task's demand. One test
// per solver, so ctest runs them side by side.
class SolverProperties : public ::testing::TestWithParam<std::string> {};

TEST_P(SolverProperties, ValidOnRandomInstances) {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    const auto solver = registry.create(GetParam());
    Rng rng(2024);
    for (int trial = 0; trial < 1000; ++trial) {
        const int n = rng.uniformInt(1, 12);
        const int q = rng.uniformInt(1, 40);
        const Instance inst = test::randomInstance(rng, n, q, rng.uniformInt(1, 60));
        SolveOptions options;
        options.seed = static_cast<std::uint64_t>(trial);
        options.timeLimitSeconds = 1.0;
        const SolveResult r = solver->solve(inst, options);
        ASSERT_NE(r.stats.status, SolveStatus::NoSolution) << GetParam();
        const ValidationReport report = validateSolution(inst, r.solution);
        ASSERT_TRUE(report.valid()) << GetParam() << " trial " << trial << ": " << report.summary();
        ASSERT_NEAR(r.cost, solutionCost(inst, r.solution), 1e-9);
    }
}

// The same from a start state: the first tour leaves from the start with what is left in the
// magazine (nothing, at times), and the one evaluator prices it.
TEST_P(SolverProperties, ValidFromAStartState) {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    const auto solver = registry.create(GetParam());
    Rng rng(77);
    int refillFirst = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const int n = rng.uniformInt(1, 12);
        const Instance inst = test::withRandomStart(rng, test::randomInstance(rng, n, rng.uniformInt(1, 40), rng.uniformInt(1, 60)));
        SolveOptions options;
        options.seed = static_cast<std::uint64_t>(trial);
        options.timeLimitSeconds = 1.0;
        const SolveResult r = solver->solve(inst, options);
        ASSERT_NE(r.stats.status, SolveStatus::NoSolution) << GetParam();
        const ValidationReport report = validateSolution(inst, r.solution);
        ASSERT_TRUE(report.valid()) << GetParam() << " trial " << trial << ": " << report.summary() << "\n" << formatSolution(r.solution, true);
        ASSERT_NEAR(r.cost, solutionCost(inst, r.solution), 1e-9);
        refillFirst += r.solution.tours.front().visits.empty();
    }
    EXPECT_GT(refillFirst, 0) << GetParam();  // empty magazines make some first tours go home at once
}

INSTANTIATE_TEST_SUITE_P(Builtin, SolverProperties, ::testing::ValuesIn(builtinSolverNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });
