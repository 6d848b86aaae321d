// Continued plans of large frames (docs/experiments/policy-decoding.md, "Continued plans of large frames"): the
// tool stands over a task with half a magazine, and the policy decodes the rest of the frame
// whole or in regions (the start's magazine its first region), against ls from the same start.
//   continued_regions [instances per cell (3)] [seed (7)] [ls seconds (2)]
// Open floor, wall and multi frames of 50, 100 and 200 tasks (SizeSweep.h); instance k starts over
// task 1 + (37 k + 11) mod n. Columns: the greedy `policy` (the default model) whole and in regions,
// and `auto` with ls's budget; every solution checked by the validator.
#include <cstdio>
#include <cstdlib>

#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/SizeSweep.h"
#include "gantryplan/pipeline/Solvers.h"

using namespace gantryplan;

int main(int argc, char** argv) {
    const int count = argc > 1 ? std::atoi(argv[1]) : 3;
    const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 7;
    const double lsSeconds = argc > 3 ? std::atof(argv[3]) : 2.0;
    const std::filesystem::path model = defaultPolicyFile();
    const SolverRegistry inRegions = shippedSolvers(model), whole = shippedSolvers(model, 0);
    const auto regionPolicy = inRegions.create("policy"), wholePolicy = whole.create("policy"), ls = inRegions.create("ls"),
               autoSolver = inRegions.create("auto");
    std::printf("| cell | policy, whole | policy, regions | auto |\n| --- | --- | --- | --- |\n");
    for (const int tasks : {50, 100, 200}) {
        for (const FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi}) {
            SweepCell cell;
            cell.tasks = tasks;
            cell.kind = kind;
            const std::vector<Instance> frames = sweepInstances(cell, seed, count, {});
            double wholeGap = 0, regionsGap = 0, autoGap = 0;
            for (size_t k = 0; k < frames.size(); ++k) {
                const Instance& frame = frames[k];
                StartState start;
                const int over = 1 + static_cast<int>((37 * k + 11) % static_cast<size_t>(frame.numTasks()));
                start.position = frame.coordinates()[static_cast<size_t>(over)];
                start.magazineNails = frame.capacity() / 2;
                for (const Point3& node : frame.coordinates()) start.costToNodeMetres.push_back(euclideanDistance(*start.position, node, 2));
                const Instance continued = frame.withStart(start);
                SolveOptions options;
                options.timeLimitSeconds = lsSeconds;
                options.iterationLimit = 1LL << 60;  // the time decides
                const double reference = solveValidated(*ls, continued, options).cost;
                wholeGap += solveValidated(*wholePolicy, continued, options).cost / reference - 1;
                regionsGap += solveValidated(*regionPolicy, continued, options).cost / reference - 1;
                autoGap += solveValidated(*autoSolver, continued, options).cost / reference - 1;
            }
            std::printf("| %s | %.2f %% | %.2f %% | %.2f %% |\n", cell.label().c_str(), 100 * wholeGap / count, 100 * regionsGap / count,
                        100 * autoGap / count);
            std::fflush(stdout);
        }
    }
}
