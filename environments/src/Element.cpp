#include "gantryplan/environments/Element.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace gantryplan {

bool containsPoint(const Polygon& p, double x, double y) {
    const size_t n = p.size();
    if (n < 3) return false;
    constexpr double eps = 1e-9;
    bool inside = false;
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        const Point3 &a = p[i], &b = p[j];
        // On an edge: inside (a nail on a zone's boundary is in the zone).
        const double cross = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
        if (std::abs(cross) <= eps * std::max(1.0, std::hypot(b.x - a.x, b.y - a.y)) && x >= std::min(a.x, b.x) - eps &&
            x <= std::max(a.x, b.x) + eps && y >= std::min(a.y, b.y) - eps && y <= std::max(a.y, b.y) + eps)
            return true;
        if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
    return inside;
}

double polygonArea(const Polygon& p) {
    double twice = 0;
    for (size_t i = 0, n = p.size(); i < n; ++i) twice += p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y;
    return std::abs(twice) / 2;
}

void PlanBox::add(double x, double y) {
    if (empty()) {
        minX = maxX = x, minY = maxY = y;
        return;
    }
    minX = std::min(minX, x), maxX = std::max(maxX, x), minY = std::min(minY, y), maxY = std::max(maxY, y);
}

void PlanBox::add(const PlanBox& o) {
    if (o.empty()) return;
    add(o.minX, o.minY);
    add(o.maxX, o.maxY);
}

PlanBox boundsOf(const Polygon& polygon) {
    PlanBox box{0, 0, -1, -1};
    for (const Point3& p : polygon) box.add(p.x, p.y);
    return box;
}

std::string LayerId::name() const { return (side == ElementSide::Inside ? "PLI" : "PLA") + std::to_string(number); }

std::string toString(ElementMemberKind kind) {
    switch (kind) {
        case ElementMemberKind::BottomPlate: return "bottom-plate";
        case ElementMemberKind::TopPlate: return "top-plate";
        case ElementMemberKind::Stud: return "stud";
        case ElementMemberKind::Longitudinal: return "longitudinal";
        case ElementMemberKind::Part: return "part";
        case ElementMemberKind::BuiltIn: return "built-in";
        case ElementMemberKind::Unprocessed: return "unprocessed";
    }
    return "?";
}

std::string toString(NailSpacingRule rule) { return rule == NailSpacingRule::Exact ? "exact" : "at-most"; }

std::string toString(ZoneKind kind) {
    switch (kind) {
        case ZoneKind::Protection: return "protection";
        case ZoneKind::BlockedSurface: return "blocked-surface";
        case ZoneKind::BlockedPlate: return "blocked-plate";
    }
    return "?";
}

double NailLine::length() const { return euclideanDistance(first, last, 2); }

double nailCount(double length, double spacing, NailSpacingRule rule) {
    if (length <= 0 || spacing <= 0) return 1;
    // A relative tolerance keeps a line written as a whole number of spacings (in mm, rounded) from
    // losing its last nail to round-off.
    const double gaps = length / spacing;
    const double tolerance = 1e-9 * std::max(1.0, gaps);
    return (rule == NailSpacingRule::Exact ? std::floor(gaps + tolerance) : std::ceil(gaps - tolerance)) + 1;
}

std::vector<Point3> nailPositions(const Point3& first, const Point3& last, double spacing, NailSpacingRule rule) {
    const double length = euclideanDistance(first, last, 2);
    const int n = static_cast<int>(nailCount(length, spacing, rule));
    std::vector<Point3> out;
    out.reserve(n);
    if (n == 1) return {first};
    const double step = rule == NailSpacingRule::Exact ? spacing : length / (n - 1);
    for (int k = 0; k < n; ++k) {
        const double t = std::min(1.0, k * step / length);
        out.push_back({first.x + t * (last.x - first.x), first.y + t * (last.y - first.y), first.z});
    }
    return out;
}

std::vector<LayerId> Element::layers() const {
    std::set<LayerId> used;
    for (const ElementBoard& b : boards) used.insert(b.layer);
    for (const NailLine& l : nailLines) used.insert(l.layer);
    for (const ElementZone& z : zones)
        if (z.onLayer) used.insert(z.layer);
    std::vector<LayerId> order;
    for (const ElementSide side : {viewedFrom, viewedFrom == ElementSide::Inside ? ElementSide::Outside : ElementSide::Inside})
        for (const LayerId& id : used)
            if (id.side == side) order.push_back(id);  // std::set orders numbers up: inner layers first
    return order;
}

bool isFrameMember(const ElementMember& m) {
    return m.kind != ElementMemberKind::Unprocessed && m.kind != ElementMemberKind::BuiltIn;
}

namespace {
// The lowest and highest z of the frame's members ({0, 0} without any).
std::pair<double, double> frameSpan(const std::vector<ElementMember>& members) {
    std::pair<double, double> span{0, 0};
    bool any = false;
    for (const ElementMember& m : members)
        if (isFrameMember(m)) {
            span = any ? std::pair{std::min(span.first, m.zMin), std::max(span.second, m.zMax)} : std::pair{m.zMin, m.zMax};
            any = true;
        }
    return span;
}
}  // namespace

double Element::frameTop() const { return frameSpan(members).second; }
double Element::frameBottom() const { return frameSpan(members).first; }

double Element::nailingFace(const LayerId& layer) const {
    // The boards of a layer are nailed through their outer face: the top of the thickest board
    // inside, the bottom outside; a layer without boards (number 0, or lines alone) is nailed on
    // the frame's face on its side.
    const bool inside = layer.side == ElementSide::Inside;
    double face = 0;
    bool boarded = false;
    for (const ElementBoard& b : boards)
        if (b.layer == layer) {
            const double outer = inside ? b.z + b.thickness : b.z;
            face = !boarded ? outer : inside ? std::max(face, outer) : std::min(face, outer);
            boarded = true;
        }
    return boarded ? face : inside ? frameTop() : frameBottom();
}

int Element::nailCount() const {
    size_t n = 0;
    for (const NailLine& l : nailLines) n += l.nails.size();
    return static_cast<int>(n);
}

PlanBox Element::extent() const {
    PlanBox box{0, 0, length, width};
    for (const ElementMember& m : members) box.add(boundsOf(m.outline));
    for (const ElementBoard& b : boards) box.add(boundsOf(b.outline));
    return box;
}

}  // namespace gantryplan
