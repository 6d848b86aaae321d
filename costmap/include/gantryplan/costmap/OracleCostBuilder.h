#pragma once
#include "gantryplan/costmap/PathCostMatrix.h"

namespace gantryplan {

// Exact shortest moves at travel height for primitive obstacles: the voxelised footprints of the
// obstacles that meet the tool body, grown by the tool's half extents plus the safety margin of
// CostMapOptions (the same grown tool the RRT* builder plans for) (the tip's configuration-
// space obstacles, axis-aligned rectangles), a visibility graph over their corners and Dijkstra.
// Exact for box tools; for cylinder tools the growth is a square (slightly conservative).
// Geometry "exact": the real (unsnapped) footprints grown by the real tool (rectangles, rounded
// rectangles, discs; margin only when asked for, exactPrimitiveMargin) and the tangent graph's
// shortest paths among them (TangentGraph.h): the true geodesic, arcs followed within 1e-5.
// Refuses workcells with a real OctoMap file (no primitives to reason about).
class OracleCostBuilder final : public CostMatrixBuilder {
public:
    std::string name() const override { return "oracle"; }
    std::string settingsKey(const CostMapOptions& o) const override {
        return "oracle-v1 margin=" + std::to_string(o.toolMargin) + " clearance=" + std::to_string(o.clearance) +
               " step=" + std::to_string(o.planner.checkStep);
    }
    PathCostMatrix build(const Workcell& workcell, const CostMapOptions& options) const override;
};

}  // namespace gantryplan
