#pragma once
#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

// The paper's NN baseline: from the current position go to the nearest task with remaining
// demand (ties: lowest task index), deliver min(remaining, magazine), return to storage when the
// magazine is empty or every task is done. A continued plan (StartState.h) begins at its start
// with the nails left in the magazine.
class NearestNeighbourSolver final : public Solver {
public:
    std::string name() const override { return "nn"; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
};

}  // namespace gantryplan
