// build/bench/gantryplan_element_sequencing [--costs rrtstar|euclidean] [--cache DIR] [--machine M] FILE.wup...
// Each element planned on the default machine (pipeline/ElementPlan.h) and its sequence set
// against the baselines on the same path costs (docs/benchmarks.md "Nail lines"): the file's order
// as written and nearest neighbour (each refilling when empty), auto on Euclidean costs priced on
// the path costs, the best of three long ls runs, and a lower bound on the moves. "Moves" are everything but the nailing passes (travel, the way
// along a line to and from its ends), metres; "controllable" time is the cycle but what no order
// changes: the shots, the moves along the lines, and one descent and one retract per task (at the
// seconds a visit's take in that trajectory): travel, refills, unit changes, the storage's
// vertical moves and those of the extra visits a cut line needs. One row per element (its phases
// summed), then the cycle of auto's plan by segment, then the medians.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "core/Stopwatch.h"
#include "core/Point3.h"
#include <optional>
#include "highlevel/CostEvaluator.h"
#include "highlevel/LineSolvers.h"
#include "pipeline/ElementPlan.h"

using namespace gantryplan;

namespace {
constexpr SegmentKind kSegments[] = {SegmentKind::Travel, SegmentKind::Pass, SegmentKind::Nail, SegmentKind::Approach, SegmentKind::Retract, SegmentKind::Refill};
std::vector<std::string> cycleRows;
double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
double controllable(const Trajectory& t, const Solution& s, int tasks, double unitChange) {
    double vertical = 0;
    for (const TrajectorySegment& g : t.segments())
        if ((g.kind == SegmentKind::Approach || g.kind == SegmentKind::Retract) && g.node != 0) vertical += g.duration;
    size_t visits = 0;
    for (const Tour& tour : s.tours) visits += tour.visits.size();
    const double perVisit = visits ? vertical / static_cast<double>(visits) : 0.0;
    return t.duration() - t.secondsOf(SegmentKind::Nail) - t.secondsOf(SegmentKind::Pass) - tasks * perVisit + unitChange;
}
}  // namespace

int main(int argc, char** argv) {
    PlanSettings settings;
    settings.costs = "rrtstar";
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
        std::cerr << "usage: gantryplan_element_sequencing [--costs rrtstar|euclidean] [--cache DIR] FILE.wup...\n";
        return 2;
    }
    std::vector<double> vsWritten, vsNn, vsLong, timeVsWritten, timeVsNn, planSeconds;
    std::printf("| element | phases | tasks | nails | moves as written m | nn m | auto on Euclidean m | auto m | best long ls m | lower bound m | auto vs written | auto vs nn | auto vs long ls | controllable s written / nn / auto | cycle s | plan s |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& f : files) {
        const std::string name = f.substr(f.find_last_of('/') + 1);
        try {
            Stopwatch clock;
            const ElementPlan plan = planElementFile(f, machine, settings);
            const double seconds = clock.seconds();
            double bySegment[std::size(kSegments)] = {}, change = 0;
            double euclideanMoves = 0;
            double written = 0, nn = 0, autoMoves = 0, longMoves = 0, bound = 0, tWritten = 0, tNn = 0, tAuto = 0;
            int tasks = 0;
            for (const PhasePlan& p : plan.phases) {
                const LineInstance& in = *p.instance;
                tasks += in.numTasks();
                written += p.baselines.writtenMoves, nn += p.baselines.nearestNeighbourMoves;
                autoMoves += p.result.cost - p.passMetres;
                bound += p.baselines.movesLowerBound;
                double best = p.result.cost - p.passMetres;
                for (std::uint64_t seed = 1; seed <= 3; ++seed) {
                    SolveOptions o;
                    o.seed = 1000 + seed;
                    o.iterationLimit = 20LL * std::max(30, in.numTasks());
                    o.timeLimitSeconds = 300;
                    const SolveResult r = solveLines(in, "ls", o);
                    best = std::min(best, r.cost - passMetres(in, r.solution));
                }
                longMoves += best;
                // auto on straight-line costs between the same points, its sequence priced on the path costs.
                std::vector<LineTask> tasks;
                for (int t = 1; t <= in.numTasks(); ++t) tasks.push_back(in.task(t));
                std::vector<Point3> points{p.workcell.storage};
                for (const WorkcellTask& t : p.workcell.tasks) points.push_back(t.position);
                std::vector<std::vector<double>> straight(points.size(), std::vector<double>(points.size()));
                for (size_t i = 0; i < points.size(); ++i)
                    for (size_t j = 0; j < points.size(); ++j) straight[i][j] = euclideanDistance(points[i], points[j], 2);
                std::optional<LineStart> start;
                if (in.hasStart()) start = LineStart{in.firstTourCapacity(), straight.front()};
                const LineInstance euclidean = LineInstance::make(in.name(), tasks, straight, in.capacity(), start);
                const Solution e = solveLines(euclidean, "auto", SolveOptions{}).solution;
                euclideanMoves += solutionCost(in, e) - passMetres(in, e);
                SolveOptions o;
                const Solution w = solveLines(in, "written", o).solution, nn = solveLines(in, "nn", o).solution;
                tWritten += controllable(stitchPhase(p, w), w, in.numTasks(), p.unitChangeSeconds);
                tNn += controllable(stitchPhase(p, nn), nn, in.numTasks(), p.unitChangeSeconds);
                tAuto += controllable(p.trajectory, p.result.solution, in.numTasks(), p.unitChangeSeconds);
                for (size_t k = 0; k < std::size(kSegments); ++k) bySegment[k] += p.trajectory.secondsOf(kSegments[k]);
                change += p.unitChangeSeconds;
            }
            vsWritten.push_back(1 - autoMoves / written), vsNn.push_back(1 - autoMoves / nn), vsLong.push_back(autoMoves / longMoves - 1);
            timeVsWritten.push_back(1 - tAuto / tWritten), timeVsNn.push_back(1 - tAuto / tNn), planSeconds.push_back(seconds);
            std::printf("| %s | %zu | %d | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f %% less | %.0f %% less | %+.2f %% | %.0f / %.0f / %.0f | %.0f | %.1f |\n", name.c_str(),
                        plan.phases.size(), tasks, plan.nails(), written, nn, euclideanMoves, autoMoves, longMoves, bound, 100 * vsWritten.back(), 100 * vsNn.back(),
                        100 * vsLong.back(), tWritten, tNn, tAuto, plan.cycleSeconds(), seconds);
            char row[512];
            std::snprintf(row, sizeof row, "| %s | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |", name.c_str(), plan.cycleSeconds(), bySegment[0], bySegment[1],
                          bySegment[2], bySegment[3], bySegment[4], bySegment[5], change);
            cycleRows.push_back(row);
        } catch (const Error& e) {
            std::printf("| %s | refused: %s |\n", name.c_str(), e.what());
        }
        std::fflush(stdout);
    }
    std::printf("\n| element | auto's cycle s | travel | pass | nail | approach | retract | refill | unit changes |\n|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& r : cycleRows) std::printf("%s\n", r.c_str());
    std::printf("\nmedians over %zu elements: moves %.0f %% below the written order, %.0f %% below nearest neighbour, %+.2f %% from the best long ls; "
                "controllable time %.0f %% below written, %.0f %% below nearest neighbour; plan %.1f s\n",
                vsWritten.size(), 100 * median(vsWritten), 100 * median(vsNn), 100 * median(vsLong), 100 * median(timeVsWritten),
                100 * median(timeVsNn), median(planSeconds));
    return 0;
}
