#include "TangentGraph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace gantryplan {

namespace {
constexpr double kMaxArcPiece = 0.01;  // rad per circumscribed piece of an arc
constexpr double kEps = 1e-9;

struct Circle {
    double x, y, r;
};

struct Node {
    double x, y;
};

// A straight move (circle < 0) or an arc on `circle`, counterclockwise from node a's angle by `sweep`.
struct Edge {
    int a, b;
    double length;
    int circle = -1;
    double angleA = 0, sweep = 0;
};

// The arc's circumscribed polyline, from its start to its end point.
std::vector<Node> arcPolyline(const Circle& c, double angleA, double sweep) {
    const int pieces = std::max(1, static_cast<int>(std::ceil(sweep / kMaxArcPiece)));
    const double half = sweep / (2 * pieces), out = c.r / std::cos(half);
    std::vector<Node> points{{c.x + c.r * std::cos(angleA), c.y + c.r * std::sin(angleA)}};
    for (int k = 0; k < pieces; ++k) {
        const double a = angleA + (2 * k + 1) * half;
        points.push_back({c.x + out * std::cos(a), c.y + out * std::sin(a)});
    }
    points.push_back({c.x + c.r * std::cos(angleA + sweep), c.y + c.r * std::sin(angleA + sweep)});
    return points;
}

double polylineLength(const std::vector<Node>& p) {
    double length = 0;
    for (size_t k = 1; k < p.size(); ++k) length += std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
    return length;
}
}  // namespace

std::vector<std::vector<std::vector<Point3>>> tangentGraphShortestPaths(const std::vector<GrownFootprint>& obstacles,
                                                                       const std::vector<Point3>& terminals,
                                                                       const Point3& lo, const Point3& hi) {
    const int n = static_cast<int>(terminals.size());
    std::vector<Circle> circles;
    for (const Point3& t : terminals) circles.push_back({t.x, t.y, 0});
    for (const GrownFootprint& f : obstacles) {
        if (f.x0 == f.x1 && f.y0 == f.y1) circles.push_back({f.x0, f.y0, f.radius});
        else
            for (const double x : {f.x0, f.x1})
                for (const double y : {f.y0, f.y1}) circles.push_back({x, y, f.radius});
    }
    auto inWorkspace = [&](double x, double y) {
        return x >= lo.x - kEps && x <= hi.x + kEps && y >= lo.y - kEps && y <= hi.y + kEps;
    };
    auto pointFree = [&](double x, double y) {
        if (!inWorkspace(x, y)) return false;
        for (const GrownFootprint& f : obstacles)
            if (f.containsStrictly(x, y)) return false;
        return true;
    };
    auto segmentFree = [&](double ax, double ay, double bx, double by) {
        const double sx0 = std::min(ax, bx), sx1 = std::max(ax, bx), sy0 = std::min(ay, by), sy1 = std::max(ay, by);
        for (const GrownFootprint& f : obstacles) {
            if (f.x1 + f.radius < sx0 || f.x0 - f.radius > sx1 || f.y1 + f.radius < sy0 || f.y0 - f.radius > sy1) continue;
            if (f.segmentEntersInterior(ax, ay, bx, by)) return false;
        }
        return true;
    };

    std::vector<Node> nodes;
    std::vector<int> centreNode(circles.size(), -1);       // circles of radius 0: one node, the centre
    std::vector<std::vector<std::pair<double, int>>> onCircle(circles.size());  // (angle, node) of tangent points
    auto nodeAt = [&](int c, double x, double y) {
        if (circles[c].r == 0) {
            if (centreNode[c] < 0) centreNode[c] = static_cast<int>(nodes.size()), nodes.push_back({circles[c].x, circles[c].y});
            return centreNode[c];
        }
        const int id = static_cast<int>(nodes.size());
        nodes.push_back({x, y});
        onCircle[c].push_back({std::atan2(y - circles[c].y, x - circles[c].x), id});
        return id;
    };
    for (int c = 0; c < n; ++c) nodeAt(c, 0, 0);  // terminals are nodes 0..n-1
    std::vector<Edge> edges;

    // Bitangents: for circles (c1, r1), (c2, r2) the lines n . x = n . c1 + r1 touching both, with
    // r2 signed (+ outer, - inner): n = h u +- sqrt(1 - h^2) u_perp, h = (r1 - r2) / |c2 - c1|.
    const int C = static_cast<int>(circles.size());
    for (int i = 0; i < C; ++i)
        for (int j = i + 1; j < C; ++j) {
            const Circle &a = circles[i], &b = circles[j];
            const double dx = b.x - a.x, dy = b.y - a.y, d = std::hypot(dx, dy);
            if (d < kEps) continue;
            const double ux = dx / d, uy = dy / d;
            std::vector<std::pair<Node, Node>> lines;
            if (a.r == 0 && b.r == 0) {
                lines.push_back({{a.x, a.y}, {b.x, b.y}});
            } else {
                for (const double side : a.r == 0 || b.r == 0 ? std::vector<double>{1.0} : std::vector<double>{1.0, -1.0}) {
                    const double rb = side * b.r, h = (a.r - rb) / d;
                    if (h * h > 1) continue;
                    const double k = std::sqrt(std::max(0.0, 1 - h * h));
                    for (const double turn : {1.0, -1.0}) {
                        const double nx = ux * h - turn * uy * k, ny = uy * h + turn * ux * k;
                        lines.push_back({{a.x + a.r * nx, a.y + a.r * ny}, {b.x + rb * nx, b.y + rb * ny}});
                    }
                }
            }
            for (const auto& [p, q] : lines) {
                if ((i >= n && !pointFree(p.x, p.y)) || (j >= n && !pointFree(q.x, q.y)) || !segmentFree(p.x, p.y, q.x, q.y)) continue;
                const int u = nodeAt(i, p.x, p.y), v = nodeAt(j, q.x, q.y);
                edges.push_back(Edge{u, v, std::hypot(q.x - p.x, q.y - p.y)});
            }
        }
    // Arcs between neighbouring tangent points on each circle.
    for (int c = 0; c < C; ++c) {
        auto& points = onCircle[c];
        if (points.size() < 2) continue;
        std::sort(points.begin(), points.end());
        for (size_t k = 0; k < points.size(); ++k) {
            const auto& [angleA, u] = points[k];
            const auto& [angleB, v] = points[(k + 1) % points.size()];
            double sweep = angleB - angleA;
            if (k + 1 == points.size()) sweep += 2 * M_PI;
            if (sweep < 1e-12) {
                edges.push_back(Edge{u, v, 0.0});
                continue;
            }
            const std::vector<Node> arc = arcPolyline(circles[c], angleA, sweep);
            bool free = true;
            for (size_t q = 1; q < arc.size() && free; ++q)
                free = inWorkspace(arc[q].x, arc[q].y) && segmentFree(arc[q - 1].x, arc[q - 1].y, arc[q].x, arc[q].y);
            if (free) edges.push_back(Edge{u, v, polylineLength(arc), c, angleA, sweep});
        }
    }

    const int V = static_cast<int>(nodes.size());
    std::vector<std::vector<int>> incident(V);
    for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
        incident[edges[e].a].push_back(e);
        incident[edges[e].b].push_back(e);
    }
    const double z = terminals.empty() ? 0.0 : terminals.front().z;
    std::vector<std::vector<std::vector<Point3>>> paths(n, std::vector<std::vector<Point3>>(n));
    const double inf = std::numeric_limits<double>::infinity();
    for (int s = 0; s + 1 < n; ++s) {
        std::vector<double> dist(V, inf);
        std::vector<int> via(V, -1);  // the edge a node was reached by
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
        dist[s] = 0;
        queue.push({0.0, s});
        while (!queue.empty()) {
            const auto [d, u] = queue.top();
            queue.pop();
            if (d > dist[u]) continue;
            for (const int e : incident[u]) {
                const int v = edges[e].a == u ? edges[e].b : edges[e].a;
                if (d + edges[e].length < dist[v]) dist[v] = d + edges[e].length, via[v] = e, queue.push({dist[v], v});
            }
        }
        for (int t = s + 1; t < n; ++t) {
            if (dist[t] == inf) continue;
            std::vector<int> chain;
            for (int v = t; v != s;) {
                const Edge& e = edges[via[v]];
                chain.push_back(via[v]);
                v = e.a == v ? e.b : e.a;
            }
            std::vector<Point3> path{terminals[s]};
            int at = s;
            for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
                const Edge& e = edges[*it];
                const int next = e.a == at ? e.b : e.a;
                std::vector<Node> piece;
                if (e.circle < 0) piece = {nodes[at], nodes[next]};
                else {
                    piece = arcPolyline(circles[e.circle], e.angleA, e.sweep);
                    if (at != e.a) std::reverse(piece.begin(), piece.end());
                }
                for (size_t q = 1; q < piece.size(); ++q)
                    if (piece[q].x != path.back().x || piece[q].y != path.back().y) path.push_back(Point3{piece[q].x, piece[q].y, z});
                at = next;
            }
            path.back() = terminals[t];
            paths[s][t] = std::move(path);
        }
    }
    return paths;
}

}  // namespace gantryplan
