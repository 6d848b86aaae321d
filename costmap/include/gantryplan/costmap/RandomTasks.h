#pragma once
// Scaling runs: the same workcell with other tasks.
#include <cstdint>

#include "gantryplan/environments/Workcell.h"

namespace gantryplan {

// `workcell` with its tasks replaced by `count` random ones (demand 5..11 nails) at the storage's
// height, uniform over the workspace 10 cm in from its edges, each clear of the obstacles and
// reachable from the storage per the exact oracle (redrawn otherwise). Deterministic by seed.
Workcell withRandomReachableTasks(Workcell workcell, int count, std::uint64_t seed);

}  // namespace gantryplan
