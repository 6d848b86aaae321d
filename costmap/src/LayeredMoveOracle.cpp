#include "gantryplan/costmap/LayeredMoveOracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "TangentGraph.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/lowlevel/GrownFootprint.h"
#include "gantryplan/lowlevel/MoveShaper.h"
#include "gantryplan/lowlevel/TravelPlanner.h"

namespace gantryplan {

LayeredMoves layeredMoveOracle(const Workcell& w, const std::vector<Point3>& standoff) {
    if (w.geometry != ObstacleGeometry::Exact || w.octomapFile || !w.meshes.empty())
        throw InputError(w.describe() + ": the layered move oracle needs geometry \"exact\" with boxes and cylinders only");
    const std::vector<GrownFootprint> all = grownFootprints(w, 0.0);
    const size_t n = standoff.size();
    const double inf = std::numeric_limits<double>::infinity();
    LayeredMoves out{std::vector<std::vector<double>>(n, std::vector<double>(n, inf)), std::vector<std::vector<double>>(n, std::vector<double>(n, 0.0)),
                     std::vector<std::vector<std::vector<Point3>>>(n, std::vector<std::vector<Point3>>(n))};
    std::vector<double> heights{w.travelHeight, w.workspaceMax.z};
    for (const Point3& s : standoff) heights.push_back(s.z);
    for (const GrownFootprint& f : all) heights.push_back(f.zMax);
    std::sort(heights.begin(), heights.end());
    heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
    const double lowest = std::min_element(standoff.begin(), standoff.end(), [](const Point3& a, const Point3& b) { return a.z < b.z; })->z;
    // The vertical from a standoff point up to z is free when no footprint over the point meets the
    // body anywhere on the way (the body spans [s.z, z + height] as it rises).
    auto riseFree = [&](const Point3& s, double z) {
        for (const GrownFootprint& f : all)
            if (f.meetsToolBody(s.z, z + w.tool.height) && f.containsStrictly(s.x, s.y)) return false;
        return true;
    };
    for (double z : heights) {
        if (z < lowest || z > w.workspaceMax.z) continue;
        std::vector<GrownFootprint> layer;
        for (const GrownFootprint& f : all)
            if (f.meetsToolBody(z, z + w.tool.height)) layer.push_back(f);
        std::vector<Point3> terminals;
        std::vector<char> reaches(n, 0);
        for (size_t i = 0; i < n; ++i) {
            terminals.push_back(Point3{standoff[i].x, standoff[i].y, z});
            reaches[i] = standoff[i].z <= z && riseFree(standoff[i], z);
        }
        // The tangent graph needs free terminals: the others (not reached) sit at a reached one's point.
        const size_t reached = static_cast<size_t>(std::find(reaches.begin(), reaches.end(), 1) - reaches.begin());
        if (reached == n) continue;
        std::vector<Point3> safe = terminals;
        for (size_t i = 0; i < n; ++i)
            if (!reaches[i]) safe[i] = terminals[reached];
        const auto paths = tangentGraphShortestPaths(layer, safe, w.workspaceMin, w.workspaceMax);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j) {
                if (!reaches[i] || !reaches[j] || paths[i][j].empty()) continue;
                const double length = (z - standoff[i].z) + pathLength(paths[i][j]) + (z - standoff[j].z);
                if (length >= out.length[i][j] - 1e-12) continue;
                std::vector<Point3> path{standoff[i]};
                for (const Point3& p : paths[i][j]) appendDistinct(path, p);
                appendDistinct(path, standoff[j]);
                out.length[i][j] = out.length[j][i] = length;
                out.height[i][j] = out.height[j][i] = z;
                out.paths[j][i].assign(path.rbegin(), path.rend());
                out.paths[i][j] = std::move(path);
            }
    }
    return out;
}

}  // namespace gantryplan
