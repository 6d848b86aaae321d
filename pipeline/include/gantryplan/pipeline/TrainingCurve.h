#pragma once
// A policy training run's log (`gantryplan train` appends to PREFIX.log.csv every evaluation) and
// its picture: train cost, and the validation gap to the reference (or the validation cost when
// the run had no reference), against the training step.
#include <filesystem>
#include <string>
#include <vector>

namespace gantryplan {

struct TrainingLogRow {
    long long step = 0, instances = 0;
    double elapsedSeconds = 0, instancesPerSecond = 0;
    double trainCost = 0, baselineCost = 0;  // m, batch means over the evaluation window
    double validationCost = 0;               // m, greedy on the validation set; NaN without one
    double validationGap = 0;                // fraction above the reference; NaN without one
};

struct TrainingLog {
    std::string file;
    std::vector<TrainingLogRow> rows;  // in file order
};

// Columns are found by header name (step, instances, elapsed_s, instances_per_s, train_cost,
// baseline_cost, val_greedy_cost, val_gap; others are ignored); "nan" is a valid value. Throws
// InputError naming the file and the line and column of the first bad cell or the missing column.
TrainingLog readTrainingLog(const std::filesystem::path& file);

// Two panels over one step axis: train cost (m) above; validation gap (%) below, or validation
// cost (m) when no row has a gap. Rows with NaN in a series are left out of that series' line
// (<polyline class="series train|validation">).
std::string trainingCurveSvg(const TrainingLog& log, const std::string& title);

}  // namespace gantryplan
