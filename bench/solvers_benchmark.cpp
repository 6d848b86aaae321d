// build/bench/gantryplan_benchmarks [--benchmark_filter=...]
// Per-instance solve time on frame-s123-000 (18 tasks, Q = 100), one thread.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "environments/FloorFrameGenerator.h"
#include "pipeline/DataPaths.h"
#include "pipeline/Solvers.h"

using namespace gantryplan;

namespace {
const Instance& paperInstance() {
    static const Instance inst = FloorFrameGenerator().instance(123, 0);
    return inst;
}

void runSolver(benchmark::State& state, const std::string& name) {
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    if (registry.traits(name).readsPolicyModel && !std::filesystem::exists(defaultPolicyFile())) {
        state.SkipWithError("no policy model file (set GANTRYPLAN_POLICY)");
        return;
    }
    const auto solver = registry.create(name);
    SolveOptions options;
    solver->solve(paperInstance(), options);  // warm-up (loads a model once)
    for (auto _ : state) benchmark::DoNotOptimize(solver->solve(paperInstance(), options).cost);
}
}  // namespace

BENCHMARK_CAPTURE(runSolver, nn, std::string("nn"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, ga, std::string("ga"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, ls, std::string("ls"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, exact, std::string("exact"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(runSolver, policy_greedy, std::string("policy"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, policy_multistart, std::string("policy-multistart"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, policy_sample, std::string("policy-sample"))->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
