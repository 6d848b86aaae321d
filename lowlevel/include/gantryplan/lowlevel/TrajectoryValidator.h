#pragma once
// Independent re-validation of a stitched trajectory: continuity in space and time, the per-axis
// velocity and acceleration limits, and the tool body against the workcell map at fine spacing
// (with the checker the caller gives, normally the real tool with no safety margin). It does not
// reuse the planners' motion validators. Every segment starts at rest except the first, which
// must continue the velocity the tool has when the trajectory begins (zero for a fresh plan).
#include <string>
#include <vector>

#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/lowlevel/Trajectory.h"

namespace gantryplan {

struct TrajectoryCheck {
    bool valid = true;
    long long poses = 0;          // tool poses collision-checked
    double maxVelocityRatio = 0;  // max over axes and segments of |v_i| / vmax_i
    double maxAccelerationRatio = 0;
    std::string problem;  // first violation, empty when valid
};

// At most this many tool poses are checked; a finer step is an InputError before any check.
inline constexpr double kMaxValidationPoses = 5e7;

TrajectoryCheck validateTrajectory(const Trajectory& trajectory, const ToolCollisionChecker& checker, const AxisLimits& limits,
                                   double stepMetres, const Point3& initialVelocity = {});

// The vertical moves every plan makes at each node (0 = storage, i = task i) between its work
// point and the point above it at travel height (descent, nailing, retract), checked every
// `stepMetres` like a trajectory: the nodes where `checker` finds the tool colliding. A plan
// refuses those before it plans anything.
std::vector<int> nodesWithBlockedVerticalMoves(const Workcell& workcell, const ToolCollisionChecker& checker, double stepMetres);

}  // namespace gantryplan
