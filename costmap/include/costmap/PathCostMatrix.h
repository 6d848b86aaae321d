#pragma once
// A travel-cost matrix between the storage (node 0) and the tasks of a workcell, with the
// collision-free path behind every entry (kept for trajectory stitching).
#include <functional>
#include <string>
#include <vector>

#include "environments/Workcell.h"
#include "highlevel/InputError.h"
#include "highlevel/Instance.h"
#include "lowlevel/TravelPlanner.h"

namespace gantryplan {

struct PathCostMatrix {
    std::string builder;
    std::vector<std::vector<double>> cost;                 // metres, symmetric
    std::vector<std::vector<std::vector<Point3>>> paths;   // paths[i][j]: travelPoint(i) .. travelPoint(j)
    double seconds = 0;
    int straightPairs = 0, detourPairs = 0;
    bool fromCache = false;

    int nodes() const { return static_cast<int>(cost.size()); }
    // The workcell's SDVRP instance with this matrix (every solver runs on it unchanged).
    Instance instance(const Workcell& workcell) const;
};

struct CostMapOptions {
    // Safety margin the tool is grown by horizontally, m; < 0 = half the planner's check step
    // (what makes sampled checks prove continuous moves free). Every builder plans for the same
    // grown tool, so their matrices are comparable.
    double toolMargin = -1.0;
    double margin(double mapResolution) const { return toolMargin >= 0 ? toolMargin : 0.5 * planner.resolvedStep(mapResolution); }
    int threads = 2;
    std::uint64_t seed = 1;
    PlannerSettings planner;
    std::function<void(int done, int total)> progress;
};

// Tasks no collision-free path reaches from the storage, by id and position.
class UnreachableTaskError : public InputError {
public:
    using InputError::InputError;
};

class CostMatrixBuilder {
public:
    virtual ~CostMatrixBuilder() = default;
    virtual std::string name() const = 0;
    // Settings that change the result (part of the cache key).
    virtual std::string settingsKey(const CostMapOptions& options) const = 0;
    virtual PathCostMatrix build(const Workcell& workcell, const CostMapOptions& options) const = 0;
};

// "euclidean", "rrtstar" or "oracle"; throws std::invalid_argument otherwise.
std::unique_ptr<CostMatrixBuilder> makeCostMatrixBuilder(const std::string& name);

// Floyd–Warshall on the matrix, concatenating paths where a detour through another node is shorter.
void closeUnderShortestPaths(PathCostMatrix& matrix);
// Throws UnreachableTaskError naming every task whose cost from the storage is infinite.
void requireAllReachable(const PathCostMatrix& matrix, const Workcell& workcell);

}  // namespace gantryplan
