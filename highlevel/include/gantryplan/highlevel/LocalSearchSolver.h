#pragma once
#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

// Split-aware ruin-and-recreate with simulated annealing (string removals around a seed task,
// greedy per-nail-cost reinsertion that splits deliveries across routes with spare capacity,
// merges deliveries to a task already on the route, or opens a route), followed by intra-route
// 2-opt. Works on the metric closure; reports pass-through visits on non-metric matrices.
// Budget: options.iterationLimit (default 3000 x tasks) and options.timeLimitSeconds.
// Deterministic by options.seed for a given iteration budget.
class LocalSearchSolver final : public Solver {
public:
    struct Settings {
        // Of the annealing chains, how many start from options.warmStart (when it is valid and
        // cheaper than the solver's own nearest-neighbour start); the others start from its own.
        // All of them by default; fewer hedge a warm start in a worse basin than the own start's.
        int warmStartChains = kChains;
    };
    static constexpr int kChains = 4;

    LocalSearchSolver() = default;
    explicit LocalSearchSolver(Settings settings) : settings_(settings) {}
    std::string name() const override { return "ls"; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;

private:
    Settings settings_;
};

}  // namespace gantryplan
