#include <algorithm>
#include <limits>
#include <numeric>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/LineSolvers.h"

namespace gantryplan {

// Every order of the lines and every direction of each, priced with its best refills: the
// optimum among pass sequences (docs/lines.md says what a pass sequence leaves out); it reports
// Feasible, since that is not proven the optimum of the problem, and hitTimeLimit when it stopped short.
SolveResult solveLinesExactly(const LineInstance& in, const SolveOptions& options) {
    Stopwatch clock;
    const int n = in.numTasks();
    if (n > kMaxExactLines)
        throw InputError("solver 'exact' plans at most " + std::to_string(kMaxExactLines) + " lines; '" + in.name() + "' has " + std::to_string(n) +
                         " (use ls or auto)");
    const PassPricer pricer(in);
    std::vector<int> perm(static_cast<size_t>(n));
    std::iota(perm.begin(), perm.end(), 1);
    std::vector<int> directions;  // per task: 1 when its ends differ (two directions), else 0
    for (int t = 1; t <= n; ++t) directions.push_back(in.task(t).endA != in.task(t).endB ? 1 : 0);
    PassOrder order(static_cast<size_t>(n)), best;
    double bestCost = std::numeric_limits<double>::infinity();
    bool complete = true;
    long long priced = 0;
    do {
        int free = 0;
        for (int t : perm) free += directions[static_cast<size_t>(t - 1)];
        for (long long mask = 0; mask < (1LL << free); ++mask) {
            // The mask's low bits turn the last lines: consecutive masks share the longest start,
            // which the pricer does not price again.
            int bit = 0;
            for (int k = n - 1; k >= 0; --k) {
                const int t = perm[static_cast<size_t>(k)];
                const bool reversed = directions[static_cast<size_t>(t - 1)] && ((mask >> bit++) & 1);
                order[static_cast<size_t>(k)] = {t, reversed};
            }
            const double c = pricer.cost(order);
            ++priced;
            if (c < bestCost - 1e-12) bestCost = c, best = order;
        }
        if (options.timeLimitSeconds > 0 && (priced & 1023) == 0 && clock.seconds() > options.timeLimitSeconds) {
            complete = false;
            break;
        }
    } while (std::next_permutation(perm.begin(), perm.end()));
    SolveResult result;
    result.solution = pricer.split(best);
    result.cost = bestCost;
    result.stats.solver = "exact";
    // The best pass sequence, not a proven optimum of the problem (a sequence of shots may be
    // cheaper: docs/lines.md "What a pass sequence leaves out"), so no lower bound is claimed.
    result.stats.status = SolveStatus::Feasible;
    result.stats.hitTimeLimit = !complete;
    result.stats.iterations = priced;
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan
