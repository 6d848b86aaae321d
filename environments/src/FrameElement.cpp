#include "gantryplan/environments/FrameElement.h"

#include <algorithm>
#include <cmath>

namespace gantryplan {

namespace {

constexpr double kOnLine = 1e-6;

bool alongY(const FrameMember& m) { return std::abs(m.end.y - m.start.y) > std::abs(m.end.x - m.start.x); }

// Whether point p lies on the centre line of a member perpendicular to `m`.
bool endsOnCrossMember(const Frame& f, const FrameMember& m, const Point3& p) {
    for (const FrameMember& o : f.members) {
        if (&o == &m || alongY(o) == alongY(m)) continue;
        const double lo = alongY(o) ? std::min(o.start.y, o.end.y) : std::min(o.start.x, o.end.x);
        const double hi = alongY(o) ? std::max(o.start.y, o.end.y) : std::max(o.start.x, o.end.x);
        const double along = alongY(o) ? p.y : p.x, across = alongY(o) ? p.x - o.start.x : p.y - o.start.y;
        if (std::abs(across) < kOnLine && along >= lo - kOnLine && along <= hi + kOnLine) return true;
    }
    return false;
}

ElementMemberKind kindOf(const FrameMember& m) {
    if (alongY(m)) return ElementMemberKind::Stud;
    switch (m.kind) {
        case MemberKind::BottomPlate: return ElementMemberKind::BottomPlate;
        case MemberKind::TopPlate:
        case MemberKind::CapPlate: return ElementMemberKind::TopPlate;
        default: return ElementMemberKind::Longitudinal;
    }
}

}  // namespace

Element elementFromFrame(const Frame& f, const std::string& name, const FrameElementRules& r) {
    Element e;
    e.name = name;
    e.type = f.kind == FrameKind::Floor ? "DECKE" : "WAND";
    e.version = "3.4";
    const FrameBox box = f.bounds();
    // The element's origin at the frames' lower-left corner, grown by half a member.
    const double ox = box.min.x - r.memberWidth / 2, oy = box.min.y - r.memberWidth / 2;
    e.length = box.width + r.memberWidth, e.width = box.depth + r.memberWidth, e.thickness = r.memberDepth + r.boardThickness;
    const double half = r.memberWidth / 2;
    for (const FrameMember& m : f.members) {
        Point3 a = m.start, b = m.end;
        const bool y = alongY(m);
        if ((y ? a.y : a.x) > (y ? b.y : b.x)) std::swap(a, b);
        // A member's end on a cross member's centre line butts against its side.
        double lo = (y ? a.y : a.x) + (endsOnCrossMember(f, m, a) ? half : -half);
        double hi = (y ? b.y : b.x) - (endsOnCrossMember(f, m, b) ? half : -half);
        if (hi - lo < 1e-3) lo = (lo + hi) / 2 - 5e-4, hi = lo + 1e-3;
        const double c = y ? a.x : a.y;
        ElementMember em;
        em.kind = kindOf(m);
        em.keyword = em.kind == ElementMemberKind::Stud ? "QS" : em.kind == ElementMemberKind::BottomPlate ? "UG"
                     : em.kind == ElementMemberKind::TopPlate                                            ? "OG"
                                                                                                         : "LS";
        em.name = toString(m.kind);
        const double x0 = (y ? c - half : lo) - ox, x1 = (y ? c + half : hi) - ox;
        const double y0 = (y ? lo : c - half) - oy, y1 = (y ? hi : c + half) - oy;
        em.outline = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
        em.zMin = 0, em.zMax = r.memberDepth;
        e.members.push_back(std::move(em));
    }
    const LayerId layer{ElementSide::Inside, 1};
    for (const FrameBox& fb : f.frames) {
        const double fx0 = fb.min.x - half - ox, fy0 = fb.min.y - half - oy;
        const double fx1 = fb.maxX() + half - ox, fy1 = fb.maxY() + half - oy;
        for (double bx = fx0; bx < fx1 - 1e-6; bx += r.boardLength)
            for (double by = fy0; by < fy1 - 1e-6; by += r.boardWidth) {
                ElementBoard board;
                board.layer = layer;
                board.name = "board";
                const double bx1 = std::min(fx1, bx + r.boardLength), by1 = std::min(fy1, by + r.boardWidth);
                board.outline = {{bx, by, 0}, {bx1, by, 0}, {bx1, by1, 0}, {bx, by1, 0}};
                board.thickness = r.boardThickness;
                board.z = r.memberDepth;
                e.boards.push_back(board);
                // A nail line along every member under the board, its centre line clipped to the board.
                for (const ElementMember& m : e.members) {
                    const PlanBox mb = boundsOf(m.outline);
                    const bool y = m.kind == ElementMemberKind::Stud;
                    const double c = y ? (mb.minX + mb.maxX) / 2 : (mb.minY + mb.maxY) / 2;
                    if (c < (y ? bx : by) + r.edgeDistance || c > (y ? bx1 : by1) - r.edgeDistance) continue;
                    const double lo = std::max(y ? mb.minY : mb.minX, (y ? by : bx) + r.edgeDistance);
                    const double hi = std::min(y ? mb.maxY : mb.maxX, (y ? by1 : bx1) - r.edgeDistance);
                    if (hi < lo) continue;
                    NailLine l;
                    l.layer = layer;
                    l.first = y ? Point3{c, lo, 0} : Point3{lo, c, 0};
                    l.last = y ? Point3{c, hi, 0} : Point3{hi, c, 0};
                    l.spacing = hi > lo ? r.nailSpacing : 0;
                    l.unit = r.unit;
                    e.nailLines.push_back(l);
                }
            }
    }
    const double face = e.nailingFace(layer);
    for (NailLine& l : e.nailLines) {
        l.first.z = l.last.z = face;
        for (const Point3& p : nailPositions(l.first, l.last, l.spacing, NailSpacingRule::Exact)) l.nails.push_back({p, l.unit});
    }
    return e;
}

}  // namespace gantryplan
