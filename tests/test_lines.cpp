// Nail lines (highlevel/LineInstance.h, PassSequence.h, LineSolvers.h): the validator, the one cost,
// the best split of a pass sequence against every split, the exact solver against every sequence
// of shots, and the solvers' order of quality.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/LineSolvers.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

namespace {

struct Xy {
    double x, y;
};
double dist(Xy a, Xy b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Random straight lines in a 4 x 3 m field, each of 1..maxNails nails at 0.2 m, some of them
// points (several nails at one place); Euclidean costs between the storage and every end.
LineInstance randomLines(std::uint64_t seed, int lines, int maxNails, int capacity, bool withStart = false) {
    Rng rng(seed);
    std::vector<Xy> nodes{{0, 0}};
    std::vector<LineTask> tasks;
    for (int k = 0; k < lines; ++k) {
        const int m = rng.uniformInt(1, maxNails);
        const Xy a{rng.uniformReal(0, 4), rng.uniformReal(0, 3)};
        const bool point = m > 1 && rng.bernoulli(0.2);
        const double angle = rng.uniformReal(0, 6.283);
        LineTask t;
        for (int s = 0; s < m; ++s) t.offsets.push_back(point ? 0.0 : 0.2 * s);
        nodes.push_back(a);
        t.endA = static_cast<int>(nodes.size()) - 1;
        if (t.length() > 0) {
            nodes.push_back({a.x + t.length() * std::cos(angle), a.y + t.length() * std::sin(angle)});
            t.endB = static_cast<int>(nodes.size()) - 1;
        } else {
            t.endB = t.endA;
        }
        tasks.push_back(t);
    }
    std::vector<std::vector<double>> matrix(nodes.size(), std::vector<double>(nodes.size()));
    for (size_t i = 0; i < nodes.size(); ++i)
        for (size_t j = 0; j < nodes.size(); ++j) matrix[i][j] = dist(nodes[i], nodes[j]);
    std::optional<LineStart> start;
    if (withStart) {
        const Xy at{rng.uniformReal(0, 4), rng.uniformReal(0, 3)};
        start = LineStart{rng.uniformInt(0, capacity), {}};
        for (const Xy& n : nodes) start->costToNodeMetres.push_back(dist(at, n));
    }
    return LineInstance::make("random " + std::to_string(seed), tasks, matrix, capacity, start);
}

// Three nails along x from (1, 0) at 0.5 m, a point task of two nails at (0, 2); Q = 3.
LineInstance smallLines() {
    LineTask line{1, 2, {0, 0.5, 1.0}}, point{3, 3, {0, 0}};
    const std::vector<Xy> xy{{0, 0}, {1, 0}, {2, 0}, {0, 2}};
    std::vector<std::vector<double>> m(4, std::vector<double>(4));
    for (size_t i = 0; i < 4; ++i)
        for (size_t j = 0; j < 4; ++j) m[i][j] = dist(xy[i], xy[j]);
    return LineInstance::make("small", {line, point}, m, 3);
}

bool mentions(const ValidationReport& r, const std::string& fragment) { return r.summary().find(fragment) != std::string::npos; }

// The optimum over every sequence of shots (a shortest path over which nails are set, where the
// tool is and what its magazine holds): no pass structure assumed, so it bounds every solver.
double bestOverShots(const LineInstance& in) {
    std::vector<std::pair<int, int>> nails;
    for (int t = 1; t <= in.numTasks(); ++t)
        for (int s = 0; s < in.task(t).nails(); ++s) nails.push_back({t, s});
    const int N = static_cast<int>(nails.size());
    const int Q = in.capacity();
    // state: mask, place (-1 storage, -2 start, else nail index), magazine
    using State = std::tuple<long long, int, int>;
    std::map<State, double> best;
    using Item = std::pair<double, State>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    auto place = [&](int p) { return p == -1 ? LinePlace::storage() : p == -2 ? LinePlace::start() : LinePlace{nails[p].first, nails[p].second}; };
    auto push = [&](double c, State s) {
        auto it = best.find(s);
        if (it != best.end() && it->second <= c) return;
        best[s] = c;
        queue.push({c, s});
    };
    push(0, State{0, in.hasStart() ? -2 : -1, in.firstTourCapacity()});
    const long long full = (1LL << N) - 1;
    while (!queue.empty()) {
        const auto [c, s] = queue.top();
        queue.pop();
        if (best[s] < c) continue;
        const auto [mask, at, magazine] = s;
        if (mask == full && at == -1) return c;
        if (at != -1) push(c + in.travel(place(at), LinePlace::storage()), State{mask, -1, Q});
        if (magazine == 0) continue;
        for (int k = 0; k < N; ++k)
            if (!(mask >> k & 1)) push(c + in.travel(place(at), place(k)), State{mask | (1LL << k), k, magazine - 1});
    }
    return std::numeric_limits<double>::infinity();
}

// The best split of `order` by trying every cut of its stream into tours of at most Q nails.
double bestSplitByEnumeration(const LineInstance& in, const PassOrder& order) {
    std::vector<LinePlace> stream;
    for (const PassStep& s : order)
        for (int k = 0; k < in.task(s.task).nails(); ++k) stream.push_back({s.task, s.reversed ? in.task(s.task).nails() - 1 - k : k});
    const int N = static_cast<int>(stream.size());
    double best = std::numeric_limits<double>::infinity();
    for (long long cuts = 0; cuts < (1LL << (N - 1)); ++cuts) {
        double cost = 0;
        int load = 0, tour = 0;
        LinePlace at = in.hasStart() ? LinePlace::start() : LinePlace::storage();
        bool ok = true;
        for (int k = 0; k < N && ok; ++k) {
            cost += in.travel(at, stream[k]);
            at = stream[k];
            ++load;
            const bool cut = k == N - 1 || (cuts >> k & 1);
            if (cut) {
                ok = load <= (tour == 0 ? in.firstTourCapacity() : in.capacity());
                cost += in.travel(at, LinePlace::storage());
                at = LinePlace::storage(), load = 0, ++tour;
            }
        }
        if (ok) best = std::min(best, cost);
        if (in.hasStart()) {  // or straight back from the start to refill first
            double c2 = in.startCost(0);
            int load2 = 0;
            LinePlace at2 = LinePlace::storage();
            bool ok2 = true;
            for (int k = 0; k < N && ok2; ++k) {
                c2 += in.travel(at2, stream[k]);
                at2 = stream[k];
                ++load2;
                if (k == N - 1 || (cuts >> k & 1)) ok2 = load2 <= in.capacity(), c2 += in.travel(at2, LinePlace::storage()), at2 = LinePlace::storage(), load2 = 0;
            }
            if (ok2) best = std::min(best, c2);
        }
    }
    return best;
}

}  // namespace

TEST(LineInstance, RefusesWhatDoesNotFit) {
    std::vector<std::vector<double>> m(3, std::vector<double>(3, 1.0));
    EXPECT_THROW(LineInstance::make("x", {}, m, 3), InputError);
    EXPECT_THROW(LineInstance::make("x", {LineTask{1, 5, {0, 1}}}, m, 3), InputError);    // an end that is no node
    EXPECT_THROW(LineInstance::make("x", {LineTask{1, 2, {0.5, 1}}}, m, 3), InputError);  // first offset not 0
    EXPECT_THROW(LineInstance::make("x", {LineTask{1, 2, {0, 1, 0.5}}}, m, 3), InputError);
    EXPECT_THROW(LineInstance::make("x", {LineTask{1, 1, {0, 1}}}, m, 3), InputError);  // a long line with one end node
    EXPECT_THROW(LineInstance::make("x", {LineTask{1, 2, {0, 1}}}, m, 0), InputError);
    m[1][2] = std::nan("");
    EXPECT_THROW(LineInstance::make("x", {LineTask{1, 2, {0, 1}}}, m, 3), InputError);
}

TEST(LineInstance, TravelGoesOffALineByItsNearerEnd) {
    const LineInstance in = smallLines();
    // From the line's middle nail (1.5, 0) to the storage: back 0.5 m to (1, 0), then 1 m.
    EXPECT_NEAR(in.travel({1, 1}, LinePlace::storage()), 1.5, 1e-12);
    // From its last nail: straight by the matrix (2 m), not back along the line (1 + 1 m).
    EXPECT_NEAR(in.travel({1, 2}, LinePlace::storage()), 2.0, 1e-12);
    // Between two nails of one line: along it.
    const LineRoute r = in.route({1, 0}, {1, 2});
    EXPECT_TRUE(r.alongOneLine);
    EXPECT_NEAR(r.metres, 1.0, 1e-12);
}

TEST(LineValidator, AcceptsPassesAndRefusesEveryKindOfMistake) {
    const LineInstance in = smallLines();
    // The line split over two tours, its rest from the other end; the point in the second tour.
    const Solution ok{{Tour{{Visit::pass(1, 2, 0, false)}}, Tour{{Visit::pass(1, 1, 2, true), Visit::pass(2, 2, 0, false)}}}};
    EXPECT_TRUE(validateSolution(in, ok).valid()) << validateSolution(in, ok).summary();
    EXPECT_NEAR(solutionCost(in, ok), (1 + 0.5 + 1.5) + (2 + 0 + std::hypot(2, 2) + 2), 1e-9);

    const Solution twice{{Tour{{Visit::pass(1, 3, 0, false)}}, Tour{{Visit::pass(1, 1, 2, true), Visit::pass(2, 2, 0, false)}}}};
    EXPECT_TRUE(mentions(validateSolution(in, twice), "nail 2 of task 1 is set 2 times"));
    const Solution missing{{Tour{{Visit::pass(1, 2, 0, false)}}, Tour{{Visit::pass(2, 2, 0, false)}}}};
    EXPECT_TRUE(mentions(validateSolution(in, missing), "nail 2 of task 1 is set 0 times"));
    const Solution over{{Tour{{Visit::pass(1, 3, 0, false), Visit::pass(2, 1, 0, false)}}, Tour{{Visit::pass(2, 1, 1, false)}}}};
    EXPECT_TRUE(mentions(validateSolution(in, over), "sets 4 nails, more than its magazine's 3"));
    const Solution offTheLine{{Tour{{Visit::pass(1, 2, 2, false)}}, Tour{{Visit::pass(1, 1, 0, false), Visit::pass(2, 2, 0, false)}}}};
    EXPECT_TRUE(mentions(validateSolution(in, offTheLine), "sets nails 2..3 of its 0..2"));
    Solution through = ok;
    through.tours[1].visits.push_back(Visit::passingThrough(1));
    EXPECT_TRUE(mentions(validateSolution(in, through), "pass-through"));
    Solution empty = ok;
    empty.tours.push_back(Tour{});
    EXPECT_TRUE(mentions(validateSolution(in, empty), "tour 3 sets no nail"));
}

TEST(PassPricer, PlacesTheRefillsAsWellAsEveryCutOfTheStream) {
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        const bool start = seed % 3 == 0;
        const LineInstance in = randomLines(seed, 3, 4, 1 + static_cast<int>(seed % 4), start);
        if (in.totalNails() > 12) continue;
        const PassPricer pricer(in);
        Rng rng(seed);
        PassOrder order = writtenOrder(in);
        for (PassStep& s : order) s.reversed = in.task(s.task).endA != in.task(s.task).endB && rng.bernoulli(0.5);
        const double enumerated = bestSplitByEnumeration(in, order);
        EXPECT_NEAR(pricer.cost(order), enumerated, 1e-9) << "seed " << seed;
        const Solution split = pricer.split(order);
        EXPECT_TRUE(validateSolution(in, split).valid()) << validateSolution(in, split).summary();
        EXPECT_NEAR(solutionCost(in, split), enumerated, 1e-9) << formatSolution(split);
        const Solution whenEmpty = pricer.splitWhenEmpty(order);
        EXPECT_TRUE(validateSolution(in, whenEmpty).valid()) << validateSolution(in, whenEmpty).summary();
        EXPECT_GE(solutionCost(in, whenEmpty), enumerated - 1e-9);
    }
}

// The exact solver is the optimum among pass sequences; the optimum over every sequence of shots
// (any nail at any time) may be lower. On small random instances they agree in most cases and
// the pass sequence is never far above (docs/lines.md "What a pass sequence leaves out").
TEST(LineSolvers, ExactIsTheBestPassSequenceAndCloseToTheBestOverAllShots) {
    int agree = 0, cases = 0;
    double worst = 0;
    for (std::uint64_t seed = 1; seed <= 24; ++seed) {
        const LineInstance in = randomLines(100 + seed, 1 + static_cast<int>(seed % 3), 3, 1 + static_cast<int>(seed % 3), seed % 4 == 0);
        if (in.totalNails() > 9) continue;
        const SolveResult exact = solveLines(in, "exact", {});
        EXPECT_FALSE(exact.stats.hitTimeLimit);
        EXPECT_FALSE(exact.stats.lowerBound);
        const double shots = bestOverShots(in);
        EXPECT_GE(exact.cost, shots - 1e-9) << "seed " << seed;
        for (const char* other : {"nn", "ls", "ga", "written"}) EXPECT_GE(solveLines(in, other, {}).cost, exact.cost - 1e-9) << other;
        ++cases;
        agree += exact.cost <= shots + 1e-9;
        worst = std::max(worst, exact.cost / shots - 1);
    }
    EXPECT_GE(cases, 12);
    EXPECT_GE(agree, cases * 3 / 4) << "worst " << worst;
}

TEST(LineSolvers, LocalSearchBeatsNearestNeighbourAndTheWrittenOrderAndFindsTheOptimumOfSmallOnes) {
    double ls = 0, nn = 0, written = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const LineInstance in = randomLines(200 + seed, 40, 12, 30);
        SolveOptions o;
        o.seed = seed;
        const SolveResult l = solveLines(in, "ls", o);
        ls += l.cost, nn += solveLines(in, "nn", o).cost, written += solveLines(in, "written", o).cost;
        const PassPricer pricer(in);
        EXPECT_NEAR(pricer.cost(passOrderOf(in, l.solution)), l.cost, 1e-6);
    }
    EXPECT_LT(ls, 0.97 * nn);
    EXPECT_LT(nn, 0.8 * written);
    int found = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const LineInstance in = randomLines(300 + seed, 6, 6, 8);
        found += solveLines(in, "ls", {}).cost <= solveLines(in, "exact", {}).cost + 1e-9;
    }
    EXPECT_GE(found, 5);
}

TEST(LineSolvers, AutoIsExactOnFewLinesAndTheStartIsHonoured) {
    const LineInstance small = randomLines(7, 4, 3, 4, true);
    const SolveResult a = solveLines(small, "auto", {});
    EXPECT_EQ(a.stats.solver, "auto:exact");
    EXPECT_FALSE(a.stats.hitTimeLimit);
    int firstTour = 0;
    for (const Visit& v : a.solution.tours.at(0).visits) firstTour += v.nails;
    EXPECT_LE(firstTour, small.firstTourCapacity());
    const SolveResult big = solveLines(randomLines(8, 12, 5, 10), "auto", {});
    EXPECT_EQ(big.stats.solver, "auto:ls");
    EXPECT_THROW(solveLines(small, "policy", {}), InputError);
    EXPECT_THROW(solveLines(small, "regions", {}), InputError);
    EXPECT_THROW(solveLines(randomLines(9, 8, 2, 4), "exact", {}), InputError);
}

TEST(LineSolvers, AreDeterministicBySeed) {
    const LineInstance in = randomLines(11, 30, 8, 20);
    SolveOptions o;
    o.seed = 5;
    EXPECT_EQ(solveLines(in, "ls", o).solution, solveLines(in, "ls", o).solution);
}

TEST(LineSolvers, TheGeneticAlgorithmBeatsNearestNeighbourAndIsDeterministicBySeed) {
    double ga = 0, nn = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const LineInstance in = randomLines(400 + seed, 30, 10, 25);
        SolveOptions o;
        o.seed = seed;
        o.iterationLimit = 15;
        const SolveResult g = solveLines(in, "ga", o);
        EXPECT_EQ(g.solution, solveLines(in, "ga", o).solution);
        ga += g.cost, nn += solveLines(in, "nn", o).cost;
    }
    EXPECT_LT(ga, 0.97 * nn);
}
