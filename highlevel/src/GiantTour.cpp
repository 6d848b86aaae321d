#include "gantryplan/highlevel/GiantTour.h"

#include <algorithm>
#include <deque>
#include <numeric>

#include "gantryplan/core/Random.h"

namespace gantryplan {
namespace {

constexpr double kEpsilon = 1e-9;
constexpr int kKicks = 50;       // double-bridge restarts: one descent alone ends 4-10 % above a long search on walls
constexpr size_t kNearest = 8;   // candidate neighbours of the restarts' descents
constexpr double kBudget = 4e8;  // move evaluations: binds after a few passes at thousands of tasks, never on frames

struct Search {
    const Instance& instance;
    std::vector<std::vector<int>> nearest;  // per node, the kNearest closest other nodes
    std::vector<int> tour;                  // tour[0] is the storage; the cycle closes back to it
    std::vector<int> position;              // of every node in `tour`
    double evaluationsLeft = kBudget;

    double cost(int a, int b) const { return instance.cost(a, b); }
    // Indices run over [0, 2 * size): one wrap, not a division, on the search's hottest path.
    int at(int index) const { return tour[static_cast<size_t>(index < size() ? index : index - size())]; }
    int size() const { return static_cast<int>(tour.size()); }
    bool spend(double evaluations) { return (evaluationsLeft -= evaluations) >= 0; }

    void reindex() {
        for (size_t k = 0; k < tour.size(); ++k) position[static_cast<size_t>(tour[k])] = static_cast<int>(k);
    }
    // Replaces the edges after positions i and j by (tour[i], tour[j]) and (tour[i+1], tour[j+1]).
    void twoOptMove(int i, int j) {
        if (i > j) std::swap(i, j);
        std::reverse(tour.begin() + i + 1, tour.begin() + j + 1);
        for (int k = i + 1; k <= j; ++k) position[static_cast<size_t>(tour[static_cast<size_t>(k)])] = k;
    }
    // Moves the run tour[i .. i+length-1] (never the storage) into the gap after position j.
    void orOptMove(int i, int length, int j, bool reversed) {
        const auto first = tour.begin() + i, last = first + length;
        if (reversed) std::reverse(first, last);
        // The run and the tasks between it and the gap trade places; only they move.
        int from = i, to = i + length;
        if (j < i) std::rotate(tour.begin() + j + 1, first, last), from = j + 1;
        else std::rotate(first, last, tour.begin() + j + 1), to = j + 1;
        for (int k = from; k < to; ++k) position[static_cast<size_t>(tour[static_cast<size_t>(k)])] = k;
    }
    bool orOptGain(int i, int length, int j, bool& reversed) const {
        const int first = at(i), last = at(i + length - 1);
        const double removed = cost(at(i - 1), first) + cost(last, at(i + length)) - cost(at(i - 1), at(i + length));
        const int p = at(j), q = at(j + 1);
        const double forward = cost(p, first) + cost(last, q) - cost(p, q), backward = cost(p, last) + cost(first, q) - cost(p, q);
        reversed = backward < forward;
        return std::min(forward, backward) < removed - kEpsilon;
    }
    bool gapTouchesRun(int i, int length, int j) const { return j >= i - 1 && j < i + length; }

    // Every 2-opt move and every or-opt move of runs of 1-3 tasks; true when one shortened the tour.
    bool fullPass() {
        bool improved = false;
        const int n = size();
        for (int i = 0; i < n - 1; ++i)
            for (int j = i + 2; j < n; ++j)
                if (cost(at(i), at(j)) + cost(at(i + 1), at(j + 1)) < cost(at(i), at(i + 1)) + cost(at(j), at(j + 1)) - kEpsilon)
                    twoOptMove(i, j), improved = true;
        for (int length = 1; length <= 3; ++length)
            for (int i = 1; i + length <= n; ++i)
                for (int j = 0; j < n; ++j) {
                    bool reversed = false;
                    if (gapTouchesRun(i, length, j) || !orOptGain(i, length, j, reversed)) continue;
                    orOptMove(i, length, j, reversed), improved = true;
                    break;
                }
        return improved;
    }
    // The same moves, but only those that join a task to one of its nearest neighbours, tried
    // around the tasks whose edges changed (don't-look bits): a restart only looks near its kick.
    std::vector<char> active;
    std::deque<int> queue;
    void activate(int node) {
        if (!active[static_cast<size_t>(node)]) active[static_cast<size_t>(node)] = 1, queue.push_back(node);
    }
    bool improveAround(int a) {
        const int n = size(), i = position[static_cast<size_t>(a)];
        for (const int c : nearest[static_cast<size_t>(a)]) {
            const int j = position[static_cast<size_t>(c)];
            // a's successor edge with c's, and a's predecessor edge with c's.
            if (j != i + 1 && i != j + 1 && cost(a, c) + cost(at(i + 1), at(j + 1)) < cost(a, at(i + 1)) + cost(c, at(j + 1)) - kEpsilon) {
                for (const int node : {a, at(i + 1), c, at(j + 1)}) activate(node);
                twoOptMove(i, j);
                return true;
            }
            const int ip = (i + n - 1) % n, jp = (j + n - 1) % n;
            if (ip != j && jp != i && cost(a, c) + cost(at(ip), at(jp)) < cost(at(ip), a) + cost(at(jp), c) - kEpsilon) {
                for (const int node : {a, at(ip), c, at(jp)}) activate(node);
                twoOptMove(ip, jp);
                return true;
            }
        }
        for (int length = 1; length <= 3; ++length)
            // The runs that begin or end at a, and their two ends; a run of one task begins and
            // ends at a, so its moves are tried once, not four times.
            for (int begins = 0; begins < (length == 1 ? 1 : 2); ++begins) {
                const int first = begins == 0 ? i : i - length + 1;
                if (first < 1 || first + length > n) continue;
                for (int side = 0; side < (length == 1 ? 1 : 2); ++side) {
                    const int end = side == 0 ? at(first) : at(first + length - 1);
                    for (const int c : nearest[static_cast<size_t>(end)]) {
                        const int pc = position[static_cast<size_t>(c)];
                        for (const int j : {pc, (pc + n - 1) % n}) {  // the gaps after and before c
                            bool reversed = false;
                            if (gapTouchesRun(first, length, j) || !orOptGain(first, length, j, reversed)) continue;
                            for (const int node : {at(first - 1), at(first), at(first + length - 1), at(first + length), at(j), at(j + 1)}) activate(node);
                            orOptMove(first, length, j, reversed);
                            return true;
                        }
                    }
                }
            }
        return false;
    }
    void descendNear(double evaluationsPerNode) {
        while (!queue.empty() && spend(evaluationsPerNode)) {
            const int a = queue.front();
            queue.pop_front();
            active[static_cast<size_t>(a)] = 0;
            if (improveAround(a)) activate(a);
        }
        for (const int node : queue) active[static_cast<size_t>(node)] = 0;
        queue.clear();
    }
    double length() const {
        double total = 0;
        for (int k = 0; k < size(); ++k) total += cost(at(k), at(k + 1));
        return total;
    }
};

std::vector<int> nearestNeighbourTour(const Instance& instance) {
    const int n = instance.numTasks();
    std::vector<char> visited(static_cast<size_t>(n) + 1, 0);
    std::vector<int> tour{0};
    for (int step = 0; step < n; ++step) {
        int best = -1;
        for (int t = 1; t <= n; ++t)
            if (!visited[static_cast<size_t>(t)] && (best < 0 || instance.cost(tour.back(), t) < instance.cost(tour.back(), best))) best = t;
        visited[static_cast<size_t>(best)] = 1;
        tour.push_back(best);
    }
    return tour;
}

// Reconnects three random cuts of the cycle as A C B D: a move 2-opt and or-opt cannot undo.
std::vector<int> doubleBridge(const std::vector<int>& tour, Rng& rng) {
    const int size = static_cast<int>(tour.size());
    int cut[3] = {rng.uniformInt(1, size - 1), rng.uniformInt(1, size - 1), rng.uniformInt(1, size - 1)};
    std::sort(cut, cut + 3);
    std::vector<int> kicked(tour.begin(), tour.begin() + cut[0]);
    kicked.insert(kicked.end(), tour.begin() + cut[1], tour.begin() + cut[2]);
    kicked.insert(kicked.end(), tour.begin() + cut[0], tour.begin() + cut[1]);
    kicked.insert(kicked.end(), tour.begin() + cut[2], tour.end());
    return kicked;
}

}  // namespace

std::vector<int> giantTour(const Instance& instance) {
    const int nodes = instance.numNodes();
    Search search{instance, std::vector<std::vector<int>>(static_cast<size_t>(nodes)), nearestNeighbourTour(instance),
                  std::vector<int>(static_cast<size_t>(nodes)), kBudget, {}, {}};
    for (int a = 0; a < nodes; ++a) {
        std::vector<int> others(static_cast<size_t>(nodes));
        std::iota(others.begin(), others.end(), 0);
        others.erase(others.begin() + a);
        const size_t keep = std::min(kNearest, others.size());
        std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(keep), others.end(),
                          [&](int x, int y) { return instance.cost(a, x) < instance.cost(a, y) || (instance.cost(a, x) == instance.cost(a, y) && x < y); });
        others.resize(keep);
        search.nearest[static_cast<size_t>(a)] = std::move(others);
    }
    search.reindex();
    search.active.assign(static_cast<size_t>(nodes), 0);
    const double nodeCost = 16.0 * static_cast<double>(kNearest), fullPassCost = 4.0 * nodes * static_cast<double>(nodes);
    for (int node = 0; node < nodes; ++node) search.activate(node);
    search.descendNear(nodeCost);
    std::vector<int> best = search.tour;
    double bestLength = search.length();
    if (nodes > 5) {
        Rng rng(0x61a7, static_cast<std::uint64_t>(instance.numTasks()));
        for (int kick = 0; kick < kKicks && search.evaluationsLeft > 0; ++kick) {
            search.tour = doubleBridge(best, rng);
            search.reindex();
            for (size_t k = 0; k < best.size(); ++k) {  // the tasks whose successor the kick changed
                const int successor = search.at(search.position[static_cast<size_t>(best[k])] + 1);
                if (successor != best[(k + 1) % best.size()]) search.activate(best[k]), search.activate(successor);
            }
            search.descendNear(nodeCost);
            const double length = search.length();
            if (length < bestLength - kEpsilon) best = search.tour, bestLength = length;
        }
    }
    // A last descent over every move, so no 2-opt or or-opt move shortens what is returned.
    search.tour = best;
    search.reindex();
    while (search.spend(fullPassCost) && search.fullPass()) {
    }
    return {search.tour.begin() + 1, search.tour.end()};
}

double giantTourCost(const Instance& instance, const std::vector<int>& order) {
    double cost = 0;
    int at = 0;
    for (const int task : order) cost += instance.cost(at, task), at = task;
    return cost + instance.cost(at, 0);
}

}  // namespace gantryplan
