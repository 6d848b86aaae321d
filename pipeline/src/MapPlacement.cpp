#include "gantryplan/pipeline/MapPlacement.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace gantryplan {

// The open workcell of (seed, index) moved into a window of a real map: the frame keeps its
// place relative to the window, and every task or storage point where the tool would collide
// at travel height moves to the nearest free point (rings of 5 cm).
Workcell placeFrameInMap(const WorkcellGenerator& generator, FrameKind kind, std::uint64_t seed, int index,
                         const std::string& mapFile, const std::vector<double>& window) {
    if (window.size() != 4) throw InputError("a map window takes four values: x0 y0 x1 y1");
    Workcell w = generator.generate(WorkcellFamily::Open, seed, index);
    const double sx = (window[2] - window[0]) / w.workspaceMax.x, sy = (window[3] - window[1]) / w.workspaceMax.y;
    if (sx <= 0 || sy <= 0) throw InputError("the map window must have x1 > x0 and y1 > y0");
    const double scale = std::min({sx, sy, 1.0});
    const double ox = window[0] + 0.5 * ((window[2] - window[0]) - scale * w.workspaceMax.x);
    const double oy = window[1] + 0.5 * ((window[3] - window[1]) - scale * w.workspaceMax.y);
    auto move = [&](Point3 p) { return Point3{ox + scale * p.x, oy + scale * p.y, p.z}; };
    w.name = "map-" + std::filesystem::path(mapFile).stem().string() + "-" + WorkcellGenerator::name(WorkcellFamily::Open, kind, seed, index).substr(5);
    w.family = "map";
    w.storage = move(w.storage);
    for (WorkcellTask& t : w.tasks) t.position = move(t.position);
    w.workspaceMin = Point3{window[0], window[1], 0.1};
    w.workspaceMax = Point3{window[2], window[3], 2.2};
    w.travelHeight = 0.9;
    w.octomapFile = std::filesystem::absolute(mapFile);
    const std::shared_ptr<octomap::OcTree> map = buildOccupancyMap(w);
    // A window the map does not reach would be a cell of unknown, so free, space: refused.
    double mx0 = 0, my0 = 0, mz0 = 0, mx1 = 0, my1 = 0, mz1 = 0;
    map->getMetricMin(mx0, my0, mz0);
    map->getMetricMax(mx1, my1, mz1);
    if (map->size() == 0 || window[0] < mx0 || window[1] < my0 || window[2] > mx1 || window[3] > my1) {
        std::ostringstream os;
        os << std::fixed << std::setprecision(2) << "the map window " << window[0] << " " << window[1] << " " << window[2] << " "
           << window[3] << " m reaches outside the map " << mapFile << " (x " << mx0 << ".." << mx1 << ", y " << my0 << ".." << my1 << " m)";
        throw InputError(os.str());
    }
    // Placed with a margin above the planners' (their RRT* trees grow the tool by 3.75 cm).
    const ToolCollisionChecker checker(map, w, 0.05);
    auto freeAt = [&](double x, double y) { return checker.isFree(Point3{x, y, w.travelHeight}); };
    // Free points reachable from the storage at travel height (flood fill on a 5 cm grid).
    const double step = 0.05;
    const int nx = static_cast<int>((window[2] - window[0]) / step), ny = static_cast<int>((window[3] - window[1]) / step);
    auto centre = [&](int i, int j) { return Point3{window[0] + (i + 0.5) * step, window[1] + (j + 0.5) * step, 0.0}; };
    auto nearestCell = [&](const Point3& p, const std::vector<char>& allowed) {
        int best = -1;
        double bestDistance = 1e300;
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) {
                if (!allowed[static_cast<size_t>(i) * ny + j]) continue;
                const Point3 c = centre(i, j);
                const double d = std::hypot(c.x - p.x, c.y - p.y);
                if (d < bestDistance) bestDistance = d, best = i * ny + j;
            }
        return best;
    };
    std::vector<char> free(static_cast<size_t>(nx) * ny), reachable(free.size(), 0);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) free[static_cast<size_t>(i) * ny + j] = freeAt(centre(i, j).x, centre(i, j).y);
    const int start = nearestCell(w.storage, free);
    if (start < 0) throw InputError(mapFile + ": the map window has no free point at travel height");
    std::vector<int> open{start};
    reachable[start] = 1;
    while (!open.empty()) {
        const int c = open.back();
        open.pop_back();
        const int i = c / ny, j = c % ny;
        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
            const size_t k = static_cast<size_t>(a) * ny + b;
            if (free[k] && !reachable[k]) reachable[k] = 1, open.push_back(static_cast<int>(k));
        }
    }
    auto nudge = [&](Point3& p) {
        const size_t here = static_cast<size_t>(std::clamp(static_cast<int>((p.x - window[0]) / step), 0, nx - 1)) * ny +
                            std::clamp(static_cast<int>((p.y - window[1]) / step), 0, ny - 1);
        if (reachable[here] && freeAt(p.x, p.y)) return;
        const Point3 c = centre(nearestCell(p, reachable) / ny, nearestCell(p, reachable) % ny);
        p = Point3{c.x, c.y, p.z};
    };
    nudge(w.storage);
    for (WorkcellTask& t : w.tasks) nudge(t.position);
    // One work height for the frame: the lowest (from the generator's connection height up, in
    // 5 cm steps) where the tool descends freely from travel height at the storage and every task.
    auto descendsFreely = [&](double z) {
        auto ok = [&](const Point3& p) {
            return checker.isSegmentFree(Point3{p.x, p.y, w.travelHeight}, Point3{p.x, p.y, z}, 0.5 * checker.mapResolution());
        };
        if (!ok(w.storage)) return false;
        for (const WorkcellTask& t : w.tasks)
            if (!ok(t.position)) return false;
        return true;
    };
    double z = w.storage.z;
    while (z < w.travelHeight && !descendsFreely(z)) z += 0.05;
    z = std::min(std::round(z * 100) / 100, w.travelHeight);
    w.storage.z = z;
    for (WorkcellTask& t : w.tasks) t.position.z = z;
    return w;
}

}  // namespace gantryplan
