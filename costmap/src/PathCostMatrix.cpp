#include "gantryplan/costmap/PathCostMatrix.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/EuclideanCostBuilder.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"

namespace gantryplan {

namespace {
bool near(const Point3& a, const Point3& b) { return euclideanDistance(a, b) <= 1e-9 * (1.0 + std::fabs(a.x) + std::fabs(a.y)); }
}  // namespace

PathCostMatrix::PathCostMatrix(std::string builder, const Workcell& workcell) : builder_(std::move(builder)) {
    const size_t n = workcell.tasks.size() + 1;
    cost_.assign(n, std::vector<double>(n, std::numeric_limits<double>::infinity()));
    paths_.assign(n, std::vector<std::vector<Point3>>(n));
    for (size_t i = 0; i < n; ++i) cost_[i][i] = 0, paths_[i][i] = {workcell.travelPoint(static_cast<int>(i))};
}

void PathCostMatrix::setPath(int i, int j, std::vector<Point3> path) {
    const double length = pathLength(path);
    cost_[static_cast<size_t>(i)][static_cast<size_t>(j)] = cost_[static_cast<size_t>(j)][static_cast<size_t>(i)] = length;
    paths_[static_cast<size_t>(j)][static_cast<size_t>(i)].assign(path.rbegin(), path.rend());
    paths_[static_cast<size_t>(i)][static_cast<size_t>(j)] = std::move(path);
}

void PathCostMatrix::setStart(const Point3& travelPoint) {
    startPoint_ = travelPoint;
    startCost_.assign(cost_.size(), std::numeric_limits<double>::infinity());
    startPaths_.assign(cost_.size(), {});
}

void PathCostMatrix::setStartPath(int j, std::vector<Point3> path) {
    if (!hasStart()) throw InternalError("path-cost matrix (" + builder_ + "): a start path without a start");
    startCost_.at(static_cast<size_t>(j)) = pathLength(path);
    startPaths_.at(static_cast<size_t>(j)) = std::move(path);
}

void PathCostMatrix::finish(const Workcell& w) {
    const int n = nodes();
    if (n != static_cast<int>(w.tasks.size()) + 1)
        throw InternalError("path-cost matrix of " + std::to_string(n) + " nodes for " + w.describe() + " with " +
                            std::to_string(w.tasks.size()) + " tasks");
    // Every move a builder (or a cache entry) set must run between its own nodes' points: checked
    // before the closure, which would otherwise route around a bad entry and hide it.
    auto requireMatching = [&](const char* stage) {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                if (i == j || !std::isfinite(cost_[i][j])) continue;
                const auto& p = paths_[i][j];
                if (p.size() < 2 || !near(p.front(), w.travelPoint(i)) || !near(p.back(), w.travelPoint(j)) ||
                    std::fabs(pathLength(p) - cost_[i][j]) > 1e-7 * (1.0 + cost_[i][j]))
                    throw InternalError("path-cost matrix (" + builder_ + "): " + stage + " path " + std::to_string(i) +
                                        " -> " + std::to_string(j) + " does not run between its nodes' points");
            }
    };
    auto requireMatchingStart = [&](const char* stage) {
        for (int j = 0; j < n && hasStart(); ++j) {
            if (!std::isfinite(startCost_[j])) continue;
            const auto& p = startPaths_[j];
            if (p.empty() || !near(p.front(), startPoint_) || !near(p.back(), w.travelPoint(j)) ||
                std::fabs(pathLength(p) - startCost_[j]) > 1e-7 * (1.0 + startCost_[j]))
                throw InternalError("path-cost matrix (" + builder_ + "): " + stage + " path from the start to " +
                                    std::to_string(j) + " does not run from the start to its node's point");
        }
    };
    requireMatching("the");
    requireMatchingStart("the");
    // Floyd–Warshall, concatenating paths where a detour through another node is shorter (RRT*
    // may miss a route that exists through another task's point; a solver must never see a
    // matrix that breaks the triangle inequality between its own moves).
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                if (i == j || i == k || j == k) continue;
                const double via = cost_[i][k] + cost_[k][j], direct = cost_[i][j];
                const bool shorter = std::isfinite(direct) ? via < direct - 1e-9 * (1 + direct) : std::isfinite(via);
                if (!shorter) continue;
                cost_[i][j] = via;
                std::vector<Point3> path = paths_[i][k];
                path.insert(path.end(), paths_[k][j].begin() + 1, paths_[k][j].end());
                paths_[i][j] = std::move(path);
            }
    // One canonical form: every cost is its forward path's length, the reverse move its mirror
    // (so a matrix read back from its paths, e.g. from a cache, is identical to the one built).
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (std::isfinite(cost_[i][j])) setPath(i, j, paths_[i][j]);
    requireMatching("the closed");
    // The start's ways close over the closed matrix: to j through any node k.
    if (hasStart()) {
        const std::vector<double> direct = startCost_;
        const std::vector<std::vector<Point3>> directPaths = startPaths_;
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                if (k == j || !std::isfinite(direct[k]) || !std::isfinite(cost_[k][j])) continue;
                const double via = direct[k] + cost_[k][j];
                if (std::isfinite(startCost_[j]) && via >= startCost_[j] - 1e-9 * (1 + startCost_[j])) continue;
                std::vector<Point3> path = directPaths[k];
                path.insert(path.end(), paths_[k][j].begin() + 1, paths_[k][j].end());
                startPaths_[j] = std::move(path);
                startCost_[j] = pathLength(startPaths_[j]);
            }
        requireMatchingStart("the closed");
    }
    straightPairs_ = detourPairs_ = 0;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (std::isfinite(cost_[i][j])) (paths_[i][j].size() == 2 ? straightPairs_ : detourPairs_)++;
    std::ostringstream bad;
    std::vector<int> unreachable;
    for (int i = 1; i < n; ++i)
        if (!std::isfinite(cost_[0][i])) {
            const Point3& p = w.tasks[static_cast<size_t>(i - 1)].position;
            bad << (unreachable.empty() ? "" : "; ") << "task " << i << " at (" << p.x << ", " << p.y << ")";
            unreachable.push_back(i);
        }
    if (!unreachable.empty())
        throw UnreachableTaskError(w.describe() + ": no collision-free path from the storage reaches " + bad.str(),
                                   unreachable);
    if (hasStart() && !std::isfinite(startCost_[0]))
        throw UnreachableTaskError(w.describe() + ": no collision-free path from the tool's position (" +
                                       std::to_string(startPoint_.x) + ", " + std::to_string(startPoint_.y) + ") reaches the storage",
                                   {0});
}

Instance PathCostMatrix::instance(const Workcell& workcell) const {
    return workcell.euclideanInstance().withCostMatrix(cost_, builder_);
}

std::unique_ptr<CostMatrixBuilder> makeCostMatrixBuilder(const std::string& name) {
    if (name == "euclidean") return std::make_unique<EuclideanCostBuilder>();
    if (name == "rrtstar") return std::make_unique<RrtStarCostBuilder>();
    if (name == "oracle") return std::make_unique<OracleCostBuilder>();
    throw InputError("cost builder '" + name + "' is not one of euclidean, rrtstar, oracle");
}

MatrixDifference compareMatrices(const PathCostMatrix& m, const PathCostMatrix& reference) {
    if (m.nodes() != reference.nodes()) throw InternalError("compareMatrices: matrices of different workcells");
    MatrixDifference d;
    int pairs = 0;
    for (int i = 0; i < m.nodes(); ++i)
        for (int j = i + 1; j < m.nodes(); ++j, ++pairs) {
            const double rel = (m.cost(i, j) - reference.cost(i, j)) / reference.cost(i, j);
            d.mean += rel;
            if (std::fabs(rel) > d.maxAbsolute) d.maxAbsolute = std::fabs(rel), d.worstFrom = i, d.worstTo = j;
        }
    if (pairs) d.mean /= pairs;
    return d;
}

DetourSummary detourSummary(const PathCostMatrix& m, const Workcell& w) {
    DetourSummary s;
    double ratio = 0;
    for (int i = 0; i < m.nodes(); ++i)
        for (int j = i + 1; j < m.nodes(); ++j, ++s.pairs) {
            const double straight = euclideanDistance(w.travelPoint(i), w.travelPoint(j), 2);
            if (m.cost(i, j) > straight * (1 + 1e-9)) ++s.blocked, ratio += m.cost(i, j) / straight;
        }
    if (s.blocked) s.meanRatioBlocked = ratio / s.blocked;
    return s;
}

const std::vector<Point3>& PathCostMatrix::path(int i, int j) const {
    const int n = static_cast<int>(paths_.size());
    if (i < 0 || j < 0 || i >= n || j >= n)
        throw InputError("path(" + std::to_string(i) + ", " + std::to_string(j) + "): the matrix has nodes 0.." + std::to_string(n - 1));
    return paths_[static_cast<size_t>(i)][static_cast<size_t>(j)];
}

}  // namespace gantryplan
