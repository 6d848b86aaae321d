// build/bench/gantryplan_element_sequencing [--costs rrtstar|euclidean] [--cache DIR] [--machine M] FILE.wup...
// Each element planned (pipeline/ElementPlan.h) and its sequence set against the baselines on the
// same costs (docs/benchmarks.md "Nail lines"): the file's order as written and nearest neighbour
// (each refilling when empty), auto on straight-line moves priced on the path costs, the best of
// three long ls runs, and a lower bound. Every figure is the controllable time: seconds of the
// cycle but the shots, the moves between them along the lines, and one descent to and one retract
// from each task (what no order changes). One row per element (its phases summed), then auto's
// cycle by segment, then the medians.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/LineSolvers.h"
#include "gantryplan/pipeline/ElementPlan.h"

using namespace gantryplan;

namespace {
constexpr SegmentKind kSegments[] = {SegmentKind::Travel, SegmentKind::Pass, SegmentKind::Nail, SegmentKind::Approach, SegmentKind::Retract, SegmentKind::Refill};
double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
double moves(const LineInstance& in, const Solution& s) { return solutionCost(in, s) - passCost(in, s); }
}  // namespace

int main(int argc, char** argv) {
    PlanSettings settings;
    std::vector<std::string> files;
    Machine machine = defaultMachine();
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--costs" && k + 1 < argc) settings.costs = argv[++k];
        else if (a == "--cache" && k + 1 < argc) settings.cache = argv[++k];
        else if (a == "--machine" && k + 1 < argc) machine = readMachineFile(argv[++k]);
        else files.push_back(a);
    }
    if (files.empty()) {
        std::fprintf(stderr, "usage: gantryplan_element_sequencing [--costs rrtstar|euclidean] [--cache DIR] [--machine M] FILE.wup...\n");
        return 2;
    }
    std::vector<double> vsWritten, vsNn, vsLong, vsEuclidean, planSeconds;
    std::vector<std::string> cycleRows;
    std::vector<double> travelLess;
    std::printf("| element | phases | tasks | nails | as written s | nn s | auto on straight moves s | auto s | best long ls s | lower bound s | auto vs written | auto vs nn | auto vs long ls | plan s |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& f : files) {
        const std::string name = f.substr(f.find_last_of('/') + 1);
        try {
            Stopwatch clock;
            const ElementPlan plan = planElementFile(f, machine, settings);
            const double seconds = clock.seconds();
            double travelWritten = 0, travelAuto = 0;
            double written = 0, nn = 0, straight = 0, autoMoves = 0, longMoves = 0, bound = 0, bySegment[std::size(kSegments)] = {}, change = 0;
            int tasks = 0;
            const std::vector<PhaseCostComparison> straightRows = compareStraightMoves(plan);
            for (size_t phaseIndex = 0; phaseIndex < plan.phases.size(); ++phaseIndex) {
                const PhasePlan& p = plan.phases[phaseIndex];
                const LineInstance& in = *p.instance;
                // auto on straight moves between the same points, its sequence run on the path costs.
                straight += straightRows[phaseIndex].straightMoves - p.baselines.unavoidable;
                const double fixed = p.baselines.unavoidable;
                tasks += in.numTasks();
                written += p.baselines.writtenMoves - fixed, nn += p.baselines.nearestNeighbourMoves - fixed;
                autoMoves += p.result.cost - p.passCost - fixed;
                bound += p.baselines.movesLowerBound - fixed;
                double best = p.result.cost - p.passCost;
                for (std::uint64_t seed = 1; seed <= 3; ++seed) {
                    SolveOptions o;
                    o.seed = 1000 + seed;
                    o.iterationLimit = 50LL * std::max(30, in.numTasks());
                    o.timeLimitSeconds = 300;
                    best = std::min(best, moves(in, solveLines(in, "ls", o).solution));
                }
                longMoves += best - fixed;
                for (size_t k = 0; k < std::size(kSegments); ++k) bySegment[k] += p.trajectory.secondsOf(kSegments[k]);
                // Metres at travel height, what the first look measured.
                travelWritten += stitchPhase(p, solveLines(in, "written", SolveOptions{}).solution).travelLength();
                travelAuto += p.trajectory.travelLength();
                change += p.unitChangeSeconds;
            }
            vsWritten.push_back(1 - autoMoves / written), vsNn.push_back(1 - autoMoves / nn), vsLong.push_back(autoMoves / longMoves - 1);
            vsEuclidean.push_back(straight / autoMoves - 1), planSeconds.push_back(seconds);
            std::printf("| %s | %zu | %d | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f %% less | %.0f %% less | %+.2f %% | %.1f |\n", name.c_str(),
                        plan.phases.size(), tasks, plan.nails(), written, nn, straight, autoMoves, longMoves, bound, 100 * vsWritten.back(),
                        100 * vsNn.back(), 100 * vsLong.back(), seconds);
            char row[512];
            std::snprintf(row, sizeof row, "| %s | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f / %.0f (%.0f %% less) |", name.c_str(),
                          plan.cycleSeconds(), bySegment[0], bySegment[1], bySegment[2], bySegment[3], bySegment[4], bySegment[5], change, travelWritten,
                          travelAuto, 100 * (1 - travelAuto / travelWritten));
            travelLess.push_back(1 - travelAuto / travelWritten);
            cycleRows.push_back(row);
        } catch (const Error& e) {
            std::printf("| %s | refused: %s |\n", name.c_str(), e.what());
        }
        std::fflush(stdout);
    }
    std::printf("\n| element | auto's cycle s | travel | pass | nail | approach | retract | refill | unit changes | travel m as written / auto |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& r : cycleRows) std::printf("%s\n", r.c_str());
    std::printf("\nmedians over %zu elements: controllable time %.0f %% below the written order, %.0f %% below nearest neighbour, %+.2f %% from the "
                "best long ls; auto on straight moves %+.1f %% on the path costs; travel metres %.0f %% below the written order's; plan %.1f s\n",
                vsWritten.size(), 100 * median(vsWritten), 100 * median(vsNn), 100 * median(vsLong), 100 * median(vsEuclidean), 100 * median(travelLess), median(planSeconds));
    return 0;
}
