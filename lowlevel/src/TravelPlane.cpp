#include "TravelPlane.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "gantryplan/core/Random.h"

namespace gantryplan::travel {

namespace og = ompl::geometric;

namespace {
// Uniform sampling with goal and corner bias from the project's own seeded generator: OMPL's
// random streams are process-global, so runs would depend on what ran before.
class SeededSampler : public ob::StateSampler {
public:
    SeededSampler(const ob::StateSpace* space, const SamplerSettings& s) : ob::StateSampler(space), s_(s), rng_(s.seed) {}

    void sampleUniform(ob::State* state) override {
        auto* v = state->as<ob::RealVectorStateSpace::StateType>();
        const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
        if (rng_.uniform01() < s_.goalBias) {
            v->values[0] = s_.goal.x;
            v->values[1] = s_.goal.y;
            return;
        }
        if (s_.corners && !s_.corners->empty() && rng_.uniform01() < s_.cornerBias) {
            const Point3& c = (*s_.corners)[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(s_.corners->size()) - 1))];
            v->values[0] = c.x;
            v->values[1] = c.y;
            return;
        }
        v->values[0] = rng_.uniformReal(b.low[0], b.high[0]);
        v->values[1] = rng_.uniformReal(b.low[1], b.high[1]);
    }
    void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
        auto* v = state->as<ob::RealVectorStateSpace::StateType>();
        const auto* n = near->as<ob::RealVectorStateSpace::StateType>();
        for (int k = 0; k < 2; ++k) v->values[k] = n->values[k] + rng_.uniformReal(-distance, distance);
        space_->enforceBounds(state);
    }
    void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
        sampleUniformNear(state, mean, 2 * stdDev);
    }

private:
    SamplerSettings s_;
    Rng rng_;
};

// Tree edges decided by the checker's continuous segment test (exact geometry): the tree then
// enters every gap the real tool fits through, with no margin to close the narrow ones.
class ExactMotionValidator : public ob::MotionValidator {
public:
    ExactMotionValidator(const ob::SpaceInformationPtr& si, const ToolCollisionChecker* checker, double z, double step)
        : ob::MotionValidator(si), checker_(checker), z_(z), step_(step) {}
    bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
        const auto* a = s1->as<ob::RealVectorStateSpace::StateType>();
        const auto* b = s2->as<ob::RealVectorStateSpace::StateType>();
        const bool free = checker_->isSegmentFree(Point3{a->values[0], a->values[1], z_}, Point3{b->values[0], b->values[1], z_}, step_);
        free ? ++valid_ : ++invalid_;
        return free;
    }
    bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& lastValid) const override {
        // Only RRT*'s approximate paths ask where a blocked edge stops; none is kept as a solution.
        if (checkMotion(s1, s2)) return true;
        if (lastValid.first) si_->copyState(lastValid.first, s1);
        lastValid.second = 0.0;
        return false;
    }

private:
    const ToolCollisionChecker* checker_;
    double z_, step_;
};

// RRT* drawing from a sampler handed to it, so the seed travels with each run instead of living
// in state the space's sampler allocator reads.
class SeededRrtStar : public og::RRTstar {
public:
    using og::RRTstar::RRTstar;
    void useSampler(ob::StateSamplerPtr sampler) { sampler_ = std::move(sampler); }
};
}  // namespace

TravelPlane::TravelPlane(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& w, double step)
    : checker_(std::move(checker)), z_(w.travelHeight) {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    space_ = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, w.workspaceMin.x);
    bounds.setHigh(0, w.workspaceMax.x);
    bounds.setLow(1, w.workspaceMin.y);
    bounds.setHigh(1, w.workspaceMax.y);
    space_->setBounds(bounds);
    si_ = std::make_shared<ob::SpaceInformation>(space_);
    const ToolCollisionChecker* c = checker_.get();
    const double z = z_;
    si_->setStateValidityChecker([c, z](const ob::State* state) {
        const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
        return c->isFree(Point3{s->values[0], s->values[1], z});
    });
    si_->setStateValidityCheckingResolution(step / space_->getMaximumExtent());
    if (c->decidesSegmentsExactly()) si_->setMotionValidator(std::make_shared<ExactMotionValidator>(si_, c, z, step));
    si_->setup();
}

std::vector<Point3> TravelPlane::rrtStar(const Point3& from, const Point3& to, double range, const SamplerSettings& sampling,
                                         const std::function<bool(double)>& stop) const {
    ob::ScopedState<ob::RealVectorStateSpace> start(space_), goal(space_);
    start[0] = from.x, start[1] = from.y, goal[0] = to.x, goal[1] = to.y;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    pdef->setStartAndGoalStates(start, goal, 1e-9);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
    auto planner = std::make_shared<SeededRrtStar>(si_);
    planner->setGoalBias(0.0);  // goal bias comes from the seeded sampler
    planner->setRange(range);
    planner->setProblemDefinition(pdef);
    planner->setup();
    planner->useSampler(std::make_shared<SeededSampler>(space_.get(), sampling));
    planner->solve(ob::PlannerTerminationCondition([&] { return stop(planner->bestCost().value()); }));
    if (!pdef->hasExactSolution()) return {};  // approximate paths are not solutions
    std::vector<Point3> waypoints;
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t k = 0; k < path->getStateCount(); ++k) {
        const auto* s = path->getState(k)->as<ob::RealVectorStateSpace::StateType>();
        waypoints.push_back(Point3{s->values[0], s->values[1], z_});
    }
    return waypoints;
}

}  // namespace gantryplan::travel
