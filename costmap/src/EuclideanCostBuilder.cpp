#include "gantryplan/costmap/EuclideanCostBuilder.h"

#include "gantryplan/core/Stopwatch.h"

namespace gantryplan {

PathCostMatrix EuclideanCostBuilder::build(const Workcell& w, const CostMapOptions&) const {
    Stopwatch clock;
    PathCostMatrix m(name(), w);
    const int n = m.nodes();
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) m.setPath(i, j, {w.travelPoint(i), w.travelPoint(j)});
    m.finish(w);
    m.seconds = clock.seconds();
    return m;
}

}  // namespace gantryplan
