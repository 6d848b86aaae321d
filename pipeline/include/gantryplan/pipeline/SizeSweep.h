#pragma once
// The size sweep (docs/benchmarks.md): frames of each kind and size, open and cluttered with
// exact-oracle path costs; every solver at its time budget against a reference — the proven
// optimum where the exact solver proves it, else the best of several long local-search runs.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/environments/Frame.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/highlevel/SolverRegistry.h"

namespace gantryplan {

struct SweepCell {
    int tasks = 20;  // the target: floors hit it exactly, walls and tables vary around it
    FrameKind kind = FrameKind::Floor;
    bool cluttered = false;     // obstacles of the families in turn, oracle path costs
    std::string label() const;  // e.g. "floor-100-cluttered"
};

// The workcell families of the sweep's cluttered cells by default (`bench sizes --families`), in
// turn: every family but open.
std::vector<WorkcellFamily> clutteredSweepFamilies();

// `count` instances of the cell, deterministic by seed.
std::vector<Instance> sweepInstances(const SweepCell& cell, std::uint64_t seed, int count,
                                     const std::vector<WorkcellFamily>& families);

// A solver at a time budget: "ls@1" is ls with 1 s per instance; a bare name runs with `defaultSeconds`.
struct BudgetedSolver {
    std::string label;
    std::shared_ptr<const Solver> solver;
    double seconds = 0;
};
std::vector<BudgetedSolver> budgetedSolvers(const std::vector<std::string>& specs, const SolverRegistry& registry,
                                            double defaultSeconds);

struct SweepReference {
    std::vector<double> cost;  // per instance
    int proven = 0;            // instances whose reference is a proven optimum
};
// The exact solver's proven optimum (within `exactSeconds`) where the instance is small enough,
// else (or when it does not prove it) the best of `runs` local-search runs of `seconds` each
// (different seeds, annealing over the whole time).
SweepReference sweepReference(const std::vector<Instance>& instances, double exactSeconds, double seconds, int runs,
                              const std::function<void(int, int)>& progress = {});

struct SweepResult {
    std::string solver;
    double meanGap = 0, maxGap = 0, meanSeconds = 0;  // gap to the reference, per instance
    std::vector<double> cost, seconds;                // per instance, in the instances' order
};
std::vector<SweepResult> runSweepCell(const std::vector<Instance>& instances, const SweepReference& reference,
                                      const std::vector<BudgetedSolver>& solvers,
                                      const std::function<void(int, int)>& progress = {});

}  // namespace gantryplan
