#include <limits>

#include "gantryplan/highlevel/LineSolvers.h"

namespace gantryplan {

// From where the tool is, the nearest end of a line not yet nailed; the magazine is followed as
// splitWhenEmpty refills it, so a line that empties it exactly is left from the storage.
PassOrder nearestNeighbourOrder(const LineInstance& in) {
    const int n = in.numTasks(), Q = in.capacity();
    std::vector<char> done(static_cast<size_t>(n) + 1, 0);
    LinePlace at = in.hasStart() ? LinePlace::start() : LinePlace::storage();
    int magazine = in.firstTourCapacity();
    if (magazine == 0) at = LinePlace::storage(), magazine = Q;
    PassOrder order;
    for (int step = 0; step < n; ++step) {
        PassStep best;
        double bestCost = std::numeric_limits<double>::infinity();
        for (int t = 1; t <= n; ++t) {
            if (done[static_cast<size_t>(t)]) continue;
            const int m = in.task(t).nails();
            for (const bool reversed : {false, true}) {
                const double c = in.travel(at, {t, reversed ? m - 1 : 0});
                if (c < bestCost - 1e-12) bestCost = c, best = {t, reversed};
                if (m == 1 || in.task(t).endA == in.task(t).endB) break;
            }
        }
        done[static_cast<size_t>(best.task)] = 1;
        order.push_back(best);
        const int m = in.task(best.task).nails();
        if (m < magazine) {
            magazine -= m;
            at = {best.task, best.reversed ? 0 : m - 1};
            continue;
        }
        const int rest = m - magazine;
        magazine = rest == 0 ? 0 : Q - ((rest - 1) % Q + 1);
        if (magazine == 0) at = LinePlace::storage(), magazine = Q;
        else at = {best.task, best.reversed ? 0 : m - 1};
    }
    return order;
}

}  // namespace gantryplan
