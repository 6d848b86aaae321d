// build/bench/gantryplan_benchmarks [--benchmark_filter=...]
// Per-instance solve time on frame-s123-000 (18 tasks, Q = 100), the shipped solvers (the policy's
// decode on 2 threads, the others on one); the policy on a
// 100-task cassette (issue #11: greedy <= 20 ms) and a 200-task one, whole and in regions, and the
// region cut alone; greedy throughput one at a time
// vs batched in the same run (issue #11: batched >= 1000 instances/s).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/SizeSweep.h"
#include "gantryplan/pipeline/Solvers.h"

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
// One floor cassette of 25 cross joists and `blockingRows` blocking rows.
Instance cassette(int blockingRows) {
    FrameRules rules;
    rules.floor.crossJoists = 25;
    rules.floor.blockingRows = blockingRows;
    return FrameGenerator(rules).instance(123, 0);
}
// Greedy on a cassette, the whole frame at once, one thread.
void policyGreedyCassette(benchmark::State& state, int blockingRows) {
    const Instance inst = cassette(blockingRows);
    const PolicySolver solver("policy", defaultPolicyFile(), DecodeOptions{});
    solver.solve(inst, {});
    for (auto _ : state) benchmark::DoNotOptimize(solver.solve(inst, {}).cost);
    state.counters["tasks"] = inst.numTasks();
}
// One blocking row: 98 tasks (the "100-task instance"); three: 194.
void policyGreedy100(benchmark::State& state) { policyGreedyCassette(state, 1); }
void policyGreedy200(benchmark::State& state) { policyGreedyCassette(state, 3); }
// The shipped `policy`: the same cassettes cut into regions (Regions.h), each decoded by the
// regions models, on the second argument's threads (the shipped default: 2); and the cut alone
// (the closed tour, its start and the regions).
DecodeOptions shippedOn(int threads) {
    DecodeOptions d = shippedDecodeOptions();
    d.threads = threads;
    return d;
}
// One policy solver with decode `d` and the first `regionModels` shipped regions models (0 = all)
// on the cassette of `blockingRows`, solved once before timing.
void decodeCassette(benchmark::State& state, int blockingRows, const char* name, const DecodeOptions& d, int regionModels = 0) {
    const Instance inst = cassette(blockingRows);
    const std::vector<std::filesystem::path> files = regionPolicyFilesFor(defaultPolicyFile());
    const PolicySolver solver(name, defaultPolicyFile(), d, regionModels > 0 ? firstRegionModels(files, regionModels) : files);
    solver.solve(inst, {});
    for (auto _ : state) benchmark::DoNotOptimize(solver.solve(inst, {}).cost);
    state.counters["tasks"] = inst.numTasks();
}
void policyGreedyRegions(benchmark::State& state) {
    decodeCassette(state, static_cast<int>(state.range(0)), "policy", shippedOn(static_cast<int>(state.range(1))));
}
// `policy-greedy8` on the 98-task cassette, one thread: the shipped decode with the first
// argument's cuts (DecodeOptions::cuts; shipped kPolicyGreedyCuts).
void policyGreedy8Regions(benchmark::State& state) {
    DecodeOptions d = shippedOn(1);
    d.augmentations = 8;
    d.cuts = static_cast<int>(state.range(0));
    decodeCassette(state, 1, "policy-greedy8", d);
}
// `policy` (greedy) on the 98-task cassette, one thread, with the first argument's cuts, the
// further ones decoded by the second argument's region models (0 = all), its regions read under
// the third argument's symmetries (DecodeOptions::regionAugmentations), by the first
// fourth-argument regions models (0 = all four). Shipped: 2/1/2/2 (issue #11: <= 20 ms).
void policyGreedyCuts(benchmark::State& state) {
    DecodeOptions d = shippedOn(1);
    d.cuts = static_cast<int>(state.range(0));
    d.furtherCutModels = static_cast<int>(state.range(1));
    d.regionAugmentations = static_cast<int>(state.range(2));
    decodeCassette(state, 1, "policy", d, static_cast<int>(state.range(3)));
}
// `policy-multistart` on the 98-task cassette, on the shipped threads: its regions by the first
// `models` (first argument) regions models, from the second argument's starts a region
// (shipped: kPolicyMultistartRegionModels, 12; issue #11: <= 0.3 s at 100 tasks).
void policyMultistartRegions(benchmark::State& state) {
    DecodeOptions d = shippedDecodeOptions();
    d.multiStart = true;
    d.maxStarts = 24;
    d.regionMaxStarts = static_cast<int>(state.range(1));
    d.augmentations = 8;
    decodeCassette(state, 1, "policy-multistart", d, static_cast<int>(state.range(0)));
}
// `policy` decoding with `d` the first wall of the size sweep's cell of the state's first argument's
// target task count, open (second argument 0) or cluttered (1, oracle path costs), seed 123.
void decodeSweepWall(benchmark::State& state, const DecodeOptions& d) {
    SweepCell cell;
    cell.kind = FrameKind::Wall;
    cell.tasks = static_cast<int>(state.range(0));
    cell.cluttered = state.range(1) != 0;
    const Instance inst = sweepInstances(cell, 123, 1, clutteredSweepFamilies()).front();
    const PolicySolver solver("policy", defaultPolicyFile(), d,
                              firstRegionModels(regionPolicyFilesFor(defaultPolicyFile()), kPolicyGreedyRegionModels));
    solver.solve(inst, {});
    for (auto _ : state) benchmark::DoNotOptimize(solver.solve(inst, {}).cost);
    state.counters["tasks"] = inst.numTasks();
}
// `policy` on a wall of the size sweep below 50 tasks (first argument: its target task count;
// second: open 0 or cluttered 1, oracle path costs; seed 123), one thread, read under the third
// argument's symmetries, whole and in regions (DecodeOptions::wholeFrameAugmentations from 20 tasks;
// shipped: kPolicyWholeFrameSymmetries; 0 = once, as the paper's 18-task frames).
void policyGreedyWholeFrames(benchmark::State& state) {
    DecodeOptions d = policyPreset("policy").rules;
    d.threads = 1;
    d.wholeFrameAugmentations = static_cast<int>(state.range(2));
    decodeSweepWall(state, d);
}
// `policy` on a wall of the size sweep decoded in regions alone (first argument: its target task
// count, 100 or 200; second: open 0 or cluttered 1, oracle path costs; seed 123), one thread, with
// path-cost frames read fully (third argument 1, shipped) or as Euclidean ones (0)
// (DecodeOptions::pathCostFramesReadFully).
void policyGreedyPathCostFrames(benchmark::State& state) {
    DecodeOptions d = policyPreset("policy").rules;
    d.threads = 1;
    d.pathCostFramesReadFully = state.range(2) != 0;
    decodeSweepWall(state, d);
}
// `policy` on the cassettes of 98 (first argument 1) and 194 tasks (3), one thread, with the strip
// cuts from the second argument's task count on (DecodeOptions::stripCutsFromTasks; 0 = none;
// shipped: kPolicyStripCutsFromTasks).
void policyGreedyStripCuts(benchmark::State& state) {
    DecodeOptions d = policyPreset("policy").rules;
    d.threads = 1;
    d.stripCutsFromTasks = static_cast<int>(state.range(1));
    decodeCassette(state, static_cast<int>(state.range(0)), "policy", d, kPolicyGreedyRegionModels);
}
void regionCut(benchmark::State& state) {
    const Instance inst = cassette(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(cutRegions(inst, inst.minimumTours()).size());
    state.counters["tasks"] = inst.numTasks();
}

// The 256 paper instances the throughput benchmarks decode.
const std::vector<const Instance*>& paperBatch() {
    static const std::vector<Instance> batch = FloorFrameGenerator().batch(123, 256);
    static const std::vector<const Instance*> all = [] {
        std::vector<const Instance*> p;
        for (const Instance& i : batch) p.push_back(&i);
        return p;
    }();
    return all;
}
// 256 paper instances greedy: one at a time (first argument 0) or as one batch (1); the model
// decoding whole frames (second argument 0) or as the shipped `policy` (1: these 18-task frames
// both whole and in regions, the shorter kept); on the third argument's threads.
// items/s is instances per second.
void policyGreedyThroughput(benchmark::State& state) {
    const std::vector<const Instance*>& all = paperBatch();
    DecodeOptions whole;
    whole.threads = static_cast<int>(state.range(2));
    DecodeOptions shipped = policyPreset("policy").rules;
    shipped.threads = whole.threads;
    const PolicySolver solver = state.range(1) == 0 ? PolicySolver("policy", defaultPolicyFile(), whole)
                                                    : PolicySolver("policy", defaultPolicyFile(), shipped,
                                                                   firstRegionModels(regionPolicyFilesFor(defaultPolicyFile()), kPolicyGreedyRegionModels));
    for (auto _ : state) {
        if (state.range(0) == 0)
            for (const Instance* i : all) benchmark::DoNotOptimize(solver.solve(*i, {}).cost);
        else
            benchmark::DoNotOptimize(solver.solveBatch(all, {}).size());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(all.size()));
}
// The same 256 frames as one batch under the 8 symmetries (2048 rollout rows, whole frames, the
// paper model), on the argument's threads: how the decode's chunks of rows behave in a large batch.
void policyGreedy8Throughput(benchmark::State& state) {
    const std::vector<const Instance*>& all = paperBatch();
    DecodeOptions d;
    d.augmentations = 8;
    d.threads = static_cast<int>(state.range(0));
    const PolicySolver solver("policy-greedy8", defaultPolicyFile(), d);
    for (auto _ : state) benchmark::DoNotOptimize(solver.solveBatch(all, {}).size());
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(all.size()));
}
}  // namespace

BENCHMARK(policyGreedy100)->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedy200)->Unit(benchmark::kMillisecond);
// Wall time (UseRealTime): on two threads the calling thread's CPU time is not the decode's.
BENCHMARK(policyGreedyRegions)->Args({1, 1})->Args({1, 2})->Args({3, 1})->Args({3, 2})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedy8Regions)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedyCuts)
    ->Args({1, 0, 1, 0})
    ->Args({2, 0, 1, 0})
    ->Args({2, 2, 1, 0})
    ->Args({1, 0, 2, 0})
    ->Args({2, 2, 2, 0})
    ->Args({1, 0, 2, 2})
    ->Args({1, 0, 2, 3})
    ->Args({2, 1, 2, 2})
    ->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(policyMultistartRegions)->Args({2, 12})->Args({4, 6})->Args({4, 12})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedyWholeFrames)
    ->Args({18, 1, 0})
    ->Args({18, 1, 4})
    ->Args({18, 1, 8})
    ->Args({40, 1, 0})
    ->Args({40, 1, 2})
    ->Args({40, 1, 4})
    ->Args({40, 1, 8})
    ->Args({48, 0, 0})
    ->Args({48, 0, 4})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedyPathCostFrames)
    ->Args({100, 0, 1})
    ->Args({100, 1, 0})
    ->Args({100, 1, 1})
    ->Args({200, 1, 0})
    ->Args({200, 1, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedyStripCuts)->Args({1, 0})->Args({1, 50})->Args({3, 0})->Args({3, 150})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(regionCut)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedyThroughput)
    ->Args({0, 0, 1})
    ->Args({1, 0, 1})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->Args({1, 0, 2})
    ->Args({0, 1, 2})
    ->Args({1, 1, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(policyGreedy8Throughput)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, nn, std::string("nn"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, ga, std::string("ga"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, ls, std::string("ls"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, exact, std::string("exact"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(runSolver, policy_greedy, std::string("policy"))->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, policy_multistart, std::string("policy-multistart"))->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, policy_sample, std::string("policy-sample"))->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(runSolver, policy_greedy8, std::string("policy-greedy8"))->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
