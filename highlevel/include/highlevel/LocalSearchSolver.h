#pragma once
#include "highlevel/Solver.h"

namespace gantryplan {

// Split-aware ruin-and-recreate with simulated annealing (string removals around a seed task,
// greedy per-nail-cost reinsertion that splits deliveries across routes with spare capacity,
// merges deliveries to a task already on the route, or opens a route), followed by intra-route
// 2-opt. Works on the metric closure; reports pass-through visits on non-metric matrices.
// Budget: options.iterationLimit (default 3000 x tasks) and options.timeLimitSeconds.
// Deterministic by options.seed for a given iteration budget.
class LocalSearchSolver final : public Solver {
public:
    std::string name() const override { return "ls"; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
};

}  // namespace gantryplan
