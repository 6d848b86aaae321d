#pragma once
// What Euclidean sequencing costs in cluttered workcells: each workcell is sequenced by the same
// solver on its Euclidean matrix and on its path-cost matrix, and both sequences are priced on
// the path costs (what the robot really travels). A solver's own two sequences say how much that
// solver gains from path costs; a weak Euclidean decode then shows as a large gain. So every path
// sequence is also priced against one common sequence, the first solver's Euclidean one (with
// `exact` first, the Euclidean optimum): what planning on path costs with this solver saves over
// the best Euclidean plan.
#include <functional>
#include <string>
#include <vector>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"
#include "gantryplan/pipeline/BenchBatch.h"

namespace gantryplan {

struct CompareRow {
    std::string workcell, solver;
    double euclideanSequenceOnPathCosts = 0, pathSequence = 0;  // metres, both on the path costs
    double extra = 0;                                           // euclidean / path - 1
    bool orderDiffers = false;
    double savingOverReference = 0;  // (the first solver's Euclidean sequence on the path costs) / path - 1
};

struct CompareSummary {
    std::string solver;
    int workcells = 0, orderDiffers = 0;
    double meanExtra = 0, maxExtra = 0;
    double meanSavingOverReference = 0;
};

struct Comparison {
    std::vector<CompareRow> rows;
    std::vector<CompareSummary> summaries;  // one per solver, in order; the first is the reference
    // The workcell where the first solver's Euclidean sequence loses most, with both sequences.
    int worst = 0;
    Solution worstEuclidean, worstPath;
};

// `matrices[i]` is the path-cost matrix of `cells[i]`.
Comparison compareSequencing(const std::vector<Workcell>& cells, const std::vector<PathCostMatrix>& matrices,
                             const std::vector<BenchEntry>& solvers,
                             const std::function<void(int done, int total)>& progress = {});

// Euclidean, distance-optimal and time-optimal sequencing side by side (`compare --objective
// time`): each workcell is sequenced by each solver on its Euclidean matrix, its path-cost matrix
// and the time matrix of `motion` (MoveTable), and each sequence is priced in metres on the path
// costs and in seconds of execution (the whole stitched trajectory under `motion`: moves, feeds,
// nails, refills).
enum class SequenceSource { Euclidean, Distance, Time };
std::string toString(SequenceSource source);

struct ObjectiveRow {
    std::string workcell, solver;
    double metres[3] = {0, 0, 0};  // by SequenceSource
    double seconds[3] = {0, 0, 0};
};

struct ObjectiveComparison {
    MotionSettings motion;
    std::vector<ObjectiveRow> rows;
};

ObjectiveComparison compareObjectives(const std::vector<Workcell>& cells, const std::vector<PathCostMatrix>& matrices,
                                      const std::vector<BenchEntry>& solvers, const MotionSettings& motion,
                                      const StitchSettings& stitch,
                                      const std::function<void(int done, int total)>& progress = {});
// A markdown table (means per solver and sequence, with the cycle time over the time-optimal
// sequence's) and a CSV with one row per workcell, solver and sequence.
std::string objectiveComparisonMarkdown(const ObjectiveComparison& comparison);
std::string objectiveComparisonCsv(const ObjectiveComparison& comparison);

// compare.md (summary table + `description`), compare.csv (one row per workcell and solver) and
// compare.svg (the worst workcell, both sequences side by side).
std::vector<NamedFile> renderComparisonFiles(const Comparison& comparison, const std::vector<Workcell>& cells,
                                             const std::vector<PathCostMatrix>& matrices, const std::string& description);

}  // namespace gantryplan
