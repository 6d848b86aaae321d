#include "gantryplan/environments/WorkcellGenerator.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <type_traits>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"

namespace gantryplan {

std::string toString(WorkcellFamily f) {
    switch (f) {
        case WorkcellFamily::Open: return "open";
        case WorkcellFamily::Columns: return "columns";
        case WorkcellFamily::Stacks: return "stacks";
        case WorkcellFamily::Clamps: return "clamps";
        case WorkcellFamily::Mixed: return "mixed";
        case WorkcellFamily::Beams: return "beams";
    }
    return "?";
}

std::vector<WorkcellFamily> allWorkcellFamilies() {
    return {WorkcellFamily::Open, WorkcellFamily::Columns, WorkcellFamily::Stacks, WorkcellFamily::Clamps,
            WorkcellFamily::Mixed, WorkcellFamily::Beams};
}

std::string workcellFamilyNames(const std::string& separator) {
    std::string out;
    for (WorkcellFamily f : allWorkcellFamilies()) out += (out.empty() ? "" : separator) + toString(f);
    return out;
}

WorkcellFamily parseWorkcellFamily(const std::string& text) {
    for (WorkcellFamily f : allWorkcellFamilies())
        if (toString(f) == text) return f;
    throw InputError("workcell family '" + text + "' is not one of " + workcellFamilyNames(", "));
}

WorkcellGenerator::WorkcellGenerator(WorkcellRules rules) : rules_(rules) {}

std::string WorkcellGenerator::name(WorkcellFamily family, std::uint64_t seed, int index) {
    return name(family, FrameKind::Floor, seed, index);
}

std::string WorkcellGenerator::name(WorkcellFamily family, FrameKind kind, std::uint64_t seed, int index) {
    const std::string suffix = FloorFrameGenerator::instanceName(seed, index).substr(6);  // "s123-000"
    return toString(family) + "-" + (kind == FrameKind::Floor ? "" : toString(kind) + "-") + suffix;
}

namespace {
// Horizontal distance from point (x, y) to an obstacle footprint.
double footprintDistance(const BoxObstacle& b, double x, double y) {
    const double dx = std::max({b.min.x - x, 0.0, x - b.max.x}), dy = std::max({b.min.y - y, 0.0, y - b.max.y});
    return std::hypot(dx, dy);
}
double footprintDistance(const CylinderObstacle& c, double x, double y) {
    return std::max(0.0, std::hypot(x - c.x, y - c.y) - c.radius);
}

// Mid-way along a bay, or when members cross it there (blocking, noggins, a header), the middle
// of its longest stretch between crossings.
double clearMiddle(const FrameBay& bay) {
    const double middle = 0.5 * (bay.y0 + bay.y1);
    std::vector<double> stops{bay.y0, bay.y1};
    stops.insert(stops.end(), bay.crossings.begin(), bay.crossings.end());
    std::sort(stops.begin(), stops.end());
    bool crossed = false;
    for (double y : bay.crossings) crossed |= std::fabs(y - middle) < 0.1;
    if (!crossed) return middle;
    size_t longest = 0;
    for (size_t i = 1; i + 1 < stops.size(); ++i)
        if (stops[i + 1] - stops[i] > stops[longest + 1] - stops[longest]) longest = i;
    return 0.5 * (stops[longest] + stops[longest + 1]);
}

// The widest gap between the rows of connections (distinct task y) inside one frame's box.
std::pair<double, double> longestStretch(const Frame& frame, const FrameBox& box) {
    std::vector<double> rows;
    for (const FrameConnection& t : frame.tasks)
        if (t.position.x >= box.min.x - 1e-9 && t.position.x <= box.maxX() + 1e-9 && t.position.y >= box.min.y - 1e-9 &&
            t.position.y <= box.maxY() + 1e-9)
            rows.push_back(t.position.y);
    if (rows.size() < 2) return {box.min.y, box.maxY()};
    std::sort(rows.begin(), rows.end());
    std::pair<double, double> best{rows[0], rows[0]};
    for (size_t i = 1; i < rows.size(); ++i)
        if (rows[i] - rows[i - 1] > best.second - best.first) best = {rows[i - 1], rows[i]};
    return best;
}

constexpr double kNarrowestArm = 0.03;  // m, half width

// Every task and the storage lie in one free region at travel height: flood fill on a grid of
// tool positions, blocked where the tool footprint grown by `inflate` would meet a blocking
// obstacle footprint. The growth covers what the planners add: voxel snapping and a safety margin.
bool allReachable(const Workcell& w, double inflate) {
    const double step = 0.05;
    const int nx = static_cast<int>(std::ceil((w.workspaceMax.x - w.workspaceMin.x) / step)) + 1;
    const int ny = static_cast<int>(std::ceil((w.workspaceMax.y - w.workspaceMin.y) / step)) + 1;
    const double hx = w.tool.halfExtentX() + inflate, hy = w.tool.halfExtentY() + inflate;
    auto freeAt = [&](double x, double y) {
        for (const BoxObstacle& b : w.boxes)
            if (blocksTravel(w, b.min.z, b.max.z) && x + hx > b.min.x && x - hx < b.max.x && y + hy > b.min.y &&
                y - hy < b.max.y)
                return false;
        for (const CylinderObstacle& c : w.cylinders)
            if (blocksTravel(w, c.zMin, c.zMax) &&
                footprintDistance(BoxObstacle{{x - hx, y - hy, 0}, {x + hx, y + hy, 0}, {}}, c.x, c.y) < c.radius)
                return false;
        return true;
    };
    std::vector<char> free(static_cast<size_t>(nx) * ny), seen(free.size(), 0);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            free[static_cast<size_t>(i) * ny + j] = freeAt(w.workspaceMin.x + i * step, w.workspaceMin.y + j * step);
    auto cellOf = [&](const Point3& p) {
        const int i = std::clamp(static_cast<int>(std::lround((p.x - w.workspaceMin.x) / step)), 0, nx - 1);
        const int j = std::clamp(static_cast<int>(std::lround((p.y - w.workspaceMin.y) / step)), 0, ny - 1);
        return std::pair<int, int>{i, j};
    };
    // The storage and the tasks are clear by placement (a keep-out around each); the growth only
    // has to hold along the way between them.
    for (const WorkcellTask& t : w.tasks) {
        const auto c = cellOf(t.position);
        free[static_cast<size_t>(c.first) * ny + c.second] = 1;
    }
    std::queue<std::pair<int, int>> open;
    const auto start = cellOf(w.storage);
    free[static_cast<size_t>(start.first) * ny + start.second] = 1;
    open.push(start);
    seen[static_cast<size_t>(start.first) * ny + start.second] = 1;
    while (!open.empty()) {
        const auto [i, j] = open.front();
        open.pop();
        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
            const size_t k = static_cast<size_t>(a) * ny + b;
            if (free[k] && !seen[k]) seen[k] = 1, open.push({a, b});
        }
    }
    for (const WorkcellTask& t : w.tasks) {
        const auto c = cellOf(t.position);
        if (!seen[static_cast<size_t>(c.first) * ny + c.second]) return false;
    }
    return true;
}
}  // namespace

Workcell WorkcellGenerator::generate(WorkcellFamily family, std::uint64_t seed, int index) const {
    const Frame frame = FrameGenerator(rules_.frame).frame(seed, index);
    Workcell w;
    w.name = name(family, rules_.frame.kind, seed, index);
    w.family = toString(family);
    w.workspaceMin = Point3{0, 0, 0};
    w.workspaceMax = Point3{frame.workspaceWidth, frame.workspaceDepth, rules_.ceiling};
    w.storage = Point3{frame.storage.x, frame.storage.y, rules_.connectionHeight};
    w.travelHeight = rules_.travelHeight;
    w.tool = rules_.tool;
    w.capacityNails = frame.capacityNails;
    w.resolution = rules_.resolution;
    w.geometry = rules_.geometry;
    for (const FrameConnection& t : frame.tasks)
        w.tasks.push_back({Point3{t.position.x, t.position.y, rules_.connectionHeight}, t.demandNails});
    if (family == WorkcellFamily::Open) return w;

    Rng rng(seed ^ 0x5EED0B57ACu, static_cast<std::uint64_t>(index) * 8 + static_cast<std::uint64_t>(family));
    // The frames' bounding box: stacks stand beside it.
    const FrameBox bounds = frame.bounds();
    const double fx0 = bounds.min.x, fx1 = bounds.maxX(), fy0 = bounds.min.y, fy1 = bounds.maxY();
    const double keepOut = std::hypot(w.tool.halfExtentX(), w.tool.halfExtentY()) + rules_.clearance;
    // Also clear of the tool's box grown by one voxel and half the clearance: the planners see
    // voxel-snapped obstacles, which can reach a voxel closer than the primitive.
    const double boxX = w.tool.halfExtentX() + rules_.resolution + 0.5 * rules_.clearance;
    const double boxY = w.tool.halfExtentY() + rules_.resolution + 0.5 * rules_.clearance;
    auto meetsToolBox = [&](const auto& obstacle, double x, double y) {
        if constexpr (std::is_same_v<std::decay_t<decltype(obstacle)>, BoxObstacle>)
            return obstacle.min.x < x + boxX && obstacle.max.x > x - boxX && obstacle.min.y < y + boxY && obstacle.max.y > y - boxY;
        else
            return footprintDistance(BoxObstacle{{x - boxX, y - boxY, 0}, {x + boxX, y + boxY, 0}, {}}, obstacle.x, obstacle.y) <
                   obstacle.radius;
    };
    auto clearOfPoints = [&](const auto& obstacle) {
        if (footprintDistance(obstacle, w.storage.x, w.storage.y) < keepOut || meetsToolBox(obstacle, w.storage.x, w.storage.y))
            return false;
        for (const WorkcellTask& t : w.tasks)
            if (footprintDistance(obstacle, t.position.x, t.position.y) < keepOut || meetsToolBox(obstacle, t.position.x, t.position.y))
                return false;
        return true;
    };
    auto insideWorkspace = [&](double x0, double y0, double x1, double y1) {
        return x0 >= 0 && y0 >= 0 && x1 <= w.workspaceMax.x && y1 <= w.workspaceMax.y;
    };
    // On any frame of the table (the gaps between frames are floor space).
    auto overlapsFrame = [&](double x0, double y0, double x1, double y1, double margin) {
        for (const FrameBox& b : frame.frames)
            if (x1 > b.min.x - margin && x0 < b.maxX() + margin && y1 > b.min.y - margin && y0 < b.maxY() + margin) return true;
        return false;
    };
    const bool columns = family == WorkcellFamily::Columns || family == WorkcellFamily::Mixed;
    const bool stacks = family == WorkcellFamily::Stacks || family == WorkcellFamily::Mixed;
    const bool clamps = family == WorkcellFamily::Clamps || family == WorkcellFamily::Mixed;
    const bool mixed = family == WorkcellFamily::Mixed;
    if (clamps && frame.bays.empty()) throw InputError("clamps workcells need a frame with joists or studs");
    if (family == WorkcellFamily::Beams && rules_.connectionHeight + 0.1 >= rules_.travelHeight)
        throw InputError("beams workcells need the travel height at least 0.1 m above the connection plane");

    for (int attempt = 0; attempt < 200; ++attempt) {
        w.boxes.clear();
        w.cylinders.clear();
        if (columns) {
            const int count = mixed ? rng.uniformInt(1, 2) : rng.uniformInt(2, 4);
            for (int k = 0, tries = 0; k < count && tries < 200; ++tries) {
                const bool round = rng.bernoulli(0.5);
                const double half = rng.uniformReal(0.12, 0.25);
                double x = rng.uniformReal(half, w.workspaceMax.x - half), y = rng.uniformReal(half, w.workspaceMax.y - half);
                if (k == 0 && tries < 100) {
                    // The first column stands between the storage and the frame, as columns of a
                    // hall often do: it is the one that changes the storage-to-task costs.
                    const WorkcellTask& t = w.tasks[rng.uniformInt(0, static_cast<int>(w.tasks.size()) - 1)];
                    const double f = rng.uniformReal(0.3, 0.7), side = rng.uniformReal(-0.2, 0.2);
                    const double dx = t.position.x - w.storage.x, dy = t.position.y - w.storage.y, len = std::hypot(dx, dy);
                    x = w.storage.x + f * dx - side * dy / len;
                    y = w.storage.y + f * dy + side * dx / len;
                    if (!insideWorkspace(x - half, y - half, x + half, y + half)) continue;
                }
                if (overlapsFrame(x - half, y - half, x + half, y + half, 0.15)) continue;
                if (round) {
                    CylinderObstacle c{x, y, half, 0.0, rules_.ceiling + 0.5, "column " + std::to_string(k + 1)};
                    if (!clearOfPoints(c)) continue;
                    w.cylinders.push_back(c);
                } else {
                    BoxObstacle b{{x - half, y - half, 0.0}, {x + half, y + half, rules_.ceiling + 0.5}, "column " + std::to_string(k + 1)};
                    if (!clearOfPoints(b)) continue;
                    w.boxes.push_back(b);
                }
                ++k;
            }
        }
        if (stacks) {
            const int count = mixed ? rng.uniformInt(1, 3) : rng.uniformInt(2, 5);
            for (int k = 0, tries = 0; k < count && tries < 300; ++tries) {
                const double sx = rng.uniformReal(0.3, 1.2), sy = rng.uniformReal(0.3, 0.8);
                const double height = rng.uniformReal(0.3, 1.5);
                // Beside the frame: within 1 m of its box, not on it.
                const double x0 = rng.uniformReal(fx0 - 1.0 - sx, fx1 + 1.0), y0 = rng.uniformReal(fy0 - 1.0 - sy, fy1 + 1.0);
                if (!insideWorkspace(x0, y0, x0 + sx, y0 + sy) || overlapsFrame(x0, y0, x0 + sx, y0 + sy, 0.1)) continue;
                BoxObstacle b{{x0, y0, 0.0}, {x0 + sx, y0 + sy, height}, (height < rules_.travelHeight ? "low stack " : "stack ") + std::to_string(k + 1)};
                if (!clearOfPoints(b)) continue;
                w.boxes.push_back(b);
                ++k;
            }
        }
        if (clamps) {
            const int count = mixed ? rng.uniformInt(2, 4) : rng.uniformInt(3, 6);
            for (int k = 0, tries = 0; k < count && tries < 300; ++tries) {
                // Between two neighbouring joists (studs), at one of their ends or mid-way.
                const FrameBay& bay = frame.bays[rng.uniformInt(0, static_cast<int>(frame.bays.size()) - 1)];
                const double x = 0.5 * (bay.x0 + bay.x1);
                const int where = rng.uniformInt(0, 2);
                const double y = where == 0 ? bay.y0 : where == 1 ? bay.y1 : clearMiddle(bay);
                CylinderObstacle c{x, y, rng.uniformReal(0.03, 0.06), 0.0, rng.uniformReal(1.2, rules_.ceiling),
                                   "clamp " + std::to_string(k + 1)};
                if (!clearOfPoints(c)) continue;
                bool duplicate = false;
                for (const CylinderObstacle& other : w.cylinders) duplicate |= std::hypot(other.x - x, other.y - y) < 1e-9;
                if (duplicate) continue;
                w.cylinders.push_back(c);
                ++k;
            }
        }
        if (family == WorkcellFamily::Beams) {
            // One or two arms from the workspace's left or right edge across the frame between the
            // headers (plates), ending short of the frame's far side so the rows stay connected. The
            // arm clears the joists (it holds them down from above) but not the tool at travel
            // height. On a table of several frames the arms hold one of them, drawn first.
            const FrameBox& held =
                frame.frames.size() == 1 ? frame.frames[0] : frame.frames[rng.uniformInt(0, static_cast<int>(frame.frames.size()) - 1)];
            const double hx0 = held.min.x, hx1 = held.maxX();
            // The arms lie in the frame's longest stretch between rows of connections (the paper
            // frame: between its headers); in a short stretch they move to its middle and narrow.
            const auto [sy0, sy1] = longestStretch(frame, held);
            const double armClearance = std::max(keepOut, boxY) + 1e-6;
            if (0.5 * (sy1 - sy0) - armClearance < kNarrowestArm)
                throw InputError("beams workcells: " + w.name + " has no stretch between rows of connections wide enough "
                                            "for a hold-down arm (fewer --blocking-rows or --noggin-rows, or longer --joist-length)");
            const int count = rng.uniformInt(1, 2);
            const bool fromLeft = rng.bernoulli(0.5);
            for (int k = 0; k < count; ++k) {
                const bool left = k == 0 ? fromLeft : !fromLeft;
                const double u = count == 1 ? rng.uniformReal(0.4, 0.6) : (k == 0 ? rng.uniformReal(0.3, 0.4) : rng.uniformReal(0.6, 0.7));
                double yc = sy0 + u * (sy1 - sy0), half = rng.uniformReal(0.05, 0.1);
                if (std::min(yc - sy0, sy1 - yc) - armClearance < half) {
                    const double lowest = sy0 + armClearance + half, highest = sy1 - armClearance - half;
                    if (lowest <= highest) yc = std::clamp(yc, lowest, highest);
                    else yc = 0.5 * (sy0 + sy1), half = 0.5 * (sy1 - sy0) - armClearance;
                }
                const double reach = rng.uniformReal(0.65, 0.9) * (hx1 - hx0);
                const double x0 = left ? 0.0 : hx1 - reach, x1 = left ? hx0 + reach : w.workspaceMax.x;
                const double zMin = rules_.connectionHeight + 0.1, zMax = rules_.travelHeight + rng.uniformReal(0.1, 0.4);
                BoxObstacle b{{x0, yc - half, zMin}, {x1, yc + half, zMax}, "hold-down arm " + std::to_string(k + 1)};
                if (clearOfPoints(b)) w.boxes.push_back(b);
            }
            if (w.boxes.empty()) continue;  // the storage sat where the arm goes: redraw
        }
        // Grown by one voxel: the planners see voxel-snapped footprints.
        if (allReachable(w, w.resolution)) return w;
    }
    throw InfeasibleError("workcell generator: no reachable layout for " + w.name + " after 200 draws");
}

}  // namespace gantryplan
