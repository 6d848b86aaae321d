#include "costmap/EuclideanCostBuilder.h"

#include "highlevel/Stopwatch.h"

namespace gantryplan {

PathCostMatrix EuclideanCostBuilder::build(const Workcell& w, const CostMapOptions&) const {
    Stopwatch clock;
    const Instance inst = w.euclideanInstance();
    PathCostMatrix m;
    m.builder = name();
    m.cost = inst.matrixRows();
    const int n = inst.numNodes();
    m.paths.assign(n, std::vector<std::vector<Point3>>(n));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) m.paths[i][j] = {w.travelPoint(i), w.travelPoint(j)};
    m.straightPairs = n * (n - 1) / 2;
    m.seconds = clock.seconds();
    return m;
}

}  // namespace gantryplan
