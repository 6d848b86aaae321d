#pragma once
#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

// The paper's GA baseline in its usual SDVRP form. Chromosome: a permutation of the tasks.
// Decoder: follow the permutation, deliver min(remaining demand, magazine), return to the storage
// when the magazine is empty (so the task at a refill is split). Population 100, tournament
// selection of size 3, order crossover (rate 0.9), swap or inversion mutation (rate 0.2), the 2
// best survive unchanged; budget options.iterationLimit generations (default 400) or the time limit.
class GeneticSolver final : public Solver {
public:
    std::string name() const override { return "ga"; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;

    static constexpr int kPopulation = 100;
    static constexpr int kDefaultGenerations = 400;
};

}  // namespace gantryplan
