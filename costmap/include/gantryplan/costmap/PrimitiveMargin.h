#pragma once
// How much the cost-matrix builders grow the tool against the workcell's primitives in their
// continuous checks under geometry "exact" (ToolCollisionChecker's exact margin, the oracle's
// growth). The default CostMapOptions margin, half the check step, is there to make sampled
// checks prove continuous moves free; exact segment decisions need none, so only a margin asked
// for explicitly (toolMargin >= 0) applies, on top of the clearance the tool keeps. Point checks, and with them OMPL's sampled
// tree edges and the sensed map, keep CostMapOptions::margin.
#include "gantryplan/costmap/PathCostMatrix.h"

namespace gantryplan {

inline double exactPrimitiveMargin(const CostMapOptions& options) {
    return options.clearance + (options.toolMargin >= 0 ? options.toolMargin : 0.0);
}

// The margin of the planners' point checks: half the check step, so that sampled checks are safe,
// unless the workcell is decided exactly everywhere (geometry "exact", no sensed map): then tree
// edges are checked continuously too (TravelPlane) and the planners see the real tool.
inline double plannerPointMargin(const Workcell& workcell, const CostMapOptions& options, double mapResolution) {
    if (workcell.geometry == ObstacleGeometry::Exact && !workcell.octomapFile) return exactPrimitiveMargin(options);
    return options.margin(mapResolution);
}

}  // namespace gantryplan
