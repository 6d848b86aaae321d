#include "gantryplan/highlevel/ExactSolver.h"

#include <algorithm>
#include <cmath>
#include <coin/CbcModel.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <coin/OsiClpSolverInterface.hpp>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/DeliveryFlow.h"
#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/ShortestPaths.h"
#include "gantryplan/highlevel/SubsetTsp.h"
#include "gantryplan/highlevel/Validator.h"

namespace gantryplan {

namespace {

using Subset = std::uint32_t;

// Two families of routes: depot tours (`tsp`) and, for a continued plan (StartState.h), the one
// first tour that leaves from the start with `startCapacity` nails (`startTsp`; it may be empty).
struct Problem {
    const Instance& metric;        // closed matrix
    const SubsetTsp& tsp;
    const SubsetTsp* startTsp;     // null without a start
    std::vector<int> demand;       // per bit
    int capacity;
    int startCapacity;
    int minTours;                  // depot tours needed
    std::vector<int> demandOf;     // demand of every task subset
    int bits() const { return tsp.size(); }
    bool hasStart() const { return startTsp != nullptr; }
    int capacityOf(bool first) const { return first ? startCapacity : capacity; }
    double costOf(Subset s, bool first) const { return first ? startTsp->tourCost(s) : tsp.tourCost(s); }
};

// Best delivery pattern of a route visiting `s` under duals `pi` (fractional knapsack, which is
// integral here because demands and Q are integers): returns sum pi_i q_i, fills q if given.
double patternValue(const Problem& p, Subset s, const std::vector<double>& pi, const std::vector<int>& order, int capacity,
                    std::vector<int>* q = nullptr) {
    int left = capacity;
    double value = 0.0;
    if (q) q->assign(p.bits(), 0);
    for (int b : order) {
        if (left == 0 || pi[b] <= 0) break;
        if (!(s >> b & 1u)) continue;
        const int take = std::min(p.demand[b], left);
        value += pi[b] * take;
        left -= take;
        if (q) (*q)[b] = take;
    }
    return value;
}

std::vector<int> byDualDescending(const std::vector<double>& pi) {
    std::vector<int> order(pi.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return pi[a] > pi[b]; });
    return order;
}

Subset subsetOf(const Tour& tour, const std::map<int, int>& bitOfNode) {
    Subset s = 0;
    for (const Visit& v : tour.visits)
        if (!v.passThrough && v.nails > 0) s |= 1u << bitOfNode.at(v.task);
    return s;
}

// Column-generation LP: min sum c_r l_r  s.t.  sum_r q_ir l_r >= d_i,  sum_r l_r >= minTours over
// depot tours, and (with a start) exactly one first tour. Route-space capacity cuts: the routes that
// visit some task of T carry d(T), so at least a_T = ceil(d(T)/Q) depot tours visit T, or
// b_T = ceil((d(T) - m0)/Q) when the first tour (m0 nails) does too:
//   sum_{depot tours meeting T} l + (a_T - b_T) sum_{first tours meeting T} l >= a_T.
struct CapacityCut {
    Subset tasks;
    int routes;            // a_T
    int firstCoefficient;  // a_T - b_T (0 without a start)
    int coefficient(bool first) const { return first ? firstCoefficient : 1; }
};

// A column: a task subset and whether it is the first tour (from the start) or a depot tour.
struct Column {
    Subset tasks;
    bool first;
    bool operator<(const Column& o) const { return std::tie(first, tasks) < std::tie(o.first, o.tasks); }
    bool operator==(const Column& o) const { return first == o.first && tasks == o.tasks; }
};

struct LpBound {
    double dualObjective = 0;            // valid lower bound on any solution
    std::vector<double> pi;              // demand duals (>= 0)
    double mu = 0;                       // tour-count dual (>= 0)
    double nu = 0;                       // first-tour dual (free: an equality row)
    std::vector<CapacityCut> cuts;
    std::vector<double> sigma;           // cut duals (>= 0)
    std::vector<Column> generated;       // all columns ever added
    int iterations = 0;
    bool converged = false;
};

CapacityCut capacityCut(const Problem& p, Subset t);
std::vector<CapacityCut> violatedCapacityRows(const Problem& p, const std::vector<Column>& columns,
                                              const std::vector<double>& copies, size_t limit);

double cutDualSum(Column col, const std::vector<CapacityCut>& cuts, const std::vector<double>& sigma) {
    double sum = 0.0;
    for (size_t c = 0; c < cuts.size(); ++c)
        if (sigma[c] > 0 && (cuts[c].tasks & col.tasks)) sum += sigma[c] * cuts[c].coefficient(col.first);
    return sum;
}

double reducedCost(const Problem& p, Column col, const LpBound& b, const std::vector<int>& order) {
    return p.costOf(col.tasks, col.first) - (col.first ? b.nu : b.mu) - cutDualSum(col, b.cuts, b.sigma) -
           patternValue(p, col.tasks, b.pi, order, p.capacityOf(col.first));
}

// Every column of both families, for pricing and reduced-cost fixing (the first tour may be empty).
template <typename Visit>
void forEachColumn(const Problem& p, const Visit& visit) {
    const Subset full = 1u << p.bits();
    for (Subset s = 1; s < full; ++s) visit(Column{s, false});
    if (p.hasStart())
        for (Subset s = 0; s < full; ++s) visit(Column{s, true});
}

LpBound columnGeneration(const Problem& p, const std::vector<Column>& seeds, const Stopwatch& clock, double deadline,
                         const std::function<void(const std::string&)>& log) {
    const int m = p.bits();
    OsiClpSolverInterface lp;
    lp.messageHandler()->setLogLevel(0);
    lp.setObjSense(1.0);
    // Rows: demands, tour count, the first tour (with a start), then cuts as they are found.
    for (int i = 0; i < m; ++i) lp.addRow(0, nullptr, nullptr, p.demand[i], COIN_DBL_MAX);
    lp.addRow(0, nullptr, nullptr, p.minTours, COIN_DBL_MAX);
    const int firstRow = m + 1;
    if (p.hasStart()) lp.addRow(0, nullptr, nullptr, 1.0, 1.0);
    const int cutRow0 = firstRow + (p.hasStart() ? 1 : 0);
    LpBound bound;
    std::set<std::tuple<bool, Subset, std::vector<int>>> seen;
    auto addColumn = [&](Column col, const std::vector<int>& q) {
        if (!seen.insert({col.first, col.tasks, q}).second) return false;
        std::vector<int> rows;
        std::vector<double> values;
        for (int i = 0; i < m; ++i)
            if (q[i] > 0) rows.push_back(i), values.push_back(q[i]);
        rows.push_back(col.first ? firstRow : m);
        values.push_back(1.0);
        for (size_t c = 0; c < bound.cuts.size(); ++c)
            if ((bound.cuts[c].tasks & col.tasks) && bound.cuts[c].coefficient(col.first) > 0)
                rows.push_back(cutRow0 + static_cast<int>(c)), values.push_back(bound.cuts[c].coefficient(col.first));
        lp.addCol(static_cast<int>(rows.size()), rows.data(), values.data(), 0.0, COIN_DBL_MAX, p.costOf(col.tasks, col.first));
        bound.generated.push_back(col);
        return true;
    };
    for (int i = 0; i < m; ++i) {
        std::vector<int> q(m, 0);
        q[i] = std::min(p.demand[i], p.capacity);
        addColumn(Column{1u << i, false}, q);
    }
    if (p.hasStart()) addColumn(Column{0, true}, std::vector<int>(m, 0));  // straight to the storage
    const std::vector<double> ones(m, 1.0);
    for (Column col : seeds) {  // seed routes with a plain greedy pattern
        std::vector<int> q;
        patternValue(p, col.tasks, ones, byDualDescending(ones), p.capacityOf(col.first), &q);
        addColumn(col, q);
    }
    lp.initialSolve();
    std::vector<double> pi(m);
    while (true) {
        ++bound.iterations;
        if (!lp.isProvenOptimal()) throw InternalError("exact solver: column-generation LP not solved to optimality");
        const double* price = lp.getRowPrice();
        for (int i = 0; i < m; ++i) pi[i] = std::max(0.0, price[i]);
        bound.pi = pi;
        bound.mu = std::max(0.0, price[m]);
        bound.nu = p.hasStart() ? price[firstRow] : 0.0;
        bound.sigma.assign(bound.cuts.size(), 0.0);
        for (size_t c = 0; c < bound.cuts.size(); ++c) bound.sigma[c] = std::max(0.0, price[cutRow0 + static_cast<int>(c)]);
        const auto order = byDualDescending(pi);
        // Price every column of both families; keep the most negative reduced costs.
        std::vector<std::pair<double, Column>> negative;
        forEachColumn(p, [&](Column col) {
            const double rc = reducedCost(p, col, bound, order);
            if (rc < -1e-7) negative.push_back({rc, col});
        });
        bound.dualObjective = bound.mu * p.minTours + bound.nu;
        for (int i = 0; i < m; ++i) bound.dualObjective += pi[i] * p.demand[i];
        for (size_t c = 0; c < bound.cuts.size(); ++c) bound.dualObjective += bound.sigma[c] * bound.cuts[c].routes;
        if (clock.seconds() > deadline) break;
        if (negative.empty()) {
            // LP optimal over all routes: separate violated capacity cuts exactly by enumeration.
            const double* lambda = lp.getColSolution();
            const std::vector<double> weights(lambda, lambda + bound.generated.size());
            const auto violated = violatedCapacityRows(p, bound.generated, weights, 10);
            if (violated.empty()) {
                bound.converged = true;
                break;
            }
            for (const CapacityCut& cut : violated) {
                std::vector<int> cols;
                std::vector<double> coefficients;
                for (size_t k = 0; k < bound.generated.size(); ++k)
                    if ((bound.generated[k].tasks & cut.tasks) && cut.coefficient(bound.generated[k].first) > 0)
                        cols.push_back(static_cast<int>(k)), coefficients.push_back(cut.coefficient(bound.generated[k].first));
                lp.addRow(static_cast<int>(cols.size()), cols.data(), coefficients.data(), cut.routes, COIN_DBL_MAX);
                bound.cuts.push_back(cut);
            }
            if (log) log("round " + std::to_string(bound.iterations) + ": bound " + std::to_string(bound.dualObjective) +
                         ", " + std::to_string(bound.cuts.size()) + " cuts");
            lp.resolve();
            continue;
        }
        const size_t keep = std::min<size_t>(negative.size(), 60);
        std::partial_sort(negative.begin(), negative.begin() + keep, negative.end(),
                          [](const auto& a, const auto& b) { return a.first < b.first || (a.first == b.first && a.second < b.second); });
        int added = 0;
        for (size_t k = 0; k < keep; ++k) {
            std::vector<int> q;
            const Column col = negative[k].second;
            patternValue(p, col.tasks, pi, order, p.capacityOf(col.first), &q);
            added += addColumn(col, q);
        }
        if (added == 0) {  // only tolerance-level duplicates left
            bound.converged = true;
            break;
        }
        lp.resolve();
    }
    return bound;
}

// Route selection over a fixed set of subsets as a pure covering MIP: x_S copies of route S with
// sum_{S meets T} x_S >= ceil(d(T)/Q) for every task set T. By Gale's supply-demand theorem the
// chosen routes can deliver every demand exactly when all these rows hold, so the rows are
// generated lazily: solve with the known ones, check all 2^m sets by a zeta transform, add the
// violated ones, repeat. Multi-task routes are used at most once: two routes sharing two or more
// tasks never need to (Dror & Trudeau 1989; see docs/exact-solver.md).
struct MipOutcome {
    bool haveSolution = false;
    double objective = 0;
    std::vector<std::pair<Column, int>> routes;  // column, copies
    bool finished = false;                        // search completed (optimal or infeasible under cutoff)
    double bestBound = -std::numeric_limits<double>::infinity();
};

int ceilDiv(int a, int b) { return (std::max(a, 0) + b - 1) / b; }

CapacityCut capacityCut(const Problem& p, Subset t) {
    const int a = ceilDiv(p.demandOf[t], p.capacity);
    const int b = p.hasStart() ? ceilDiv(p.demandOf[t] - p.startCapacity, p.capacity) : a;
    return CapacityCut{t, a, a - b};
}

// Most violated capacity rows for routes chosen `copies` times (empty when the choice is feasible).
std::vector<CapacityCut> violatedCapacityRows(const Problem& p, const std::vector<Column>& columns,
                                              const std::vector<double>& copies, size_t limit) {
    const int m = p.bits();
    const Subset full = 1u << m;
    // Per family: the weight of the routes inside every set, by a zeta transform.
    std::vector<double> inside(full, 0.0), insideFirst(p.hasStart() ? full : 0, 0.0);
    double total = 0.0, totalFirst = 0.0;
    for (size_t k = 0; k < columns.size(); ++k) {
        if (columns[k].first) insideFirst[columns[k].tasks] += copies[k], totalFirst += copies[k];
        else inside[columns[k].tasks] += copies[k], total += copies[k];
    }
    for (std::vector<double>* table : {&inside, &insideFirst})
        for (int b = 0; b < m && !table->empty(); ++b)
            for (Subset u = 0; u < full; ++u)
                if (u >> b & 1u) (*table)[u] += (*table)[u ^ (1u << b)];
    std::vector<std::pair<double, Subset>> violated;
    for (Subset t = 1; t < full; ++t) {
        const CapacityCut cut = capacityCut(p, t);
        double have = total - inside[(full - 1) & ~t];
        if (p.hasStart()) have += cut.firstCoefficient * (totalFirst - insideFirst[(full - 1) & ~t]);
        if (have < cut.routes - 1e-6) violated.push_back({have - cut.routes, t});
    }
    const size_t keep = std::min(violated.size(), limit);
    std::partial_sort(violated.begin(), violated.begin() + keep, violated.end());
    std::vector<CapacityCut> out;
    for (size_t v = 0; v < keep; ++v) out.push_back(capacityCut(p, violated[v].second));
    return out;
}

MipOutcome selectRoutes(const Problem& p, const std::vector<Column>& columns, std::vector<CapacityCut> cuts, double cutoff,
                        double seconds, const Stopwatch& clock) {
    const double deadline = clock.seconds() + seconds;
    const int m = p.bits();
    const int S = static_cast<int>(columns.size());
    const Subset all = (1u << m) - 1;
    for (int i = 0; i < m; ++i) cuts.push_back(capacityCut(p, 1u << i));
    cuts.push_back(capacityCut(p, all));
    MipOutcome out;
    while (true) {
        // Rows: the cuts, then (with a start) exactly one first tour.
        const int rows = static_cast<int>(cuts.size()) + (p.hasStart() ? 1 : 0);
        std::vector<double> collb(S, 0.0), colub(S), obj(S);
        // Column-ordered arrays built once: appending columns one by one reallocates quadratically.
        std::vector<CoinBigIndex> starts{0};
        std::vector<int> lengths, rowIndex;
        std::vector<double> values;
        for (int k = 0; k < S; ++k) {
            const Column& col = columns[k];
            obj[k] = p.costOf(col.tasks, col.first);
            colub[k] = col.first ? 1 : __builtin_popcount(col.tasks) == 1 ? capacityCut(p, col.tasks).routes : 1;
            for (size_t c = 0; c < cuts.size(); ++c)
                if ((cuts[c].tasks & col.tasks) && cuts[c].coefficient(col.first) > 0)
                    rowIndex.push_back(static_cast<int>(c)), values.push_back(cuts[c].coefficient(col.first));
            if (col.first) rowIndex.push_back(static_cast<int>(cuts.size())), values.push_back(1.0);
            starts.push_back(static_cast<CoinBigIndex>(rowIndex.size()));
            lengths.push_back(static_cast<int>(starts.back() - starts[starts.size() - 2]));
        }
        const CoinPackedMatrix matrix(true, rows, S, static_cast<CoinBigIndex>(rowIndex.size()), values.data(), rowIndex.data(),
                                      starts.data(), lengths.data());
        std::vector<double> rowlb, rowub(cuts.size(), COIN_DBL_MAX);
        for (const CapacityCut& c : cuts) rowlb.push_back(c.routes);
        if (p.hasStart()) rowlb.push_back(1.0), rowub.push_back(1.0);
        OsiClpSolverInterface solver;
        solver.messageHandler()->setLogLevel(0);
        solver.loadProblem(matrix, collb.data(), colub.data(), obj.data(), rowlb.data(), rowub.data());
        for (int k = 0; k < S; ++k) solver.setInteger(k);
        CbcModel model(solver);
        model.setLogLevel(0);
        model.messageHandler()->setLogLevel(0);
        CbcMain0(model);
        const std::string sec = std::to_string(std::max(0.05, deadline - clock.seconds()));
        const std::string cut = std::to_string(cutoff);
        const char* argv[] = {"gantryplan-exact", "-log", "0", "-sec", sec.c_str(), "-cutoff", cut.c_str(), "-solve", "-quit"};
        CbcMain1(static_cast<int>(sizeof(argv) / sizeof(argv[0])), argv, model);

        const bool finished = !model.isSecondsLimitReached() && (model.isProvenOptimal() || model.isProvenInfeasible());
        out.bestBound = model.getBestPossibleObjValue();
        const double* x = model.bestSolution();
        if (!x || model.getObjValue() >= cutoff) {  // nothing below the cutoff
            out.finished = finished;
            if (finished) out.bestBound = cutoff;
            return out;
        }
        std::vector<double> copies(S);
        for (int k = 0; k < S; ++k) copies[k] = std::round(x[k]);
        const auto violated = violatedCapacityRows(p, columns, copies, 20);
        if (violated.empty()) {
            out.haveSolution = true;
            out.objective = model.getObjValue();
            for (int k = 0; k < S; ++k)
                if (copies[k] > 0) out.routes.push_back({columns[k], static_cast<int>(copies[k])});
            out.finished = finished;
            return out;
        }
        if (clock.seconds() >= deadline) return out;  // stopped with an infeasible choice: bound only
        cuts.insert(cuts.end(), violated.begin(), violated.end());
    }
}

// Routes (column, copies) -> solution with integer deliveries; tasks that receive nothing on a
// route are skipped (never longer on a metric matrix). The first tour leads, kept even when empty.
std::optional<Solution> buildSolution(const Problem& p, const std::vector<std::pair<Column, int>>& routes) {
    std::vector<std::vector<int>> routeNodes;
    std::vector<int> capacities;
    for (bool first : {true, false})
        for (const auto& [col, copies] : routes)
            for (int c = 0; c < copies && col.first == first; ++c) {
                routeNodes.push_back(first ? p.startTsp->tourOrder(col.tasks) : p.tsp.tourOrder(col.tasks));
                capacities.push_back(p.capacityOf(first));
            }
    if (p.hasStart()) {
        int firstTours = 0;
        for (const auto& [col, copies] : routes) firstTours += col.first ? copies : 0;
        if (firstTours != 1) return std::nullopt;
    }
    std::vector<int> demandByNode(p.metric.demands());
    const auto nails = assignDeliveries(routeNodes, demandByNode, capacities);
    if (!nails) return std::nullopt;
    Solution sol;
    for (size_t r = 0; r < routeNodes.size(); ++r) {
        Tour tour;
        for (size_t k = 0; k < routeNodes[r].size(); ++k)
            if ((*nails)[r][k] > 0) tour.visits.push_back(Visit::delivery(routeNodes[r][k], (*nails)[r][k]));
        if (!tour.visits.empty() || (r == 0 && p.hasStart())) sol.tours.push_back(std::move(tour));
    }
    return sol;
}

}  // namespace

SolveResult ExactSolver::solve(const Instance& instance, const SolveOptions& options) const {
    Stopwatch clock;
    const double limit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 1e9;
    auto log = [&](const std::string& line) {
        if (options.log) options.log("exact: " + line);
    };
    SolveResult result;
    result.stats.solver = name();

    const ShortestPaths paths(instance);
    const Instance& metric = options.passThrough ? paths.closedInstance() : instance;
    std::vector<int> customers;
    std::map<int, int> bitOfNode;
    for (int i = 1; i <= instance.numTasks(); ++i)
        if (instance.demand(i) > 0) bitOfNode[i] = static_cast<int>(customers.size()), customers.push_back(i);
    if (customers.size() > static_cast<size_t>(SubsetTsp::kMaxCustomers))
        throw InputError("exact solver handles at most " + std::to_string(SubsetTsp::kMaxCustomers) +
                                    " tasks with demand; '" + instance.name() + "' has " +
                                    std::to_string(customers.size()));
    if (customers.empty()) {  // nothing to deliver; a continued plan still returns to the storage
        if (instance.hasStart()) result.solution = paths.expand(Solution{{Tour{}}});
        result.cost = solutionCost(instance, result.solution);
        result.stats.status = SolveStatus::Optimal;
        result.stats.lowerBound = result.cost;
        result.stats.seconds = clock.seconds();
        return result;
    }

    const SubsetTsp tsp(metric, customers);
    std::optional<SubsetTsp> startTsp;
    if (metric.hasStart()) startTsp.emplace(metric, customers, &metric.start().costToNodeMetres);
    const int startCapacity = instance.firstTourCapacity();
    const int minTours = instance.hasStart() ? ceilDiv(instance.totalDemand() - startCapacity, instance.capacity())
                                             : instance.minimumTours();
    Problem p{metric, tsp, startTsp ? &*startTsp : nullptr, {}, instance.capacity(), startCapacity, minTours, {}};
    for (int node : customers) p.demand.push_back(instance.demand(node));
    p.demandOf.assign(size_t{1} << p.bits(), 0);
    for (Subset s = 1; s < p.demandOf.size(); ++s) p.demandOf[s] = p.demandOf[s & (s - 1)] + p.demand[__builtin_ctz(s)];

    // Incumbent: the best of the local search (a few hundredths of a second here) and a valid
    // warm start, both on the metric closure. A tight incumbent keeps the candidate set small.
    SolveOptions lsOptions;
    lsOptions.seed = options.seed;
    lsOptions.timeLimitSeconds = std::max(0.01, 0.1 * limit);
    Solution incumbent = LocalSearchSolver().solve(metric, lsOptions).solution;
    double upper = solutionCost(metric, incumbent);
    if (options.warmStart && validateSolution(instance, *options.warmStart).valid()) {
        const double warm = solutionCost(metric, *options.warmStart);
        if (warm < upper) upper = warm, incumbent = *options.warmStart;
    }
    std::vector<Column> seeds;
    for (size_t k = 0; k < incumbent.tours.size(); ++k)
        seeds.push_back(Column{subsetOf(incumbent.tours[k], bitOfNode), k == 0 && p.hasStart()});
    log("subset TSP done at " + std::to_string(clock.seconds()) + " s, incumbent " + std::to_string(upper));

    const LpBound lp = columnGeneration(p, seeds, clock, limit * 0.5, options.log);
    double lower = lp.dualObjective;
    log("LP bound " + std::to_string(lower) + " after " + std::to_string(lp.iterations) + " rounds, " +
        std::to_string(clock.seconds()) + " s");

    auto adopt = [&](const MipOutcome& mip) {
        if (!mip.haveSolution) return;
        auto sol = buildSolution(p, mip.routes);
        if (!sol) return;
        const double c = solutionCost(metric, *sol);
        if (c < upper - 1e-9) upper = c, incumbent = std::move(*sol);
    };
    // Cheapest route costs bound how many routes a solution below the incumbent can have (plus
    // the first tour, whatever it costs).
    double cheapestRoute = std::numeric_limits<double>::infinity();
    for (int b = 0; b < p.bits(); ++b) cheapestRoute = std::min(cheapestRoute, tsp.tourCost(1u << b));
    auto maxTours = [&] {
        return std::max(1, static_cast<int>(std::floor(upper / std::max(cheapestRoute, 1e-12))) + 1) + (p.hasStart() ? 1 : 0);
    };

    // Restricted MIP over the generated columns: a strong incumbent, which shrinks the candidates.
    {
        std::vector<Column> generated(lp.generated);
        std::sort(generated.begin(), generated.end());
        generated.erase(std::unique(generated.begin(), generated.end()), generated.end());
        const double budget = std::max(0.05, std::min(5.0, (limit - clock.seconds()) * 0.25));
        const MipOutcome mip = selectRoutes(p, generated, lp.cuts, upper - 1e-9, budget, clock);
        log("restricted MIP over " + std::to_string(generated.size()) + " routes: " +
            (mip.haveSolution ? "solution " + std::to_string(mip.objective) : std::string("no solution")) +
            (mip.finished ? ", finished" : ", stopped") + ", bound " + std::to_string(mip.bestBound));
        adopt(mip);
        log("restricted MIP incumbent " + std::to_string(upper) + " at " + std::to_string(clock.seconds()) + " s");
    }

    bool proven = false;
    if (lp.converged && upper - lower <= 1e-9 * (1 + upper)) {
        proven = true;
    } else if (lp.converged) {
        // Reduced-cost fixing: any solution costs >= lower + sum of its routes' reduced costs,
        // so only routes with reduced cost below the gap can improve the incumbent.
        const auto order = byDualDescending(lp.pi);
        std::vector<std::pair<double, Column>> reduced;
        double minReduced = 0.0;
        forEachColumn(p, [&](Column col) {
            reduced.push_back({reducedCost(p, col, lp, order), col});
            minReduced = std::min(minReduced, reduced.back().first);
        });
        const double slack = upper - lower - (maxTours() - 1) * minReduced + 1e-7 * (1 + upper);
        std::vector<Column> candidates;
        for (const auto& [rc, col] : reduced)
            if (rc <= slack) candidates.push_back(col);
        log(std::to_string(candidates.size()) + " candidate routes within gap " + std::to_string(upper - lower));
        const double budget = limit - clock.seconds();
        if (budget > 0) {
            const MipOutcome mip = selectRoutes(p, candidates, lp.cuts, upper - 1e-9, budget, clock);
            adopt(mip);
            if (mip.finished) proven = true;
            else lower = std::max(lower, std::min(upper, mip.bestBound));
        }
    }
    result.solution = (options.passThrough ? paths.expand(incumbent) : incumbent);
    result.cost = solutionCost(instance, result.solution);
    // Strict mode on a matrix that breaks the triangle inequality: a route may then gain from
    // delivering to a hub task twice, which subset routes do not enumerate; nothing is proven.
    if (!options.passThrough && !instance.satisfiesTriangleInequality()) {
        result.stats.status = SolveStatus::Feasible;
        result.stats.hitTimeLimit = false;
        result.stats.iterations = lp.iterations;
        result.stats.seconds = clock.seconds();
        return result;
    }
    result.stats.status = proven ? SolveStatus::Optimal : SolveStatus::Feasible;
    result.stats.lowerBound = proven ? result.cost : std::min(lower, result.cost);
    result.stats.hitTimeLimit = !proven;
    result.stats.iterations = lp.iterations;
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan
