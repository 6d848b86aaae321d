#pragma once
// A whole plan of a shipped scenario made in-process, for the tests of what `plan` writes from one
// (the viewer page): workcell, occupancy map, path-cost matrix, nearest-neighbour sequence and the
// stitched trajectory. Fast builders only; the pipeline's own tests cover RRT* and the solvers.
#include <memory>
#include <string>

#include "costmap/PathCostMatrix.h"
#include "environments/Workcell.h"
#include "highlevel/Solution.h"
#include "lowlevel/Trajectory.h"

namespace octomap {
class OcTree;
}

namespace gantryplan::test {

struct ScenarioPlan {
    Workcell workcell;
    std::shared_ptr<octomap::OcTree> map;
    PathCostMatrix matrix;
    Solution solution;
    Trajectory trajectory;
};

// `scenario`: a file name under environments/scenarios; `costs`: "oracle" or "euclidean". `edit`
// may change the workcell before anything is built from it.
ScenarioPlan planScenario(const std::string& scenario, const std::string& costs, void (*edit)(Workcell&) = nullptr);

}  // namespace gantryplan::test
