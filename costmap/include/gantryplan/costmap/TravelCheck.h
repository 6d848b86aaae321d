#pragma once
// The check a path between two nodes must pass at travel height, as the builders plan it: the
// tool (grown by the planners' margins, costmap/PrimitiveMargin.h) against the workcell's map and
// primitives, every `step` along the path. Cached and carried-over paths are re-checked with it
// (costmap/CostMatrixCache.h, costmap/IncrementalCosts.h).
#include <memory>
#include <vector>

#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

struct TravelCheck {
    std::shared_ptr<const octomap::OcTree> map;
    std::shared_ptr<const ToolCollisionChecker> checker;
    double step = 0;
    bool isFree(const std::vector<Point3>& path) const { return checker->isPathFree(path, step); }
};

// `map`: the workcell's occupancy map when the caller has it, else it is built.
TravelCheck travelCheck(const Workcell& workcell, const CostMapOptions& options,
                        std::shared_ptr<const octomap::OcTree> map = nullptr);

}  // namespace gantryplan
