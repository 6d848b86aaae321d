#include "gantryplan/pipeline/Compare.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/pipeline/Plan.h"
#include "gantryplan/pipeline/PlanPicture.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan {

Comparison compareSequencing(const std::vector<Workcell>& cells, const std::vector<PathCostMatrix>& matrices,
                             const std::vector<BenchEntry>& solvers, const std::function<void(int, int)>& progress) {
    Comparison c;
    double worstExtra = -1e18;
    const int n = static_cast<int>(cells.size());
    int done = 0;
    for (size_t s = 0; s < solvers.size(); ++s) {
        const Solver& solver = *solvers[s].solver;
        CompareSummary summary;
        summary.solver = solvers[s].label;
        summary.maxExtra = -1e18;
        for (int i = 0; i < n; ++i) {
            const Instance pathInstance = matrices[static_cast<size_t>(i)].instance(cells[static_cast<size_t>(i)]);
            const SolveResult byEuclid = solveValidated(solver, cells[static_cast<size_t>(i)].euclideanInstance(), {});
            const SolveResult byPath = solveValidated(solver, pathInstance, {});
            CompareRow row{cells[static_cast<size_t>(i)].name, summary.solver, solutionCost(pathInstance, byEuclid.solution),
                           byPath.cost, 0, !(byEuclid.solution == byPath.solution)};
            row.extra = row.euclideanSequenceOnPathCosts / row.pathSequence - 1.0;
            // The rows are solver-major: the first solver's row of workcell i is rows[i].
            const double reference = s == 0 ? row.euclideanSequenceOnPathCosts : c.rows[static_cast<size_t>(i)].euclideanSequenceOnPathCosts;
            row.savingOverReference = reference / row.pathSequence - 1.0;
            summary.meanExtra += row.extra;
            summary.meanSavingOverReference += row.savingOverReference;
            summary.maxExtra = std::max(summary.maxExtra, row.extra);
            summary.orderDiffers += row.orderDiffers;
            ++summary.workcells;
            if (s == 0 && row.extra > worstExtra)
                worstExtra = row.extra, c.worst = i, c.worstEuclidean = byEuclid.solution, c.worstPath = byPath.solution;
            c.rows.push_back(row);
            if (progress) progress(++done, n * static_cast<int>(solvers.size()));
        }
        if (summary.workcells) summary.meanExtra /= summary.workcells, summary.meanSavingOverReference /= summary.workcells;
        c.summaries.push_back(summary);
    }
    return c;
}

std::vector<NamedFile> renderComparisonFiles(const Comparison& c, const std::vector<Workcell>& cells,
                                             const std::vector<PathCostMatrix>& matrices, const std::string& description) {
    std::ostringstream md, csv;
    csv << "workcell,solver,euclidean_sequence_on_path_costs_m,path_sequence_m,extra,order_differs,saving_over_reference\n";
    for (const CompareRow& r : c.rows)
        csv << r.workcell << "," << r.solver << "," << std::setprecision(8) << r.euclideanSequenceOnPathCosts << ","
            << r.pathSequence << "," << r.extra << "," << r.orderDiffers << "," << r.savingOverReference << "\n";
    const std::string first = c.summaries.empty() ? std::string() : c.summaries.front().solver;
    md << "| solver | workcells | mean extra travel of Euclidean sequencing | max extra | order differs | path sequence's saving over "
       << first << "'s Euclidean sequence |\n"
       << "| --- | --- | --- | --- | --- | --- |\n";
    for (const CompareSummary& s : c.summaries)
        md << std::fixed << std::setprecision(2) << "| " << s.solver << " | " << s.workcells << " | " << 100 * s.meanExtra
           << " % | " << 100 * s.maxExtra << " % | " << s.orderDiffers << "/" << s.workcells << " | " << 100 * s.meanSavingOverReference
           << " % |\n";
    md << "\n" << description << "; negative extra means the heuristic happened to do better on the Euclidean matrix. The last column"
       << " prices every solver's path sequence against one sequence, " << first << "'s Euclidean one (the first solver's own"
       << " extra).\n";
    const Workcell& cell = cells[static_cast<size_t>(c.worst)];
    const PathCostMatrix& matrix = matrices[static_cast<size_t>(c.worst)];
    const Instance worstInstance = matrix.instance(cell);
    auto legend = [&](const Solution& s) {
        std::ostringstream l;
        l << std::fixed << std::setprecision(2) << "travel " << solutionCost(worstInstance, s) << " m (path costs)";
        return std::vector<std::string>{l.str()};
    };
    const std::string svg =
        planSvg(cell, {PlanPanel{cell.name + ": " + first + " on Euclidean costs", tourPaths(matrix, c.worstEuclidean), legend(c.worstEuclidean)},
                       PlanPanel{cell.name + ": " + first + " on path costs", tourPaths(matrix, c.worstPath), legend(c.worstPath)}});
    return {{"compare.md", md.str()}, {"compare.csv", csv.str()}, {"compare.svg", svg}};
}

std::string toString(SequenceSource source) {
    switch (source) {
        case SequenceSource::Euclidean: return "euclidean";
        case SequenceSource::Distance: return "distance-optimal";
        case SequenceSource::Time: return "time-optimal";
    }
    return "?";
}

ObjectiveComparison compareObjectives(const std::vector<Workcell>& cells, const std::vector<PathCostMatrix>& matrices,
                                      const std::vector<BenchEntry>& solvers, const MotionSettings& motion,
                                      const StitchSettings& stitch, const std::function<void(int, int)>& progress) {
    ObjectiveComparison c;
    c.motion = motion;
    c.motion.objective = Objective::Time;
    const int total = static_cast<int>(cells.size() * solvers.size());
    int done = 0;
    for (size_t i = 0; i < cells.size(); ++i) {
        const Workcell& cell = cells[i];
        const Instance pathInstance = matrices[i].instance(cell);
        const auto table = buildMoveTable(cell, buildOccupancyMap(cell), matrices[i], c.motion, stitch, CostMapOptions{});
        const Instance sources[3] = {cell.euclideanInstance(), pathInstance, table->instance(cell)};  // by SequenceSource
        for (const BenchEntry& entry : solvers) {
            ObjectiveRow row{cell.name, entry.label, {}, {}};
            for (int s = 0; s < 3; ++s) {
                const SolveResult result = solveValidated(*entry.solver, sources[s], {});
                row.metres[s] = solutionCost(pathInstance, result.solution);
                row.seconds[s] = stitchMoves(cell, stitchStops(result.solution), table->moves(), stitch, c.motion.blendTolerance).duration();
            }
            c.rows.push_back(row);
            if (progress) progress(++done, total);
        }
    }
    return c;
}

std::string objectiveComparisonMarkdown(const ObjectiveComparison& c) {
    std::ostringstream md;
    md << "Executed with " << c.motion.describe() << ".\n\n"
       << "| solver | sequenced on | workcells | mean distance (path costs) | mean cycle time | cycle time over the time-optimal sequence (mean / max) |\n"
       << "| --- | --- | --- | --- | --- | --- |\n";
    std::vector<std::string> solvers;
    for (const ObjectiveRow& r : c.rows)
        if (std::find(solvers.begin(), solvers.end(), r.solver) == solvers.end()) solvers.push_back(r.solver);
    for (const std::string& solver : solvers)
        for (int s = 0; s < 3; ++s) {
            double metres = 0, seconds = 0, extra = 0, worst = -1e18;
            int n = 0;
            for (const ObjectiveRow& r : c.rows) {
                if (r.solver != solver) continue;
                metres += r.metres[s], seconds += r.seconds[s];
                const double e = r.seconds[s] / r.seconds[2] - 1;
                extra += e, worst = std::max(worst, e), ++n;
            }
            md << std::fixed << std::setprecision(2) << "| " << solver << " | " << toString(static_cast<SequenceSource>(s)) << " | " << n
               << " | " << metres / n << " m | " << seconds / n << " s | " << 100 * extra / n << " % / " << 100 * worst << " % |\n";
        }
    return md.str();
}

std::string objectiveComparisonCsv(const ObjectiveComparison& c) {
    std::ostringstream csv;
    csv << "workcell,solver,sequenced_on,distance_m,cycle_time_s\n" << std::setprecision(10);
    for (const ObjectiveRow& r : c.rows)
        for (int s = 0; s < 3; ++s)
            csv << r.workcell << "," << r.solver << "," << toString(static_cast<SequenceSource>(s)) << "," << r.metres[s] << ","
                << r.seconds[s] << "\n";
    return csv.str();
}

}  // namespace gantryplan
