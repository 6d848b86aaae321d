#include "gantryplan/lowlevel/TravelPlanner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "TravelPlane.h"
#include "gantryplan/core/Error.h"

namespace gantryplan {

double PlannerSettings::resolvedStep(double mapResolution) const {
    return checkStep > 0 ? checkStep : std::min(0.025, mapResolution / 2);
}

void PlannerSettings::validate() const {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw InputError("travel planner: " + what);
    };
    require(iterations >= 1 && iterations <= 10000000, "RRT* iterations must be 1..10000000");
    require(iterationsAfterSolution >= 0 && iterationsAfterSolution <= 10000000, "RRT* iterations after a solution must be 0..10000000");
    require(maxSeconds > 0 && maxSeconds <= 3600, "seconds per attempt must be in (0, 3600]");
    require(attempts >= 1 && attempts <= 20 && bestOf >= 1 && bestOf <= 20 && extraIfDisagree >= 0 && extraIfDisagree <= 20,
            "attempts and solutions per pair must be 1..20");
    require(disagreement >= 0 && disagreement <= 1, "disagreement must be in [0, 1]");
    require(checkStep == 0 || (checkStep >= 1e-4 && checkStep <= 1), "check step must be 0 (half a voxel) or in [0.0001, 1] m");
    require(goalBias >= 0 && goalBias <= 1, "goal bias must be in [0, 1]");
    require(cornerBias >= 0 && cornerBias <= 0.95, "corner bias must be in [0, 0.95]");
    require(range >= 0 && range <= 1e4, "steering range must be 0 (15 % of the diagonal) or at most 10 km");
}

double pathLength(const std::vector<Point3>& path) {
    double length = 0;
    for (size_t i = 1; i < path.size(); ++i)
        length += std::sqrt(std::pow(path[i].x - path[i - 1].x, 2) + std::pow(path[i].y - path[i - 1].y, 2) +
                            std::pow(path[i].z - path[i - 1].z, 2));
    return length;
}

std::vector<Point3> shortenPath(const std::vector<Point3>& input, const ToolCollisionChecker& checker, double step) {
    auto pull = [&](const std::vector<Point3>& p) {
        std::vector<Point3> out{p.front()};
        size_t i = 0;
        while (i + 1 < p.size()) {
            size_t j = p.size() - 1;
            while (j > i + 1 && !checker.isSegmentFree(p[i], p[j], step)) --j;
            out.push_back(p[j]);
            i = j;
        }
        return out;
    };
    std::vector<Point3> path = pull(input);
    // Relaxation: slide every corner towards the chord of its neighbours as far as both of its
    // segments stay free (bisection), then drop corners that became unnecessary. The path
    // tightens around the obstacle edges it bends at.
    for (int round = 0; round < 30 && path.size() > 2; ++round) {
        const double before = pathLength(path);
        // Midpoints let corners slide along edges. A sampled check is not inherited by the halves of
        // a segment (their samples fall elsewhere), so a midpoint is kept only when both halves pass.
        std::vector<Point3> dense{path.front()};
        for (size_t k = 1; k < path.size(); ++k) {
            const Point3 mid{0.5 * (path[k - 1].x + path[k].x), 0.5 * (path[k - 1].y + path[k].y), path[k].z};
            if (checker.isSegmentFree(path[k - 1], mid, step) && checker.isSegmentFree(mid, path[k], step)) dense.push_back(mid);
            dense.push_back(path[k]);
        }
        path = std::move(dense);
        for (size_t k = 1; k + 1 < path.size(); ++k) {
            const Point3 &u = path[k - 1], &w = path[k + 1], v = path[k];
            const double ux = w.x - u.x, uy = w.y - u.y, len2 = ux * ux + uy * uy;
            double t = len2 > 0 ? ((v.x - u.x) * ux + (v.y - u.y) * uy) / len2 : 0.5;
            t = std::clamp(t, 0.0, 1.0);
            const Point3 target{u.x + t * ux, u.y + t * uy, v.z};
            double lo = 0, hi = 1;
            for (int b = 0; b < 10; ++b) {
                const double mid = 0.5 * (lo + hi);
                const Point3 c{v.x + mid * (target.x - v.x), v.y + mid * (target.y - v.y), v.z};
                if (checker.isSegmentFree(u, c, step) && checker.isSegmentFree(c, w, step)) lo = mid;
                else hi = mid;
            }
            path[k] = Point3{v.x + lo * (target.x - v.x), v.y + lo * (target.y - v.y), v.z};
        }
        path = pull(path);
        if (pathLength(path) > before - 1e-5 * (1 + before)) break;
    }
    return path;
}


struct TravelPlanner::Impl {
    std::unique_ptr<travel::TravelPlane> plane;
    std::vector<Point3> corners;  // convex obstacle corners at travel height
    double step = 0, range = 0;
};

TravelPlanner::TravelPlanner(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& w, PlannerSettings settings)
    : impl_(std::make_unique<Impl>()), settings_(settings) {
    settings.validate();
    // Finer than the thinnest obstacle: voxels are the smallest features of the map.
    impl_->step = settings.resolvedStep(checker->mapResolution());
    if (!checker->decidesSegmentsExactly() && checker->margin() * 2 < impl_->step - 1e-12)
        throw InternalError("travel planner: the collision checker's margin must be at least half the check step");
    settings_.checkStep = impl_->step;
    impl_->range = settings.range > 0 ? settings.range : defaultSteeringRange(w);
    // A millimetre outside: free for the tool, and a straight move between two corners along one
    // obstacle edge stays clear of it.
    if (settings.cornerBias > 0) impl_->corners = checker->travelPlaneCorners(1e-3);
    // The tree checks its edges with the fine checker at the fine step, so a passage the tool fits
    // through is open to the tree too. (A tree tool grown by one more step, checked at twice the
    // step, was cheaper but closed passages a few millimetres wider than the tool: 6 % worst pair.)
    impl_->plane = std::make_unique<travel::TravelPlane>(std::move(checker), w, impl_->step);
}

TravelPlanner::~TravelPlanner() = default;

PlannedPath TravelPlanner::plan(const Point3& fromTip, const Point3& toTip, std::uint64_t seed) {
    const travel::TravelPlane& plane = *impl_->plane;
    const ToolCollisionChecker& checker = plane.checker();
    const Point3 from{fromTip.x, fromTip.y, plane.z()}, to{toTip.x, toTip.y, plane.z()};
    PlannedPath out;
    if (!checker.isFree(from) || !checker.isFree(to)) return out;
    // Straight segment first: when free it is the exact shortest move.
    if (checker.isSegmentFree(from, to, impl_->step)) {
        out.found = out.straight = true;
        out.waypoints = {from, to};
        out.length = pathLength(out.waypoints);
        return out;
    }
    travel::SamplerSettings sampling;
    sampling.goal = to;
    sampling.goalBias = settings_.goalBias;
    sampling.corners = &impl_->corners;
    sampling.cornerBias = settings_.cornerBias;
    int successes = 0, wanted = settings_.bestOf;
    double worstFound = 0;
    for (int attempt = 0; attempt < settings_.attempts + wanted - 1 && successes < wanted; ++attempt) {
        sampling.seed = seed * 31 + static_cast<std::uint64_t>(attempt);
        const int budget = settings_.iterations << std::min(attempt, 4);
        int iterations = 0, solvedAt = -1;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(settings_.maxSeconds);
        // RRT* evaluates the condition once per iteration: count iterations, stop a fixed number
        // after the first exact solution (or at the budget), with a wall-clock cap. RRT* hands its
        // path to the problem definition only when it returns, so its best cost tells when it solved.
        std::vector<Point3> waypoints = plane.rrtStar(from, to, impl_->range, sampling, [&](double bestCost) {
            ++iterations;
            if (solvedAt < 0 && std::isfinite(bestCost)) solvedAt = iterations;
            if (solvedAt >= 0 && iterations - solvedAt >= settings_.iterationsAfterSolution) return true;
            return iterations >= budget || std::chrono::steady_clock::now() > deadline;
        });
        out.iterations += iterations;
        if (waypoints.empty()) continue;
        waypoints.front() = from;
        waypoints.back() = to;
        waypoints = shortenPath(waypoints, checker, impl_->step);
        if (!checker.isPathFree(waypoints, impl_->step)) continue;
        ++successes;
        const double length = pathLength(waypoints);
        worstFound = std::max(worstFound, length);
        // Solutions that disagree lie in different homotopy classes: look for a better one still.
        if (successes == wanted && wanted == settings_.bestOf && settings_.extraIfDisagree > 0 &&
            worstFound > (1 + settings_.disagreement) * std::min(length, out.found ? out.length : length))
            wanted += settings_.extraIfDisagree;
        if (out.found && length >= out.length) continue;
        out.found = true;
        out.waypoints = std::move(waypoints);
        out.length = length;
    }
    return out;
}

double defaultSteeringRange(const Workcell& w) {
    return 0.15 * std::hypot(w.workspaceMax.x - w.workspaceMin.x, w.workspaceMax.y - w.workspaceMin.y);
}

}  // namespace gantryplan
