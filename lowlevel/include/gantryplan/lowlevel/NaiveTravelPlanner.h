#pragma once
// The baseline the benchmarks compare the production planner against: plain RRT* for a fixed
// time per pair, no straight-segment test, no corner samples, no shortening (OMPL's path as it
// comes). Not for production use.
#include "gantryplan/lowlevel/TravelPlanner.h"

namespace gantryplan {

class NaiveTravelPlanner final : public PairPlanner {
public:
    NaiveTravelPlanner(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& workcell, PlannerSettings settings,
                       double secondsPerPair);
    ~NaiveTravelPlanner() override;
    PlannedPath plan(const Point3& from, const Point3& to, std::uint64_t seed) override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gantryplan
