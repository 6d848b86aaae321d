#include "lowlevel/TravelPlanner.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <cmath>

#include "highlevel/Random.h"

namespace gantryplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

double PlannerSettings::resolvedStep(double mapResolution) const {
    return checkStep > 0 ? checkStep : std::min(0.025, mapResolution / 2);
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

namespace {
// Uniform sampling with goal bias from the project's own seeded generator.
class SeededSampler : public ob::StateSampler {
public:
    SeededSampler(const ob::StateSpace* space, std::uint64_t seed, const double* goal, double goalBias,
                  const std::vector<Point3>* corners, double cornerBias)
        : ob::StateSampler(space), rng_(seed), goalBias_(goalBias), corners_(corners), cornerBias_(cornerBias) {
        goal_[0] = goal[0];
        goal_[1] = goal[1];
    }
    void sampleUniform(ob::State* state) override {
        auto* s = state->as<ob::RealVectorStateSpace::StateType>();
        const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
        if (rng_.uniform01() < goalBias_) {
            s->values[0] = goal_[0];
            s->values[1] = goal_[1];
            return;
        }
        if (corners_ && !corners_->empty() && rng_.uniform01() < cornerBias_) {
            const Point3& c = (*corners_)[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(corners_->size()) - 1))];
            s->values[0] = c.x;
            s->values[1] = c.y;
            return;
        }
        s->values[0] = rng_.uniformReal(b.low[0], b.high[0]);
        s->values[1] = rng_.uniformReal(b.low[1], b.high[1]);
    }
    void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
        auto* s = state->as<ob::RealVectorStateSpace::StateType>();
        const auto* n = near->as<ob::RealVectorStateSpace::StateType>();
        for (int k = 0; k < 2; ++k) s->values[k] = n->values[k] + rng_.uniformReal(-distance, distance);
        space_->enforceBounds(state);
    }
    void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
        sampleUniformNear(state, mean, 2 * stdDev);
    }

private:
    Rng rng_;
    double goalBias_;
    double goal_[2];
    const std::vector<Point3>* corners_;
    double cornerBias_;
};
}  // namespace

struct TravelPlanner::Impl {
    std::shared_ptr<const ToolCollisionChecker> checker;  // the tree's edges, shortening, final path
    std::vector<Point3> corners;                          // convex obstacle corners at travel height
    const std::vector<Point3>* activeCorners = nullptr;   // what the sampler draws from (none: uniform only)
    double z = 0, step = 0, range = 0;
    std::shared_ptr<ob::RealVectorStateSpace> space;
    ob::SpaceInformationPtr si;
    std::uint64_t seed = 0;
    double goal[2] = {0, 0};
};

TravelPlanner::TravelPlanner(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& w, PlannerSettings settings)
    : impl_(std::make_unique<Impl>()), settings_(settings) {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    impl_->checker = std::move(checker);
    impl_->z = w.travelHeight;
    // Finer than the thinnest obstacle: voxels are the smallest features of the map.
    impl_->step = settings.resolvedStep(impl_->checker->mapResolution());
    if (impl_->checker->margin() * 2 < impl_->step - 1e-12)
        throw std::invalid_argument("travel planner: the collision checker's margin must be at least half the check step");
    settings_.checkStep = impl_->step;
    const double diagonal = std::hypot(w.workspaceMax.x - w.workspaceMin.x, w.workspaceMax.y - w.workspaceMin.y);
    impl_->range = settings.range > 0 ? settings.range : 0.15 * diagonal;
    impl_->space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, w.workspaceMin.x);
    bounds.setHigh(0, w.workspaceMax.x);
    bounds.setLow(1, w.workspaceMin.y);
    bounds.setHigh(1, w.workspaceMax.y);
    impl_->space->setBounds(bounds);
    Impl* impl = impl_.get();
    const double goalBias = settings.goalBias, cornerBias = settings.cornerBias;
    impl_->space->setStateSamplerAllocator([impl, goalBias, cornerBias](const ob::StateSpace* s) {
        return std::make_shared<SeededSampler>(s, impl->seed, impl->goal, goalBias, impl->activeCorners, cornerBias);
    });
    impl_->si = std::make_shared<ob::SpaceInformation>(impl_->space);
    // A millimetre outside: free for the tool, and a straight move between two corners along one
    // obstacle edge stays clear of it.
    if (settings.cornerBias > 0) impl_->corners = impl_->checker->travelPlaneCorners(1e-3);
    impl_->si->setStateValidityChecker([impl](const ob::State* state) {
        const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
        return impl->checker->isFree(Point3{s->values[0], s->values[1], impl->z});
    });
    // The tree checks its edges with the fine checker at the fine step, so a passage the tool fits
    // through is open to the tree too. (A tree tool grown by one more step, checked at twice the
    // step, was cheaper but closed passages a few millimetres wider than the tool: 6 % worst pair.)
    impl_->si->setStateValidityCheckingResolution(impl_->step / impl_->space->getMaximumExtent());
    impl_->si->setup();
}

TravelPlanner::~TravelPlanner() = default;

PlannedPath TravelPlanner::planNaive(const Point3& from, const Point3& to, std::uint64_t seed) {
    PlannedPath out;
    ob::ScopedState<ob::RealVectorStateSpace> start(impl_->space), goal(impl_->space);
    start[0] = from.x, start[1] = from.y, goal[0] = to.x, goal[1] = to.y;
    impl_->seed = seed;
    impl_->goal[0] = to.x;
    impl_->goal[1] = to.y;
    impl_->activeCorners = nullptr;  // the naive baseline samples uniformly
    auto pdef = std::make_shared<ob::ProblemDefinition>(impl_->si);
    pdef->setStartAndGoalStates(start, goal, 1e-9);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(impl_->si));
    auto planner = std::make_shared<og::RRTstar>(impl_->si);
    planner->setGoalBias(0.0);
    planner->setRange(impl_->range);
    planner->setProblemDefinition(pdef);
    planner->setup();
    planner->solve(ob::timedPlannerTerminationCondition(settings_.naiveSeconds));
    if (!pdef->hasExactSolution()) return out;
    auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t k = 0; k < path->getStateCount(); ++k) {
        const auto* s = path->getState(k)->as<ob::RealVectorStateSpace::StateType>();
        out.waypoints.push_back(Point3{s->values[0], s->values[1], impl_->z});
    }
    out.found = true;
    out.length = pathLength(out.waypoints);
    return out;
}

PlannedPath TravelPlanner::plan(const Point3& fromTip, const Point3& toTip, std::uint64_t seed) {
    const Point3 from{fromTip.x, fromTip.y, impl_->z}, to{toTip.x, toTip.y, impl_->z};
    PlannedPath out;
    if (!impl_->checker->isFree(from) || !impl_->checker->isFree(to)) return out;
    ob::ScopedState<ob::RealVectorStateSpace> start(impl_->space), goal(impl_->space);
    start[0] = from.x, start[1] = from.y, goal[0] = to.x, goal[1] = to.y;
    // Straight segment first: when free it is the exact shortest move.
    if (settings_.naiveSeconds > 0) return planNaive(from, to, seed);
    if (impl_->checker->isSegmentFree(from, to, impl_->step)) {
        out.found = out.straight = true;
        out.waypoints = {from, to};
        out.length = pathLength(out.waypoints);
        return out;
    }
    impl_->goal[0] = to.x;
    impl_->goal[1] = to.y;
    impl_->activeCorners = &impl_->corners;
    int successes = 0, wanted = settings_.bestOf;
    double worstFound = 0;
    for (int attempt = 0; attempt < settings_.attempts + wanted - 1 && successes < wanted; ++attempt) {
        impl_->seed = seed * 31 + static_cast<std::uint64_t>(attempt);
        auto pdef = std::make_shared<ob::ProblemDefinition>(impl_->si);
        pdef->setStartAndGoalStates(start, goal, 1e-9);
        pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(impl_->si));
        auto planner = std::make_shared<og::RRTstar>(impl_->si);
        planner->setGoalBias(0.0);  // goal bias comes from the seeded sampler instead
        planner->setRange(impl_->range);
        planner->setProblemDefinition(pdef);
        planner->setup();
        const int budget = settings_.iterations << std::min(attempt, 4);
        int iterations = 0, solvedAt = -1;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(settings_.maxSeconds);
        // RRT* evaluates the condition once per iteration: count iterations, stop a fixed number
        // after the first exact solution (or at the budget), with a wall-clock cap.
        ob::PlannerTerminationCondition ptc([&] {
            ++iterations;
            // RRT* hands its path to the problem definition only when it returns: watch its best cost.
            if (solvedAt < 0 && std::isfinite(planner->bestCost().value())) solvedAt = iterations;
            if (solvedAt >= 0 && iterations - solvedAt >= settings_.iterationsAfterSolution) return true;
            return iterations >= budget || std::chrono::steady_clock::now() > deadline;
        });
        planner->solve(ptc);
        out.iterations += iterations;
        if (!pdef->hasExactSolution()) continue;  // approximate paths are not solutions
        auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
        std::vector<Point3> waypoints;
        for (std::size_t k = 0; k < path->getStateCount(); ++k) {
            const auto* s = path->getState(k)->as<ob::RealVectorStateSpace::StateType>();
            waypoints.push_back(Point3{s->values[0], s->values[1], impl_->z});
        }
        waypoints.front() = from;
        waypoints.back() = to;
        waypoints = shortenPath(waypoints, *impl_->checker, impl_->step);
        if (!impl_->checker->isPathFree(waypoints, impl_->step)) continue;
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

}  // namespace gantryplan
