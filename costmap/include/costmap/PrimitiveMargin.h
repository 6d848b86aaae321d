#pragma once
// How much the cost-matrix builders grow the tool against the workcell's primitives in their
// continuous checks under geometry "exact" (ToolCollisionChecker's exact margin, the oracle's
// growth). The default CostMapOptions margin, half the check step, is there to make sampled
// checks prove continuous moves free; exact segment decisions need none, so only a margin asked
// for explicitly (toolMargin >= 0) applies. Point checks, and with them OMPL's sampled tree
// edges and the sensed map, keep CostMapOptions::margin.
#include "costmap/PathCostMatrix.h"

namespace gantryplan {

inline double exactPrimitiveMargin(const CostMapOptions& options) { return options.toolMargin >= 0 ? options.toolMargin : 0.0; }

}  // namespace gantryplan
