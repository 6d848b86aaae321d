#include "gantryplan/lowlevel/CornerRoadmap.h"

#include <cmath>
#include <limits>
#include <queue>

#include "gantryplan/core/ParallelFor.h"

namespace gantryplan {

CornerRoadmap::CornerRoadmap(const ToolCollisionChecker& checker, const std::vector<Point3>& terminals, double step, int threads,
                             size_t maxVertices) {
    if (terminals.empty()) return;
    const std::vector<Point3> corners = checker.travelPlaneCorners(1e-3);
    if (terminals.size() + corners.size() > maxVertices) return;
    terminals_ = terminals.size();
    vertices_ = terminals;
    vertices_.insert(vertices_.end(), corners.begin(), corners.end());
    const size_t n = vertices_.size();
    // Row a holds the free edges a-b for b > a; rows are taken by the threads in turn.
    std::vector<std::vector<std::pair<int, double>>> rows(n);
    parallelFor(n, threads, [&](size_t a, int) {
        for (size_t b = a + 1; b < n; ++b)
            if (checker.isSegmentFree(vertices_[a], vertices_[b], step))
                rows[a].push_back({static_cast<int>(b), euclideanDistance(vertices_[a], vertices_[b])});
    });
    edges_.assign(n, {});
    for (size_t a = 0; a < n; ++a)
        for (const auto& [b, length] : rows[a]) {
            edges_[a].push_back({b, length});
            edges_[static_cast<size_t>(b)].push_back({static_cast<int>(a), length});
        }
}

size_t CornerRoadmap::edgeCount() const {
    size_t count = 0;
    for (const auto& e : edges_) count += e.size();
    return count / 2;
}

std::vector<std::vector<Point3>> CornerRoadmap::shortestPathsFrom(int from) const {
    std::vector<std::vector<Point3>> out(terminals_);
    if (empty()) return out;
    const size_t n = vertices_.size();
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::vector<int> previous(n, -1);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    dist[static_cast<size_t>(from)] = 0;
    open.push({0.0, from});
    while (!open.empty()) {
        const auto [d, v] = open.top();
        open.pop();
        if (d > dist[static_cast<size_t>(v)]) continue;
        // Moves pass through terminals only as points on the way: the matrix's closure joins moves
        // through other nodes itself.
        if (v != from && static_cast<size_t>(v) < terminals_) continue;
        for (const auto& [u, length] : edges_[static_cast<size_t>(v)])
            if (d + length < dist[static_cast<size_t>(u)]) {
                dist[static_cast<size_t>(u)] = d + length;
                previous[static_cast<size_t>(u)] = v;
                open.push({d + length, u});
            }
    }
    for (size_t t = 0; t < terminals_; ++t) {
        if (static_cast<int>(t) == from || !std::isfinite(dist[t])) continue;
        std::vector<Point3> path;
        for (int v = static_cast<int>(t); v != -1; v = previous[static_cast<size_t>(v)]) path.push_back(vertices_[static_cast<size_t>(v)]);
        out[t].assign(path.rbegin(), path.rend());
    }
    return out;
}

}  // namespace gantryplan
