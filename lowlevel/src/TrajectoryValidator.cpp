#include "gantryplan/lowlevel/TrajectoryValidator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
std::string describe(const Point3& p) {
    std::ostringstream s;
    s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return s.str();
}
}  // namespace

TrajectoryCheck validateTrajectory(const Trajectory& trajectory, const ToolCollisionChecker& checker,
                                   const AxisLimits& limits, double step, const Point3& initialVelocity) {
    if (!(step > 0)) throw InputError("validation step must be positive");
    // Counted before any is checked: a step too fine for the trajectory is refused, not run.
    double estimated = 0;
    for (const TrajectorySegment& s : trajectory.segments()) estimated += std::ceil(s.length() / step) + 1;
    if (!(estimated <= kMaxValidationPoses)) {
        std::ostringstream what;
        what << "re-validating the trajectory every " << step << " m would check " << estimated << " tool poses, at most "
             << kMaxValidationPoses << " (a larger validation step)";
        throw InputError(what.str());
    }
    TrajectoryCheck check;
    auto fail = [&](const std::string& what) {
        if (check.valid) check.valid = false, check.problem = what;
    };
    Point3 at = trajectory.startPosition();
    double time = 0;
    const auto& segments = trajectory.segments();
    {
        const Point3 v = trajectory.startVelocity();
        if (std::abs(v.x - initialVelocity.x) > 1e-6 || std::abs(v.y - initialVelocity.y) > 1e-6 ||
            std::abs(v.z - initialVelocity.z) > 1e-6)
            fail("the first segment does not continue the tool's velocity " + describe(initialVelocity));
    }
    Point3 velocity = trajectory.startVelocity();  // where the previous segment left the tool
    const double vmax[3] = {limits.maxVelocity.x, limits.maxVelocity.y, limits.maxVelocity.z};
    const double amax[3] = {limits.maxAcceleration.x, limits.maxAcceleration.y, limits.maxAcceleration.z};
    auto axis = [](const Point3& p, int i) { return i == 0 ? p.x : i == 1 ? p.y : p.z; };
    // Where a limit is first exceeded, for the message.
    std::string overVelocity, overAcceleration;
    auto note = [&](std::string& where, double ratio, const std::string& name, double start) {
        if (ratio > 1 + 1e-9 && where.empty())
            where = " (first in " + name + " at " + std::to_string(start) + " s: " + std::to_string(100 * ratio) + " % of it)";
    };
    for (size_t k = 0; k < segments.size(); ++k) {
        const TrajectorySegment& s = segments[k];
        const std::string name = "segment " + std::to_string(k) + " (" + toString(s.kind) + ")";
        if (std::abs(s.from.x - at.x) > 1e-9 || std::abs(s.from.y - at.y) > 1e-9 || std::abs(s.from.z - at.z) > 1e-9)
            fail(name + " starts away from where the previous one ended");
        if (std::abs(s.startTime - time) > 1e-9 || !(s.duration >= 0)) fail(name + " breaks the time line");
        at = s.to;
        time = s.startTime + s.duration;
        const double length = s.length();
        int poses = std::max(1, static_cast<int>(std::ceil(length / step)));
        if (s.profile == SegmentProfile::ConstantAcceleration) {
            // A blend piece: velocity linear in time (its extremes at the ends), acceleration constant.
            const Point3 v0 = s.startVelocity, v1 = s.endVelocity(), a = s.constantAcceleration;
            if (std::abs(v0.x - velocity.x) > 1e-6 || std::abs(v0.y - velocity.y) > 1e-6 || std::abs(v0.z - velocity.z) > 1e-6)
                fail(name + " does not continue the velocity the tool has");
            const Point3 reached{s.from.x + v0.x * s.duration + 0.5 * a.x * s.duration * s.duration,
                                 s.from.y + v0.y * s.duration + 0.5 * a.y * s.duration * s.duration,
                                 s.from.z + v0.z * s.duration + 0.5 * a.z * s.duration * s.duration};
            if (std::abs(reached.x - s.to.x) > 1e-6 || std::abs(reached.y - s.to.y) > 1e-6 || std::abs(reached.z - s.to.z) > 1e-6)
                fail(name + " has a speed profile that does not match its ends");
            for (int i = 0; i < 3; ++i) {
                check.maxVelocityRatio = std::max({check.maxVelocityRatio, std::abs(axis(v0, i)) / vmax[i], std::abs(axis(v1, i)) / vmax[i]});
                check.maxAccelerationRatio = std::max(check.maxAccelerationRatio, std::abs(axis(a, i)) / amax[i]);
                note(overVelocity, check.maxVelocityRatio, name, s.startTime);
                note(overAcceleration, check.maxAccelerationRatio, name, s.startTime);
            }
            velocity = v1;
            // Poses no further apart along the curve than `step`.
            poses = std::max(1, static_cast<int>(std::ceil(s.peakSpeed * s.duration / step)));
            for (int i = 0; i <= poses; ++i) {
                const Point3 p = Trajectory::stateAt(s, s.duration * i / poses).position;
                ++check.poses;
                if (!checker.isFree(p)) {
                    fail(name + ": the tool collides or leaves the workspace at " + describe(p));
                    break;
                }
            }
            continue;
        }
        if (k > 0 && (std::abs(velocity.x) > 1e-6 || std::abs(velocity.y) > 1e-6 || std::abs(velocity.z) > 1e-6))
            fail(name + " starts at rest where the tool is still moving");
        if (s.entrySpeed != 0 && (k > 0 || s.entrySpeed < 0 || s.entrySpeed > s.peakSpeed + 1e-12))
            fail(name + " starts moving where it should start at rest");
        velocity = {};
        if (length > 0) {
            const double u[3] = {std::abs(s.to.x - s.from.x) / length, std::abs(s.to.y - s.from.y) / length,
                                 std::abs(s.to.z - s.from.z) / length};
            // A segment's direction is only known to the rounding of its end points: a halt braking
            // over 0.1 um at 3 m from the origin points within ~1e-8 of the way it was made. Ratios
            // are judged up to that (the bound of the subtraction), not up to 1e-9 alone.
            const double reach = std::max({std::abs(s.from.x), std::abs(s.from.y), std::abs(s.from.z), std::abs(s.to.x),
                                           std::abs(s.to.y), std::abs(s.to.z), 1.0});
            const double resolvable = 1 + 8 * std::numeric_limits<double>::epsilon() * reach / length;
            for (int i = 0; i < 3; ++i) {
                check.maxVelocityRatio = std::max(check.maxVelocityRatio, s.peakSpeed * u[i] / vmax[i] / resolvable);
                check.maxAccelerationRatio = std::max(check.maxAccelerationRatio, s.acceleration * u[i] / amax[i] / resolvable);
                note(overVelocity, check.maxVelocityRatio, name, s.startTime);
                note(overAcceleration, check.maxAccelerationRatio, name, s.startTime);
            }
            // The profile (entry speed up to the peak, cruise, brake to rest) must cover the segment
            // in its duration.
            const double v = s.peakSpeed, v0 = s.entrySpeed, a = s.acceleration;
            const double ramp = (v - v0) / a, brake = v / a;
            const double covered = (v * v - v0 * v0) / (2 * a) + v * (s.duration - ramp - brake) + v * v / (2 * a);
            if (std::abs(covered - length) > 1e-6 * std::max(1.0, length) || s.duration < ramp + brake - 1e-9)
                fail(name + " has a speed profile that does not match its length");
        }
        for (int i = 0; i <= poses; ++i) {
            const double f = static_cast<double>(i) / poses;
            const Point3 p{s.from.x + f * (s.to.x - s.from.x), s.from.y + f * (s.to.y - s.from.y), s.from.z + f * (s.to.z - s.from.z)};
            ++check.poses;
            if (!checker.isFree(p)) {
                fail(name + ": the tool collides or leaves the workspace at " + describe(p));
                break;
            }
        }
    }
    if (std::abs(velocity.x) > 1e-6 || std::abs(velocity.y) > 1e-6 || std::abs(velocity.z) > 1e-6)
        fail("the trajectory ends with the tool still moving");
    if (check.maxVelocityRatio > 1 + 1e-9) fail("an axis exceeds its velocity limit" + overVelocity);
    if (check.maxAccelerationRatio > 1 + 1e-9) fail("an axis exceeds its acceleration limit" + overAcceleration);
    return check;
}

std::vector<int> nodesWithBlockedVerticalMoves(const Workcell& w, const ToolCollisionChecker& checker, double step) {
    if (!(step > 0)) throw InputError("validation step must be positive");
    std::vector<int> blocked;
    for (int node = 0; node <= static_cast<int>(w.tasks.size()); ++node) {
        const Point3 work = node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position;
        if (!checker.isSegmentFree(work, w.travelPoint(node), step)) blocked.push_back(node);
    }
    return blocked;
}

}  // namespace gantryplan
