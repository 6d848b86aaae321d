#pragma once
// The training log PREFIX.log.csv (docs/formats.md), opened at the step a run starts from, so that
// a run killed at any moment leaves a log that a resumed run continues without a gap or a repeat:
// the header is written and flushed when the log is created, and rows of steps after the start
// (written by a run killed after its last checkpoint, which the resumed run trains again) are
// dropped. A fresh run (step 0) starts a fresh log.
#include <filesystem>
#include <fstream>

namespace gantryplan::policy {

inline constexpr const char* kTrainingLogHeader =
    "step,instances,elapsed_s,instances_per_s,train_cost,baseline_cost,val_greedy_cost,val_gap";

// The log ready for appending rows. InputError naming the file when an existing log is not one
// (another header, a bad step cell); IoError when it cannot be written.
std::ofstream openTrainingLog(const std::filesystem::path& path, long long startStep);

}  // namespace gantryplan::policy
