#pragma once
#include "gantryplan/costmap/PathCostMatrix.h"

namespace gantryplan {

// Straight moves at travel height, ignoring obstacles (the paper's assumption).
class EuclideanCostBuilder final : public CostMatrixBuilder {
public:
    std::string name() const override { return "euclidean"; }
    std::string settingsKey(const CostMapOptions&) const override { return "euclidean-v1"; }
    PathCostMatrix build(const Workcell& workcell, const CostMapOptions& options) const override;
};

}  // namespace gantryplan
