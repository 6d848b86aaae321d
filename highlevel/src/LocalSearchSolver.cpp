#include "gantryplan/highlevel/LocalSearchSolver.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "gantryplan/core/Random.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/ShortestPaths.h"
#include "gantryplan/highlevel/Validator.h"

namespace gantryplan {

namespace {

struct Route {
    std::vector<Visit> visits;
    int load = 0;
    // Every route of an accepted solution is 2-opt optimal; only a route whose order a move changed
    // needs 2-opt again (which is then the same as 2-opting them all, at a fraction of the work).
    bool reordered = false;
};

// With a start state (StartState.h) route 0 is the first tour: it leaves from the start, carries at
// most the start's magazine and stays in the solution even when it delivers nothing.
class RuinRecreate {
public:
    RuinRecreate(const Instance& metric, Rng& rng)
        : g_(metric), rng_(rng), n_(metric.numTasks()), fromStart_(metric.hasStart()) {
        neighbours_.resize(n_ + 1);
        for (int i = 1; i <= n_; ++i) {
            for (int j = 1; j <= n_; ++j)
                if (j != i && g_.demand(j) > 0) neighbours_[i].push_back(j);
            std::sort(neighbours_[i].begin(), neighbours_[i].end(),
                      [&](int a, int b) { return g_.cost(i, a) < g_.cost(i, b); });
        }
        for (int i = 1; i <= n_; ++i)
            if (g_.demand(i) > 0) tasks_.push_back(i);
        positionsToBlink_ = positionsBeforeBlink();
    }

    bool hasTasks() const { return !tasks_.empty(); }
    bool startsAtStart(size_t route) const { return fromStart_ && route == 0; }
    int capacity(size_t route) const { return startsAtStart(route) ? g_.firstTourCapacity() : g_.capacity(); }
    // Cost of the move into position `position` of `route` from the node before it (`from`).
    double leg(size_t route, size_t position, int from, int to) const {
        return position == 0 && startsAtStart(route) ? g_.startCost(to) : g_.cost(from, to);
    }
    double routeCost(const Route& r, size_t index) const {
        double c = 0;
        int at = 0;
        for (size_t k = 0; k < r.visits.size(); ++k) c += leg(index, k, at, r.visits[k].task), at = r.visits[k].task;
        return c + leg(index, r.visits.size(), at, 0);
    }
    double cost(const std::vector<Route>& s) const {
        double c = 0;
        for (size_t r = 0; r < s.size(); ++r) c += routeCost(s[r], r);
        return c;
    }

    // Removes strings of visits near a random task; returns the nails to re-deliver per task.
    std::vector<int> ruin(std::vector<Route>& s, int maxRemoved) {
        std::vector<int> pending(n_ + 1, 0);
        const int seed = tasks_[rng_.uniformInt(0, static_cast<int>(tasks_.size()) - 1)];
        std::vector<char> ruined(s.size(), 0);
        int removed = 0;
        const int target = rng_.uniformInt(1, std::max(1, maxRemoved));
        std::vector<int> order{seed};
        order.insert(order.end(), neighbours_[seed].begin(), neighbours_[seed].end());
        for (int t : order) {
            if (removed >= target) break;
            for (size_t r = 0; r < s.size() && removed < target; ++r) {
                if (ruined[r]) continue;
                auto& vs = s[r].visits;
                auto it = std::find_if(vs.begin(), vs.end(), [&](const Visit& v) { return v.task == t; });
                if (it == vs.end()) continue;
                ruined[r] = 1;
                const int size = static_cast<int>(vs.size());
                const int length = rng_.uniformInt(1, std::min(size, std::max(1, target - removed)));
                const int pos = static_cast<int>(it - vs.begin());
                const int first = std::max(0, std::min(pos - rng_.uniformInt(0, length - 1), size - length));
                for (int k = first; k < first + length; ++k) {
                    pending[vs[k].task] += vs[k].nails;
                    s[r].load -= vs[k].nails;
                }
                s[r].reordered = true;
                vs.erase(vs.begin() + first, vs.begin() + first + length);
                removed += length;
                break;
            }
        }
        const auto keepFrom = s.begin() + (fromStart_ ? 1 : 0);  // the first tour stays, even empty
        s.erase(std::remove_if(keepFrom, s.end(), [](const Route& r) { return r.visits.empty(); }), s.end());
        return pending;
    }

    // Re-delivers pending nails task by task, cheapest cost per nail first.
    void recreate(std::vector<Route>& s, std::vector<int>& pending) {
        std::vector<int> order;
        for (int t : tasks_)
            if (pending[t] > 0) order.push_back(t);
        switch (rng_.uniformInt(0, 3)) {
            case 0: std::shuffle(order.begin(), order.end(), rng_); break;
            case 1: std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return pending[a] > pending[b]; }); break;
            case 2: std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return g_.cost(0, a) > g_.cost(0, b); }); break;
            default: std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return g_.cost(0, a) < g_.cost(0, b); });
        }
        const int Q = g_.capacity();
        for (int t : order) {
            while (pending[t] > 0) {
                double bestScore = 2 * g_.cost(0, t) / std::min(pending[t], Q);
                int bestRoute = -1, bestPos = 0;
                bool merge = false;
                for (size_t r = 0; r < s.size(); ++r) {
                    const int spare = capacity(r) - s[r].load;
                    if (spare <= 0) continue;
                    const double amount = std::min(pending[t], spare);
                    const auto& vs = s[r].visits;
                    int existing = -1;
                    for (size_t k = 0; k < vs.size(); ++k)
                        if (vs[k].task == t) existing = static_cast<int>(k);
                    if (existing >= 0) {
                        if (bestRoute < 0 || !merge || bestScore > 0) {
                            bestScore = -1.0 / amount;  // free: the route already stops there
                            bestRoute = static_cast<int>(r), bestPos = existing, merge = true;
                        }
                        continue;
                    }
                    // Scores compared as delta < bestScore x amount (amount is the route's).
                    double limit = bestScore * amount;
                    int prev = 0;
                    for (size_t k = 0; k <= vs.size(); ++k) {
                        const int next = k < vs.size() ? vs[k].task : 0;
                        if (!blinks()) {
                            const double delta = leg(r, k, prev, t) + g_.cost(t, next) - leg(r, k, prev, next);
                            if (delta < limit) {
                                limit = delta;
                                bestScore = delta / amount, bestRoute = static_cast<int>(r), bestPos = static_cast<int>(k), merge = false;
                            }
                        }
                        prev = next;
                    }
                }
                if (bestRoute < 0) {
                    const int amount = std::min(pending[t], Q);
                    s.push_back(Route{{Visit::delivery(t, amount)}, amount});
                    pending[t] -= amount;
                    continue;
                }
                Route& r = s[bestRoute];
                const int amount = std::min(pending[t], capacity(static_cast<size_t>(bestRoute)) - r.load);
                if (merge) r.visits[bestPos].nails += amount;
                else r.visits.insert(r.visits.begin() + bestPos, Visit::delivery(t, amount)), r.reordered = true;
                r.load += amount;
                pending[t] -= amount;
            }
        }
    }

    // SISR "blinks": each insertion position is skipped with probability kBlinkRate, which keeps
    // the insertion diverse. The gap to the next skipped position is drawn once (geometric), not a
    // number per position: those draws were about a tenth of the search's time (perf, a 100-task wall).
    bool blinks() {
        if (positionsToBlink_-- > 0) return false;
        positionsToBlink_ = positionsBeforeBlink();
        return true;
    }
    long long positionsBeforeBlink() { return static_cast<long long>(std::log(1.0 - rng_.uniform01()) / std::log1p(-kBlinkRate)); }

    void twoOpt(Route& r, size_t index) const {
        r.reordered = false;
        auto& v = r.visits;
        const int size = static_cast<int>(v.size());
        bool improved = true;
        while (improved) {
            improved = false;
            for (int i = 0; i < size - 1; ++i) {
                const int a = i == 0 ? 0 : v[i - 1].task, b = v[i].task;
                for (int j = i + 1; j < size; ++j) {
                    const int c = v[j].task, d = j + 1 < size ? v[j + 1].task : 0;
                    const size_t in = static_cast<size_t>(i);
                    if (leg(index, in, a, c) + g_.cost(b, d) < leg(index, in, a, b) + g_.cost(c, d) - 1e-12) {
                        std::reverse(v.begin() + i, v.begin() + j + 1);
                        improved = true;
                        break;
                    }
                }
                if (improved) break;
            }
        }
    }

private:
    const Instance& g_;
    Rng& rng_;
    int n_;
    bool fromStart_;
    std::vector<std::vector<int>> neighbours_;
    std::vector<int> tasks_;
    static constexpr double kBlinkRate = 0.01;
    long long positionsToBlink_ = 0;
};

}  // namespace

SolveResult LocalSearchSolver::solve(const Instance& instance, const SolveOptions& options) const {
    Stopwatch clock;
    SolveResult result;
    result.stats.solver = name();
    const ShortestPaths paths(instance);
    const Instance& metric = options.passThrough ? paths.closedInstance() : instance;
    Rng rng(options.seed, 0x15);
    RuinRecreate rr(metric, rng);

    // The routes of a start, without its pass-through visits, each 2-opted.
    auto routesOf = [&](const Solution& start) {
        std::vector<Route> routes;
        for (size_t k = 0; k < start.tours.size(); ++k) {
            Route r;
            for (const Visit& v : start.tours[k].visits)
                if (!v.passThrough) r.visits.push_back(v), r.load += v.nails;
            if (!r.visits.empty() || rr.startsAtStart(k)) routes.push_back(std::move(r));
        }
        for (size_t r = 0; r < routes.size(); ++r) rr.twoOpt(routes[r], r);
        return routes;
    };
    const Solution own = NearestNeighbourSolver().solve(metric, {}).solution;
    const bool warm = options.warmStart && validateSolution(instance, *options.warmStart).valid() &&
                      solutionCost(metric, *options.warmStart) < solutionCost(metric, own);
    const std::vector<Route> ownStart = routesOf(own);
    const std::vector<Route> warmStart = warm ? routesOf(*options.warmStart) : ownStart;
    std::vector<Route> current = warmStart;
    double currentCost = rr.cost(current);
    std::vector<Route> best = current;
    double bestCost = currentCost;

    // Independent annealing chains from the same start: restarts escape the structural traps
    // (e.g. row-wise vs block-wise tours) a single chain falls into on near-full magazines.
    const long long iterations = options.iterationLimit > 0 ? options.iterationLimit : 3000LL * std::max(1, instance.numTasks());
    const int chains = kChains;
    const long long perChain = std::max(1LL, iterations / chains);
    const double timeLimit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 1e18;
    const double t0 = 0.01 * currentCost / std::max(1.0, std::sqrt(instance.numTasks())), tFinal = t0 / 100;
    const int maxRemoved = std::min(30, std::max(2, instance.numTasks() * 3 / 5));
    // Each chain cools over its share of the iteration budget or of the time limit, whichever
    // runs out first, so time-limited runs anneal fully too.
    const double searchStart = clock.seconds();
    const bool timed = timeLimit < 1e17;
    long long it = 0;
    for (int chain = 0; chain < chains && rr.hasTasks(); ++chain) {
        current = chain < settings_.warmStartChains ? warmStart : ownStart;
        currentCost = rr.cost(current);
        const double chainStart = clock.seconds();
        const double chainBudget = timed ? (timeLimit - searchStart) / chains : 0.0;
        double progressByTime = 0.0;
        for (long long step = 0; step < perChain; ++step, ++it) {
            if (timed && (step & 63) == 0) {
                progressByTime = (clock.seconds() - chainStart) / std::max(chainBudget, 1e-9);
                if (progressByTime >= 1.0) {
                    result.stats.hitTimeLimit = true;
                    break;
                }
            }
            const double progress = std::max(static_cast<double>(step) / perChain, progressByTime);
            const double temperature = t0 * std::pow(tFinal / t0, progress);
            std::vector<Route> candidate = current;
            std::vector<int> pending = rr.ruin(candidate, maxRemoved);
            rr.recreate(candidate, pending);
            for (size_t r = 0; r < candidate.size(); ++r)
                if (candidate[r].reordered) rr.twoOpt(candidate[r], r);
            const double c = rr.cost(candidate);
            if (c < currentCost - temperature * std::log(rng.uniform01() + 1e-300)) {
                current = std::move(candidate);
                currentCost = c;
                if (c < bestCost - 1e-12) best = current, bestCost = c;
            }
        }
    }
    Solution sol;
    for (const Route& r : best) sol.tours.push_back(Tour{r.visits});
    result.solution = (options.passThrough ? paths.expand(sol) : sol);
    result.cost = solutionCost(instance, result.solution);
    result.stats.status = SolveStatus::Feasible;
    result.stats.iterations = it;
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan
