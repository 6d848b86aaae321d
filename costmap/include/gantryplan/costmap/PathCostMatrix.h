#pragma once
// A travel-cost matrix between the storage (node 0) and the tasks of a workcell, with the
// collision-free path behind every entry (kept for trajectory stitching). Builders fill a draft
// and `finish` it: the one place that enforces what every matrix guarantees — symmetric,
// closed under shortest paths, every path running from the point above its first node to the
// point above its last with the length its cost says, and every task reachable from the storage.
// A continued plan's matrix also has a start (the point above where the tool came to rest) with a
// one-way path to every node, held to the same guarantees, the storage reachable from it.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/lowlevel/TravelPlanner.h"

namespace gantryplan {

// paths[i][j]: the travel-height polyline from travelPoint(i) to travelPoint(j).
using PathTable = std::vector<std::vector<std::vector<Point3>>>;

class PathCostMatrix {
public:
    // A draft for `workcell`: every pair unknown (infinite) but i -> i (cost 0, one point).
    PathCostMatrix(std::string builder, const Workcell& workcell);

    // Sets the move i -> j and its reverse; the cost is the path's length.
    void setPath(int i, int j, std::vector<Point3> path);
    // Gives the draft a start at `travelPoint` (every path from it unknown) / sets the path from
    // the start to node j.
    void setStart(const Point3& travelPoint);
    void setStartPath(int j, std::vector<Point3> path);
    // Closes the draft under shortest paths (concatenating paths), counts straight and detour
    // pairs, and checks the post-conditions above: UnreachableTaskError naming every task the
    // storage cannot reach; InternalError when a path does not match its entry.
    void finish(const Workcell& workcell);

    const std::string& builder() const { return builder_; }
    int nodes() const { return static_cast<int>(cost_.size()); }
    double cost(int i, int j) const { return cost_[static_cast<size_t>(i)][static_cast<size_t>(j)]; }
    const std::vector<std::vector<double>>& costs() const { return cost_; }
    // The path from node i to node j; InputError for a node that does not exist (callers outside
    // the library, Python among them, pass indices of their own).
    const std::vector<Point3>& path(int i, int j) const;
    const PathTable& paths() const { return paths_; }
    bool hasStart() const { return !startCost_.empty(); }
    const Point3& startPoint() const { return startPoint_; }
    double startCost(int j) const { return startCost_.at(static_cast<size_t>(j)); }
    const std::vector<double>& startCosts() const { return startCost_; }
    const std::vector<Point3>& startPath(int j) const { return startPaths_.at(static_cast<size_t>(j)); }
    const std::vector<std::vector<Point3>>& startPaths() const { return startPaths_; }
    int straightPairs() const { return straightPairs_; }  // pairs whose path is one straight segment
    int detourPairs() const { return detourPairs_; }
    // The workcell's SDVRP instance with this matrix (every solver runs on it unchanged).
    Instance instance(const Workcell& workcell) const;

    double seconds = 0;      // build time
    bool fromCache = false;  // read from a cache entry instead of built

private:
    std::string builder_;
    std::vector<std::vector<double>> cost_;
    PathTable paths_;
    Point3 startPoint_;
    std::vector<double> startCost_;  // empty without a start
    std::vector<std::vector<Point3>> startPaths_;
    int straightPairs_ = 0, detourPairs_ = 0;
};

struct CostMapOptions {
    // Safety margin the tool is grown by horizontally, m; < 0 = half the planner's check step
    // (what makes sampled checks prove continuous moves free). Every builder plans for the same
    // grown tool, so their matrices are comparable.
    double toolMargin = -1.0;
    // The clearance the tool keeps from every obstacle, m (docs/lowlevel.md "Clearance"): it grows
    // the tool in every check, beneath any margin the checks need to be safe.
    double clearance = 0.0;
    double margin(double mapResolution) const {
        return clearance + (toolMargin >= 0 ? toolMargin : 0.5 * planner.resolvedStep(mapResolution));
    }
    int threads = 2;
    std::uint64_t seed = 1;
    PlannerSettings planner;
    std::function<void(int done, int total)> progress;
    std::function<void(const std::string& line)> warn;  // e.g. a cache entry that had to be rebuilt; null = silent
};

// Tasks no collision-free path reaches from the storage, by id and position.
class UnreachableTaskError : public InputError {
public:
    UnreachableTaskError(const std::string& message, std::vector<int> nodes = {})
        : InputError(message), nodes_(std::move(nodes)) {}
    const std::vector<int>& nodes() const { return nodes_; }  // the unreachable nodes (0: the storage, from the start)

private:
    std::vector<int> nodes_;
};

class CostMatrixBuilder {
public:
    virtual ~CostMatrixBuilder() = default;
    virtual std::string name() const = 0;
    // Settings that change the result (part of the cache key).
    virtual std::string settingsKey(const CostMapOptions& options) const = 0;
    virtual PathCostMatrix build(const Workcell& workcell, const CostMapOptions& options) const = 0;
};

// "euclidean", "rrtstar" or "oracle"; throws InputError otherwise.
std::unique_ptr<CostMatrixBuilder> makeCostMatrixBuilder(const std::string& name);

// How one matrix differs from a reference of the same workcell: relative differences per pair.
struct MatrixDifference {
    double mean = 0, maxAbsolute = 0;  // of (cost - reference) / reference over the pairs i < j
    int worstFrom = 0, worstTo = 0;
};
MatrixDifference compareMatrices(const PathCostMatrix& matrix, const PathCostMatrix& reference);

// Pairs whose path is longer than the straight line, and their mean ratio path / straight line.
struct DetourSummary {
    int pairs = 0, blocked = 0;
    double meanRatioBlocked = 1.0;
};
DetourSummary detourSummary(const PathCostMatrix& matrix, const Workcell& workcell);

}  // namespace gantryplan
