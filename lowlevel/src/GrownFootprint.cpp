#include "gantryplan/lowlevel/GrownFootprint.h"

#include <algorithm>
#include <cmath>

namespace gantryplan {

namespace {
constexpr double kTouch = 1e-9;

double distanceToRectangle(double x0, double y0, double x1, double y1, double x, double y) {
    return std::hypot(std::max({x0 - x, 0.0, x - x1}), std::max({y0 - y, 0.0, y - y1}));
}

double distanceToSegment(double px, double py, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(ax + t * dx - px, ay + t * dy - py);
}

// Does the segment meet the closed rectangle? (Liang–Barsky without shrinking.)
bool segmentMeetsClosedRectangle(double x0, double y0, double x1, double y1, double ax, double ay, double bx, double by) {
    double t0 = 0, t1 = 1;
    const double dx = bx - ax, dy = by - ay;
    const double p[4] = {-dx, dx, -dy, dy}, q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0) {
            if (q[k] < 0) return false;
            continue;
        }
        const double t = q[k] / p[k];
        if (p[k] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        if (t0 > t1) return false;
    }
    return true;
}
}  // namespace

bool segmentCrossesRectangle(double rx0, double ry0, double rx1, double ry1, double ax, double ay, double bx, double by) {
    const double x0 = rx0 + kTouch, y0 = ry0 + kTouch, x1 = rx1 - kTouch, y1 = ry1 - kTouch;
    double t0 = 0, t1 = 1;
    const double dx = bx - ax, dy = by - ay;
    const double p[4] = {-dx, dx, -dy, dy}, q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0) {
            if (q[k] <= 0) return false;
            continue;
        }
        const double t = q[k] / p[k];
        if (p[k] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        if (t0 >= t1) return false;
    }
    return t1 - t0 > 1e-12;
}

bool GrownFootprint::containsStrictly(double x, double y) const {
    if (radius == 0) return x > x0 + kTouch && x < x1 - kTouch && y > y0 + kTouch && y < y1 - kTouch;
    return distanceToRectangle(x0, y0, x1, y1, x, y) < radius - kTouch;
}

bool GrownFootprint::segmentEntersInterior(double ax, double ay, double bx, double by) const {
    if (radius == 0) {
        if (ax == bx && ay == by) return containsStrictly(ax, ay);
        return segmentCrossesRectangle(x0, y0, x1, y1, ax, ay, bx, by);
    }
    // Points within `radius` of the core: the segment enters when it comes closer than that. Two
    // disjoint convex sets are closest at a vertex of one of them: an end of the segment or a
    // corner of the core.
    if (segmentMeetsClosedRectangle(x0, y0, x1, y1, ax, ay, bx, by)) return true;
    double d = std::min(distanceToRectangle(x0, y0, x1, y1, ax, ay), distanceToRectangle(x0, y0, x1, y1, bx, by));
    for (const double cx : {x0, x1})
        for (const double cy : {y0, y1}) d = std::min(d, distanceToSegment(cx, cy, ax, ay, bx, by));
    return d < radius - kTouch;
}

std::vector<GrownFootprint> grownFootprints(const Workcell& w, double margin) {
    std::vector<GrownFootprint> out;
    const bool boxTool = w.tool.kind == ToolShape::Kind::Box;
    // A box tool grows the core by its half extents; a cylinder tool rounds it by its radius.
    const double hx = boxTool ? w.tool.sizeX / 2 + margin : 0, hy = boxTool ? w.tool.sizeY / 2 + margin : 0;
    const double toolRadius = boxTool ? 0 : w.tool.radius + margin;
    for (const BoxObstacle& b : w.boxes)
        out.push_back(GrownFootprint{b.min.x - hx, b.min.y - hy, b.max.x + hx, b.max.y + hy, toolRadius, b.min.z, b.max.z});
    for (const CylinderObstacle& c : w.cylinders)
        out.push_back(GrownFootprint{c.x - hx, c.y - hy, c.x + hx, c.y + hy, toolRadius + c.radius, c.zMin, c.zMax});
    return out;
}

}  // namespace gantryplan
