#pragma once
// What both travel planners share: OMPL's view of the travel plane (the 2D state space over the
// workspace, collision checks at travel height) and an RRT* run with the project's own seeded
// sampler. Private to lowlevel: OMPL stays out of the public headers.
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace gantryplan::travel {

namespace ob = ompl::base;

// Where samples come from: uniform over the workspace, with a share drawn at the goal and a share
// at `corners` (none: uniform only).
struct SamplerSettings {
    std::uint64_t seed = 1;
    Point3 goal;
    double goalBias = 0.0;
    const std::vector<Point3>* corners = nullptr;
    double cornerBias = 0.0;
};

class TravelPlane {
public:
    // Edges are checked every `step` metres with `checker` at height `z`.
    TravelPlane(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& workcell, double step);

    double z() const { return z_; }
    const ToolCollisionChecker& checker() const { return *checker_; }

    // One RRT* run from `from` to `to` (both at travel height) with steering distance `range`,
    // stopped by `stop` (called once per iteration with the planner's best cost so far, infinite
    // before a solution). Returns the waypoints of an exact solution, or nothing.
    std::vector<Point3> rrtStar(const Point3& from, const Point3& to, double range, const SamplerSettings& sampling,
                                const std::function<bool(double bestCost)>& stop) const;

private:
    std::shared_ptr<const ToolCollisionChecker> checker_;
    double z_ = 0;
    std::shared_ptr<ob::RealVectorStateSpace> space_;
    ob::SpaceInformationPtr si_;
};

}  // namespace gantryplan::travel
