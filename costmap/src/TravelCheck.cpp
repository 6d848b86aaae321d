#include "gantryplan/costmap/TravelCheck.h"

#include <octomap/OcTree.h>

#include "gantryplan/costmap/PrimitiveMargin.h"
#include "gantryplan/environments/WorkcellMap.h"

namespace gantryplan {

TravelCheck travelCheck(const Workcell& w, const CostMapOptions& options, std::shared_ptr<const octomap::OcTree> map) {
    TravelCheck check;
    check.map = map ? std::move(map) : buildOccupancyMap(w);
    check.step = options.planner.resolvedStep(check.map->getResolution());
    check.checker = ToolCollisionChecker(check.map, w, plannerPointMargin(w, options, check.map->getResolution()), exactPrimitiveMargin(options))
                        .withTravelPlane(w.travelHeight);
    return check;
}

}  // namespace gantryplan
