// What the cut of region decoding costs before any policy decides anything: the tours when every
// region of the cut is solved well (ls), against ls on the whole frame (docs/experiments/policy-decoding.md,
// "What the cut allows"). A policy that decodes the regions cannot do better than this, so it is
// the floor under the policy solvers' gaps on the frames they decode in regions.
//   region_cut_floor [tasks (100)] [instances per kind (4)] [seed (7)] [whole-frame ls seconds (3)] [open|cluttered (open)]
// Floor, wall and multi frames of the size sweep (SizeSweep.h), open or cluttered (oracle path
// costs, the sweep's families in turn). Columns: one magazine per
// region (the shipped cut), two magazines per region; each region's ls gets 0.3 s a magazine.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/pipeline/SizeSweep.h"

using namespace gantryplan;

namespace {
// The tours of `instance` cut into `count` regions, each region solved by ls.
double regionsSolvedByLs(const Instance& instance, int count) {
    double cost = 0;
    const std::vector<Region> regions = cutRegions(instance, count);
    for (size_t r = 0; r < regions.size(); ++r) {
        const Instance part = regionInstance(instance, regions[r], static_cast<int>(r));
        SolveOptions o;
        o.timeLimitSeconds = 0.3 * part.minimumTours();
        o.iterationLimit = 1LL << 60;  // the time decides
        cost += LocalSearchSolver().solve(part, o).cost;
    }
    return cost;
}
}  // namespace

int main(int argc, char** argv) {
    const int tasks = argc > 1 ? std::atoi(argv[1]) : 100;
    const int count = argc > 2 ? std::atoi(argv[2]) : 4;
    const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 7;
    const double wholeSeconds = argc > 4 ? std::atof(argv[4]) : 3.0;
    const std::string clutter = argc > 5 ? argv[5] : "open";
    if (clutter != "open" && clutter != "cluttered") {
        std::fprintf(stderr, "%s: the fifth argument must be open or cluttered, not '%s'\n", argv[0], clutter.c_str());
        return 2;
    }
    std::printf("| cell | one magazine per region | two magazines per region |\n| --- | --- | --- |\n");
    for (const FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi}) {
        SweepCell cell;
        cell.tasks = tasks;
        cell.kind = kind;
        cell.cluttered = clutter == "cluttered";
        const std::vector<Instance> instances = sweepInstances(cell, seed, count, clutteredSweepFamilies());
        double one = 0, two = 0;
        for (const Instance& instance : instances) {
            SolveOptions whole;
            whole.timeLimitSeconds = wholeSeconds;
            whole.iterationLimit = 1LL << 60;
            const double reference = LocalSearchSolver().solve(instance, whole).cost;
            const int magazines = std::max(1, instance.minimumTours());
            one += regionsSolvedByLs(instance, magazines) / reference - 1;
            two += regionsSolvedByLs(instance, (magazines + 1) / 2) / reference - 1;
        }
        std::printf("| %s | %.2f %% | %.2f %% |\n", cell.label().c_str(), 100 * one / count, 100 * two / count);
        std::fflush(stdout);
    }
}
