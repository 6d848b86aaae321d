#pragma once
#include "gantryplan/costmap/PathCostMatrix.h"

namespace gantryplan {

// Collision-free path costs: straight segment when free, else OMPL RRT* + shortening, for every
// pair in parallel (one planner per thread), then symmetric and closed under shortest paths.
class RrtStarCostBuilder final : public CostMatrixBuilder {
public:
    RrtStarCostBuilder() = default;
    // The benchmarks' baseline instead: NaiveTravelPlanner for this many seconds per pair.
    static RrtStarCostBuilder naive(double secondsPerPair);

    std::string name() const override { return naiveSeconds_ > 0 ? "rrtstar-naive" : "rrtstar"; }
    std::string settingsKey(const CostMapOptions& options) const override;
    PathCostMatrix build(const Workcell& workcell, const CostMapOptions& options) const override;

private:
    double naiveSeconds_ = 0;
};

}  // namespace gantryplan
