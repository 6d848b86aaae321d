#pragma once
// Route first, cluster second (Beasley 1983): one short closed tour from the storage location
// through every task, ignoring the magazine. Cut into runs, it gives regions that follow the
// frame's shape — a long wall is served end to end by runs along it, not by wedges across it.
#include <vector>

#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

// The tasks in the order of a closed tour from the storage (node 0) and back: nearest neighbour,
// then 2-opt and or-opt moves (runs of 1-3 tasks, either way round) to each task's 8 nearest
// neighbours, restarted from 50 double-bridge kicks of the best tour (iterated local search), and
// a last descent over every move — no 2-opt or or-opt move shortens the result — within a fixed
// budget of move evaluations (which binds only at thousands of tasks). Reads only the cost matrix
// (taken as symmetric); deterministic.
std::vector<int> giantTour(const Instance& instance);

// The cost of the closed tour storage -> order... -> storage.
double giantTourCost(const Instance& instance, const std::vector<int>& order);

}  // namespace gantryplan
