#pragma once
// The solvers of nail lines (highlevel/LineInstance.h; docs/lines.md "Solvers"), by name:
//   written  the tasks in their order, each first nail to last, a refill whenever the magazine is
//            empty: what a machine that does not sequence runs (a baseline, never `auto`'s pick)
//   nn       nearest neighbour: the nearest end of a line not yet nailed, refill when empty
//   ls       iterated local search over pass sequences (flip a line, move lines, reverse a run of
//            lines), each sequence priced with its best refills (PassPricer)
//   ga       a memetic genetic algorithm over pass sequences: order crossover, each child descended
//   exact    every pass sequence of up to 7 lines: the best among pass sequences (not claimed
//            optimal: a sequence of shots may beat it)
//   auto     exact up to 7 lines, ls beyond
// Every result is checked by the validator before it is returned (InternalError otherwise).
#include <string>
#include <vector>

#include "gantryplan/highlevel/LineInstance.h"
#include "gantryplan/highlevel/PassSequence.h"
#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

const std::vector<std::string>& lineSolverNames();
// InputError naming the solver and the ones there are when `solver` plans no lines.
void requireLineSolver(const std::string& solver);
// InputError naming the solver and the ones there are for a name that plans no lines.
SolveResult solveLines(const LineInstance& instance, const std::string& solver, const SolveOptions& options);

// The solvers themselves (one file each in highlevel/src/lines/).
PassOrder nearestNeighbourOrder(const LineInstance& instance);
SolveResult solveLinesLocally(const LineInstance& instance, const SolveOptions& options);
SolveResult solveLinesGenetically(const LineInstance& instance, const SolveOptions& options);
SolveResult solveLinesExactly(const LineInstance& instance, const SolveOptions& options);
constexpr int kMaxExactLines = 7;

}  // namespace gantryplan
