#include <algorithm>
#include <limits>

#include "PassDescent.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/LineSolvers.h"

namespace gantryplan {

using namespace passdescent;

// Iterated local search from the better of nearest neighbour and the written order (or the warm
// start): descend, kick the best sequence, descend, keep what is cheaper; it stops after
// `iterationLimit` kicks in a row that found nothing cheaper (default: ten times the number of lines, at
// least 30) or at the time limit.
SolveResult solveLinesLocally(const LineInstance& in, const SolveOptions& options) {
    Stopwatch clock;
    const PassPricer pricer(in);
    PassOrder best = options.warmStart ? passOrderOf(in, *options.warmStart) : nearestNeighbourOrder(in);
    double bestCost = pricer.cost(best);
    if (!options.warmStart) {
        const PassOrder written = writtenOrder(in);
        if (const double c = pricer.cost(written); c < bestCost) best = written, bestCost = c;
    }
    const double timeLimit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 1e18;
    Rng rng(options.seed);
    Descent descent(pricer, rng, clock, timeLimit);
    std::vector<int> all;
    for (int t = 1; t <= in.numTasks(); ++t) all.push_back(t);
    descent.run(best, bestCost, all);
    const long long patience = options.iterationLimit > 0 ? options.iterationLimit : std::max(30, 10 * in.numTasks());
    long long kicks = 0;
    for (long long idle = 0; idle < patience && clock.seconds() < timeLimit; ++kicks) {
        PassOrder order = best;
        std::vector<int> touched = descent.kick(order);
        double cost = pricer.cost(order);
        descent.run(order, cost, std::move(touched));
        if (cost < bestCost - 1e-9) best = std::move(order), bestCost = cost, idle = 0;
        else ++idle;
    }
    return searchResult(pricer, best, bestCost, "ls", kicks, clock, timeLimit);
}

}  // namespace gantryplan
