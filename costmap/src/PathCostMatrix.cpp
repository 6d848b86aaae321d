#include "costmap/PathCostMatrix.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "costmap/EuclideanCostBuilder.h"
#include "costmap/OracleCostBuilder.h"
#include "costmap/RrtStarCostBuilder.h"

namespace gantryplan {

Instance PathCostMatrix::instance(const Workcell& workcell) const {
    return workcell.euclideanInstance().withCostMatrix(cost, builder);
}

std::unique_ptr<CostMatrixBuilder> makeCostMatrixBuilder(const std::string& name) {
    if (name == "euclidean") return std::make_unique<EuclideanCostBuilder>();
    if (name == "rrtstar") return std::make_unique<RrtStarCostBuilder>();
    if (name == "oracle") return std::make_unique<OracleCostBuilder>();
    throw std::invalid_argument("cost builder '" + name + "' is not one of euclidean, rrtstar, oracle");
}

void closeUnderShortestPaths(PathCostMatrix& m) {
    const int n = m.nodes();
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                if (i == j || i == k || j == k) continue;
                const double via = m.cost[i][k] + m.cost[k][j], direct = m.cost[i][j];
                const bool shorter = std::isfinite(direct) ? via < direct - 1e-9 * (1 + direct) : std::isfinite(via);
                if (shorter) {
                    m.cost[i][j] = via;
                    std::vector<Point3> path = m.paths[i][k];
                    path.insert(path.end(), m.paths[k][j].begin() + 1, m.paths[k][j].end());
                    m.paths[i][j] = std::move(path);
                }
            }
}

void requireAllReachable(const PathCostMatrix& m, const Workcell& w) {
    std::ostringstream bad;
    int count = 0;
    for (int i = 1; i < m.nodes(); ++i)
        if (!std::isfinite(m.cost[0][i])) {
            const Point3& p = w.tasks[i - 1].position;
            bad << (count++ ? "; " : "") << "task " << i << " at (" << p.x << ", " << p.y << ")";
        }
    if (count)
        throw UnreachableTaskError("workcell '" + w.name + "': no collision-free path from the storage reaches " + bad.str());
}

}  // namespace gantryplan
