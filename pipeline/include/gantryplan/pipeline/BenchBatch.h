#pragma once
// Runs solvers over a batch of instances for the bench tables; an entry labelled "exact" gives
// the gap reference (its costs are the proven optima).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/highlevel/SolverRegistry.h"

namespace gantryplan {

struct SolverSummary {
    double distance = 0, time = 0, gap = 0, maxTime = 0;  // means (maxTime: max), metres / seconds
    int optimal = 0, equalToOptimum = 0, count = 0;
    std::vector<double> costs;  // per instance, batch order
};

struct BenchEntry {
    std::string label;
    std::shared_ptr<const Solver> solver;
};

// One entry per name, labelled by it, from `registry`.
std::vector<BenchEntry> benchEntries(const std::vector<std::string>& names, const SolverRegistry& registry);

// The per-solver table of a batch (entries in order), Markdown and CSV; `withMaxTime` adds the
// column of the slowest instance.
struct SummaryTables {
    std::string markdown, csv;
};
// `seconds`: the instances' costs are move times (the time objective), not metres.
SummaryTables summaryTables(const std::vector<BenchEntry>& entries, const std::map<std::string, SolverSummary>& summary,
                            bool withMaxTime, bool seconds = false);

// Every entry on every instance (seed 1, `timeLimit` seconds each), validated; gaps against the
// entry labelled "exact" when there is one. `batched`: an entry whose solver batches
// (Solver::solvesInBatches) solves the whole batch in one call, the same plans, its time then each
// instance's share of the batch's.
std::map<std::string, SolverSummary> runBatch(const std::vector<Instance>& batch, const std::vector<BenchEntry>& entries,
                                              double timeLimit, const std::function<void(int done, int total)>& progress = {},
                                              bool batched = false);

}  // namespace gantryplan
