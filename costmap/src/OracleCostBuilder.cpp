#include "gantryplan/costmap/OracleCostBuilder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "TangentGraph.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/PrimitiveMargin.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/lowlevel/GrownFootprint.h"

namespace gantryplan {

namespace {
struct Rect {
    double x0, y0, x1, y1;
};

// Voxel cells [k res, (k+1) res] touched by [lo, hi] (the map builder's conservative rule).
double snapLow(double v, double res) { return std::floor(v / res) * res; }
double snapHigh(double v, double res) {
    const long k0 = static_cast<long>(std::floor(v / res));
    long k = k0;
    while (k * res < v) ++k;  // first grid line at or above v, as the voxeliser's loop ends
    return k * res;
}

std::vector<Rect> blockingRects(const Workcell& w, double margin) {
    const double res = w.resolution;
    const double hx = w.tool.halfExtentX() + margin, hy = w.tool.halfExtentY() + margin;
    std::vector<Rect> out;
    auto grow = [&](Rect r) { out.push_back(Rect{r.x0 - hx, r.y0 - hy, r.x1 + hx, r.y1 + hy}); };
    for (const BoxObstacle& b : w.boxes)
        if (blocksTravel(w, snapLow(b.min.z, res), snapHigh(b.max.z, res)))
            grow(Rect{snapLow(b.min.x, res), snapLow(b.min.y, res), snapHigh(b.max.x, res), snapHigh(b.max.y, res)});
    for (const CylinderObstacle& c : w.cylinders) {
        if (!blocksTravel(w, snapLow(c.zMin, res), snapHigh(c.zMax, res))) continue;
        // One rectangle per row of touched cells (same rule as the voxeliser).
        for (long j = static_cast<long>(std::floor((c.y - c.radius) / res)); j * res < c.y + c.radius; ++j) {
            long first = 0, last = -1;
            bool any = false;
            for (long i = static_cast<long>(std::floor((c.x - c.radius) / res)); i * res < c.x + c.radius; ++i) {
                const double cx = (i + 0.5) * res, cy = (j + 0.5) * res;
                const double dx = std::max(std::fabs(cx - c.x) - res / 2, 0.0), dy = std::max(std::fabs(cy - c.y) - res / 2, 0.0);
                if (dx * dx + dy * dy > c.radius * c.radius) continue;
                if (!any) first = i;
                last = i;
                any = true;
            }
            if (any) grow(Rect{first * res, j * res, (last + 1) * res, (j + 1) * res});
        }
    }
    return out;
}

bool strictlyInside(const Rect& r, double x, double y, double eps) {
    return x > r.x0 + eps && x < r.x1 - eps && y > r.y0 + eps && y < r.y1 - eps;
}

// Does the segment pass through the open interior of r?
bool crosses(const Rect& r, double ax, double ay, double bx, double by) {
    return segmentCrossesRectangle(r.x0, r.y0, r.x1, r.y1, ax, ay, bx, by);
}

// Geometry "exact": the real footprints, unsnapped, of the obstacles that meet the tool body at
// travel height, and the tangent graph's shortest paths among them.
PathCostMatrix buildOnExactGeometry(const std::string& builder, const Workcell& w, const CostMapOptions& options) {
    Stopwatch clock;
    std::vector<GrownFootprint> blocking;
    for (const GrownFootprint& f : grownFootprints(w, exactPrimitiveMargin(options)))
        if (blocksTravel(w, f.zMin, f.zMax)) blocking.push_back(f);
    const int n = static_cast<int>(w.tasks.size()) + 1;
    std::vector<Point3> terminals;
    for (int i = 0; i < n; ++i) terminals.push_back(w.travelPoint(i));
    for (int i = 0; i < n; ++i)
        for (const GrownFootprint& f : blocking)
            if (f.containsStrictly(terminals[i].x, terminals[i].y))
                throw UnreachableTaskError(w.describe() + ": the tool collides at travel height above " +
                                           (i == 0 ? std::string("the storage") : "task " + std::to_string(i)));
    const auto paths = tangentGraphShortestPaths(blocking, terminals, w.workspaceMin, w.workspaceMax);
    PathCostMatrix m(builder, w);
    for (int s = 0; s < n; ++s)
        for (int t = s + 1; t < n; ++t)
            if (!paths[s][t].empty()) m.setPath(s, t, paths[s][t]);
    m.finish(w);
    m.seconds = clock.seconds();
    return m;
}
}  // namespace

PathCostMatrix OracleCostBuilder::build(const Workcell& w, const CostMapOptions& options) const {
    if (w.octomapFile)
        throw InputError(w.describe() + ": the exact oracle needs primitive obstacles, not an OctoMap file");
    if (!w.meshes.empty())
        throw InputError(w.describe() + ": the exact oracle takes boxes and cylinders; mesh '" + w.meshes.front().label +
                         "' needs the rrtstar builder");
    if (w.geometry == ObstacleGeometry::Exact) return buildOnExactGeometry(name(), w, options);
    Stopwatch clock;
    const std::vector<Rect> rects = blockingRects(w, options.margin(w.resolution));
    const int n = static_cast<int>(w.tasks.size()) + 1;
    std::vector<Point3> nodes;
    for (int i = 0; i < n; ++i) nodes.push_back(w.travelPoint(i));
    const double z = w.travelHeight, push = 1e-7;
    auto inWorkspace = [&](double x, double y) {
        return x >= w.workspaceMin.x && x <= w.workspaceMax.x && y >= w.workspaceMin.y && y <= w.workspaceMax.y;
    };
    auto blocked = [&](double x, double y) {
        for (const Rect& r : rects)
            if (strictlyInside(r, x, y, 0.0)) return true;
        return false;
    };
    for (int i = 0; i < n; ++i)
        if (blocked(nodes[i].x, nodes[i].y))
            throw UnreachableTaskError(w.describe() + ": the tool collides at travel height above " +
                                       (i == 0 ? std::string("the storage") : "task " + std::to_string(i)));
    for (const Rect& r : rects)
        for (const auto& [x, y] : {std::pair{r.x0 - push, r.y0 - push}, {r.x1 + push, r.y0 - push}, {r.x0 - push, r.y1 + push},
                                  {r.x1 + push, r.y1 + push}})
            if (inWorkspace(x, y) && !blocked(x, y)) nodes.push_back(Point3{x, y, z});
    const int V = static_cast<int>(nodes.size());
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> edge(static_cast<size_t>(V) * V, inf);
    for (int a = 0; a < V; ++a) {
        edge[static_cast<size_t>(a) * V + a] = 0;
        for (int b = a + 1; b < V; ++b) {
            bool free = true;
            for (const Rect& r : rects)
                if (crosses(r, nodes[a].x, nodes[a].y, nodes[b].x, nodes[b].y)) {
                    free = false;
                    break;
                }
            if (free) edge[static_cast<size_t>(a) * V + b] = edge[static_cast<size_t>(b) * V + a] =
                          std::hypot(nodes[a].x - nodes[b].x, nodes[a].y - nodes[b].y);
        }
    }
    PathCostMatrix m(name(), w);
    for (int s = 0; s < n; ++s) {  // dense Dijkstra from every terminal
        std::vector<double> dist(V, inf);
        std::vector<int> prev(V, -1);
        std::vector<char> done(V, 0);
        dist[s] = 0;
        for (int round = 0; round < V; ++round) {
            int u = -1;
            for (int v = 0; v < V; ++v)
                if (!done[v] && (u < 0 || dist[v] < dist[u])) u = v;
            if (u < 0 || dist[u] == inf) break;
            done[u] = 1;
            for (int v = 0; v < V; ++v) {
                const double d = dist[u] + edge[static_cast<size_t>(u) * V + v];
                if (d < dist[v] - 1e-12) dist[v] = d, prev[v] = u;
            }
        }
        for (int t = s + 1; t < n; ++t) {
            if (dist[t] == inf) continue;
            std::vector<Point3> path;
            for (int v = t; v >= 0; v = prev[v]) path.push_back(nodes[v]);
            m.setPath(s, t, {path.rbegin(), path.rend()});
        }
    }
    m.finish(w);
    m.seconds = clock.seconds();
    return m;
}

}  // namespace gantryplan
