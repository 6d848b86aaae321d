#include "gantryplan/lowlevel/NaiveTravelPlanner.h"

#include <chrono>

#include "TravelPlane.h"

namespace gantryplan {

struct NaiveTravelPlanner::Impl {
    std::unique_ptr<travel::TravelPlane> plane;
    double range = 0, seconds = 0, goalBias = 0;
};

NaiveTravelPlanner::NaiveTravelPlanner(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& w,
                                       PlannerSettings settings, double secondsPerPair)
    : impl_(std::make_unique<Impl>()) {
    const double step = settings.resolvedStep(checker->mapResolution());
    impl_->range = settings.range > 0 ? settings.range : defaultSteeringRange(w);
    impl_->seconds = secondsPerPair;
    impl_->goalBias = settings.goalBias;
    impl_->plane = std::make_unique<travel::TravelPlane>(std::move(checker), w, step);
}

NaiveTravelPlanner::~NaiveTravelPlanner() = default;

PlannedPath NaiveTravelPlanner::plan(const Point3& fromTip, const Point3& toTip, std::uint64_t seed) {
    const travel::TravelPlane& plane = *impl_->plane;
    const Point3 from{fromTip.x, fromTip.y, plane.z()}, to{toTip.x, toTip.y, plane.z()};
    PlannedPath out;
    if (!plane.checker().isFree(from) || !plane.checker().isFree(to)) return out;
    travel::SamplerSettings uniform;  // no corner samples; RRT*'s usual goal bias
    uniform.seed = seed;
    uniform.goal = to;
    uniform.goalBias = impl_->goalBias;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(impl_->seconds);
    out.waypoints = plane.rrtStar(from, to, impl_->range, uniform, [&](double) {
        ++out.iterations;
        return std::chrono::steady_clock::now() > deadline;
    });
    out.found = !out.waypoints.empty();
    out.length = pathLength(out.waypoints);
    return out;
}

}  // namespace gantryplan
