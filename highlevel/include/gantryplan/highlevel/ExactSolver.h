#pragma once
#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

// Proven-optimal SDVRP by route enumeration, column-generation bound and reduced-cost fixing,
// with the final route-selection MIP solved by COIN-OR CBC (docs/exact-solver.md explains why it is
// exact). Limits: at most 20 tasks with non-zero demand. Status Optimal only when proven; on a
// time limit it returns the incumbent with the best proven lower bound.
class ExactSolver final : public Solver {
public:
    std::string name() const override { return "exact"; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
};

}  // namespace gantryplan
