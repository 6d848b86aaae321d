#include "gantryplan/highlevel/NearestNeighbourSolver.h"

#include <algorithm>

#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"

namespace gantryplan {

SolveResult NearestNeighbourSolver::solve(const Instance& instance, const SolveOptions&) const {
    Stopwatch clock;
    const int n = instance.numTasks();
    std::vector<int> remaining(instance.demands());
    int tasksLeft = 0;
    for (int i = 1; i <= n; ++i) tasksLeft += remaining[i] > 0;

    SolveResult result;
    // A continued plan's first tour leaves from the start with what is left in the magazine
    // (possibly nothing: then it only returns to the storage).
    bool fromStart = instance.hasStart();
    while (tasksLeft > 0 || fromStart) {
        Tour tour;
        int magazine = fromStart ? instance.firstTourCapacity() : instance.capacity();
        int at = 0;
        auto cost = [&](int to) { return fromStart && tour.visits.empty() ? instance.startCost(to) : instance.cost(at, to); };
        while (magazine > 0 && tasksLeft > 0) {
            int next = -1;
            for (int i = 1; i <= n; ++i) {
                if (remaining[i] == 0) continue;
                // Strictly-less keeps the lowest index on ties.
                if (next < 0 || cost(i) < cost(next)) next = i;
            }
            const int nails = std::min(remaining[next], magazine);
            tour.visits.push_back(Visit::delivery(next, nails));
            remaining[next] -= nails;
            magazine -= nails;
            if (remaining[next] == 0) --tasksLeft;
            at = next;
        }
        result.solution.tours.push_back(std::move(tour));
        fromStart = false;
    }
    result.cost = solutionCost(instance, result.solution);
    result.stats.solver = name();
    result.stats.status = SolveStatus::Feasible;
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan
