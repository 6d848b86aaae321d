#include "gantryplan/costmap/IncrementalCosts.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <queue>
#include <unordered_map>

#include "gantryplan/core/ParallelFor.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/PrimitiveMargin.h"
#include "gantryplan/costmap/TravelCheck.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/MoveShaper.h"

namespace gantryplan {

double IncrementalCostReport::replannedShare() const {
    const int checked = keptPairs + replannedPairs;
    return checked ? static_cast<double>(replannedPairs) / checked : 0.0;
}

namespace {
double planar(const Point3& a, const Point3& b) { return std::hypot(a.x - b.x, a.y - b.y); }
bool samePoint(const Point3& a, const Point3& b) { return euclideanDistance(a, b) <= 1e-9 * (1.0 + std::fabs(a.x) + std::fabs(a.y)); }

// Corners of the new world that the change created: absent from the old world's corner set.
std::vector<Point3> cornersAdded(const std::vector<Point3>& before, const std::vector<Point3>& after) {
    auto key = [](const Point3& p) { return std::make_pair(std::llround(p.x * 1e6), std::llround(p.y * 1e6)); };
    std::vector<std::pair<long long, long long>> old;
    for (const Point3& p : before) old.push_back(key(p));
    std::sort(old.begin(), old.end());
    std::vector<Point3> out;
    for (const Point3& p : after)
        if (!std::binary_search(old.begin(), old.end(), key(p))) out.push_back(p);
    return out;
}

// The corners a detour around the change may bend at: the new ones, and every corner of the new
// world close to one of them (a new obstacle set down against an old one forms one shape).
std::vector<Point3> detourCorners(const std::vector<Point3>& all, const std::vector<Point3>& added, double reach) {
    std::vector<Point3> out;
    for (const Point3& c : all)
        for (const Point3& a : added)
            if (planar(c, a) <= reach) {
                out.push_back(c);
                break;
            }
    return out;
}

// Shortest collision-free polyline from the first to the last point of a blocked path through
// its own points and the detour corners near it: A* over the visibility graph, each edge checked
// only when it would improve a node (lazy), with the straight-line heuristic.
class DetourSearch {
public:
    DetourSearch(const ToolCollisionChecker& checker, double step, const std::vector<Point3>& corners, double window)
        : checker_(checker), step_(step), corners_(corners), window_(window) {}

    std::vector<Point3> around(const std::vector<Point3>& blocked) const {
        if (corners_.empty() || blocked.size() < 2) return {};
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const Point3& p : blocked) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
        std::vector<Point3> nodes(blocked.begin(), blocked.end());
        const size_t goal = nodes.size() - 1;
        std::swap(nodes[1], nodes[goal]);  // node 0: from, node 1: to, then the rest
        for (const Point3& c : corners_)
            if (c.x > x0 - window_ && c.x < x1 + window_ && c.y > y0 - window_ && c.y < y1 + window_)
                nodes.push_back(Point3{c.x, c.y, blocked.front().z});
        const size_t V = nodes.size();
        const double inf = std::numeric_limits<double>::infinity();
        std::vector<double> g(V, inf);
        std::vector<int> parent(V, -1);
        std::vector<char> closed(V, 0);
        using Item = std::pair<double, size_t>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
        g[0] = 0;
        open.push({planar(nodes[0], nodes[1]), 0});
        while (!open.empty()) {
            const size_t u = open.top().second;
            open.pop();
            if (closed[u]) continue;
            closed[u] = 1;
            if (u == 1) break;
            for (size_t v = 0; v < V; ++v) {
                if (closed[v] || v == u) continue;
                const double through = g[u] + planar(nodes[u], nodes[v]);
                if (through >= g[v] - 1e-12) continue;
                if (!checker_.isSegmentFree(nodes[u], nodes[v], step_)) continue;
                g[v] = through;
                parent[v] = static_cast<int>(u);
                open.push({through + planar(nodes[v], nodes[1]), v});
            }
        }
        if (!closed[1]) return {};
        std::vector<Point3> path;
        for (int v = 1; v >= 0; v = parent[static_cast<size_t>(v)]) path.push_back(nodes[static_cast<size_t>(v)]);
        std::reverse(path.begin(), path.end());
        path = shortenPath(path, checker_, step_);
        if (!checker_.isPathFree(path, step_)) return {};
        path.front() = blocked.front();
        path.back() = blocked.back();
        return path;
    }

private:
    const ToolCollisionChecker& checker_;
    double step_;
    const std::vector<Point3>& corners_;
    double window_;
};

}  // namespace

PathCostMatrix updatePathCosts(const PreviousMatrix& previous, const Workcell& w, const CostMapOptions& options,
                               const std::optional<MatrixStart>& start, IncrementalCostReport& report) {
    Stopwatch clock;
    report = IncrementalCostReport{};
    const int n = static_cast<int>(w.tasks.size()) + 1;
    if (static_cast<int>(previous.nodeOf.size()) != n)
        throw InternalError("incremental path costs: a node correspondence of " + std::to_string(previous.nodeOf.size()) +
                            " nodes for a workcell of " + std::to_string(n));
    const bool straightOnly = previous.matrix.builder() == "euclidean";  // that builder ignores obstacles
    const TravelCheck travel = travelCheck(w, options);
    const auto& map = travel.map;
    const double step = travel.step;
    const auto& checker = travel.checker;

    // Every pair: its cached path when the old matrix has one between the same points.
    struct Pair {
        int i, j;
        std::vector<Point3> path;  // the cached one, then the result
        enum class Fate { Kept, Replan, New } fate = Fate::New;
    };
    std::vector<Pair> pairs;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            Pair p{i, j, {}, Pair::Fate::New};
            const int a = previous.nodeOf[static_cast<size_t>(i)], b = previous.nodeOf[static_cast<size_t>(j)];
            if (a >= 0 && b >= 0 && a < previous.matrix.nodes() && b < previous.matrix.nodes() &&
                std::isfinite(previous.matrix.cost(a, b))) {
                const std::vector<Point3>& cached = previous.matrix.path(a, b);
                if (cached.size() >= 2 && samePoint(cached.front(), w.travelPoint(i)) && samePoint(cached.back(), w.travelPoint(j)))
                    p.path = cached, p.fate = Pair::Fate::Replan;
            }
            pairs.push_back(std::move(p));
        }
    parallelFor(pairs.size(), options.threads, [&](size_t k, int) {
        Pair& p = pairs[k];
        if (p.fate == Pair::Fate::Replan && (straightOnly || checker->isPathFree(p.path, step))) p.fate = Pair::Fate::Kept;
    });

    // What the change added, for the detours around it.
    std::vector<Point3> corners;
    if (!straightOnly && std::any_of(pairs.begin(), pairs.end(), [](const Pair& p) { return p.fate == Pair::Fate::Replan; })) {
        const auto oldMap = previous.map ? previous.map : buildOccupancyMap(previous.workcell);
        const auto oldChecker =
            ToolCollisionChecker(oldMap, previous.workcell, plannerPointMargin(previous.workcell, options, oldMap->getResolution()), exactPrimitiveMargin(options))
                .withTravelPlane(w.travelHeight);
        const std::vector<Point3> now = checker->travelPlaneCorners(1e-3);
        const double reach = 4 * std::max(w.tool.halfExtentX(), w.tool.halfExtentY()) + 4 * map->getResolution();
        corners = detourCorners(now, cornersAdded(oldChecker->travelPlaneCorners(1e-3), now), reach);
    }
    const DetourSearch detours(*checker, step, corners, 0.25 * defaultSteeringRange(w) + 0.5);

    std::mutex reportMutex;
    std::vector<size_t> toPlan;
    for (size_t k = 0; k < pairs.size(); ++k)
        if (pairs[k].fate != Pair::Fate::Kept) toPlan.push_back(k);
    std::atomic<int> done{0};
    // One planner per thread (each pair's plan is seeded by the pair, so any thread plans it alike).
    std::vector<std::unique_ptr<TravelPlanner>> planners(static_cast<size_t>(std::max(1, options.threads)));
    parallelFor(toPlan.size(), options.threads, [&](size_t q, int worker) {
        Pair& p = pairs[toPlan[q]];
        const Point3 from = w.travelPoint(p.i), to = w.travelPoint(p.j);
        std::vector<Point3> path;
        bool around = false;
        if (straightOnly) {
            path = {from, to};
        } else {
            if (p.fate == Pair::Fate::Replan) {
                path = detours.around(p.path);
                around = !path.empty();
            }
            if (path.empty()) {
                std::unique_ptr<TravelPlanner>& planner = planners[static_cast<size_t>(worker)];
                if (!planner) planner = std::make_unique<TravelPlanner>(checker, w, options.planner);
                const PlannedPath planned = planner->plan(from, to, options.seed * 1000003ULL + static_cast<std::uint64_t>(p.i) * 1009 + p.j);
                if (planned.found) path = planned.waypoints;
            }
        }
        std::lock_guard<std::mutex> lock(reportMutex);
        if (around) ++report.repairedAround;
        p.path = std::move(path);
        const int d = ++done;
        if (options.progress && (d % 16 == 0 || d == static_cast<int>(toPlan.size()))) options.progress(d, static_cast<int>(toPlan.size()));
    });

    PathCostMatrix m(previous.matrix.builder(), w);
    for (const Pair& p : pairs) {
        if (p.fate == Pair::Fate::Kept) ++report.keptPairs;
        else if (p.fate == Pair::Fate::Replan) ++report.replannedPairs, report.replanned.push_back({p.i, p.j});
        else ++report.newPairs;
        if (!p.path.empty()) m.setPath(p.i, p.j, p.path);
    }

    if (start) {
        // From where the tool rests: straight where free, the candidates that stay free, the rest
        // through the nodes (finish closes the row). A tool resting within the planners' margin of
        // an obstacle still moves: its own row is checked for the real tool.
        const Point3 s{start->travelPoint.x, start->travelPoint.y, w.travelHeight};
        m.setStart(s);
        auto startChecker = checker;
        if (!straightOnly && !checker->isFree(s)) startChecker = ToolCollisionChecker(map, w, 0.0).withTravelPlane(w.travelHeight);
        for (int j = 0; j < n; ++j) {
            const Point3 to = w.travelPoint(j);
            if (samePoint(s, to)) {
                m.setStartPath(j, {s});
                ++report.startPaths;
            } else if (straightOnly || startChecker->isSegmentFree(s, to, step)) {
                m.setStartPath(j, {s, to});
                ++report.startPaths;
            }
        }
        for (const MatrixStart::Candidate& c : start->candidates) {
            if (c.node < 0 || c.node >= n || c.path.size() < 2 || !samePoint(c.path.front(), s) ||
                !samePoint(c.path.back(), w.travelPoint(c.node)))
                continue;
            if (std::isfinite(m.startCost(c.node)) && m.startCost(c.node) <= pathLength(c.path)) continue;
            if (!startChecker->isPathFree(c.path, step)) continue;
            m.setStartPath(c.node, c.path);
            ++report.startPaths;
        }
        const bool anyDirect = std::any_of(m.startCosts().begin(), m.startCosts().end(), [](double c) { return std::isfinite(c); });
        if (!anyDirect) {
            // Boxed in by straight lines: plan to the storage and the nearest tasks (the planner needs
            // the grown tool: it proves its moves free between samples).
            TravelPlanner planner(checker, w, options.planner);
            std::vector<int> order(static_cast<size_t>(n));
            for (int j = 0; j < n; ++j) order[static_cast<size_t>(j)] = j;
            std::sort(order.begin() + 1, order.end(), [&](int a, int b) { return planar(s, w.travelPoint(a)) < planar(s, w.travelPoint(b)); });
            for (size_t k = 0; k < std::min<size_t>(order.size(), 4); ++k) {
                const PlannedPath planned = planner.plan(s, w.travelPoint(order[k]), options.seed * 7919ULL + static_cast<std::uint64_t>(order[k]));
                if (planned.found) m.setStartPath(order[k], planned.waypoints), ++report.startPaths;
            }
        }
        if (start->exit.size() >= 2) {
            if (!samePoint(start->exit.back(), s)) throw InternalError("a start's exit must end at its travel point");
            const std::vector<std::vector<Point3>> fromTravelPoint = m.startPaths();
            m.setStart(start->exit.front());
            for (int j = 0; j < n; ++j) {
                const std::vector<Point3>& tail = fromTravelPoint[static_cast<size_t>(j)];
                if (tail.empty()) continue;
                std::vector<Point3> path(start->exit.begin(), start->exit.end() - 1);
                for (const Point3& p : tail) appendDistinct(path, p);
                m.setStartPath(j, std::move(path));
            }
        }
    }
    m.finish(w);
    report.seconds = clock.seconds();
    m.seconds = report.seconds;
    return m;
}

}  // namespace gantryplan
