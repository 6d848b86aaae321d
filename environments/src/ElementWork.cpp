#include "gantryplan/environments/ElementWork.h"

#include <algorithm>
#include <cmath>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {

constexpr double kTouch = 2e-3;   // members closer than this touch (the mm rounding of exports)
constexpr double kProud = 1e-4;   // a solid this far above the work plane stands proud of it

bool runsAlongY(const PlanBox& b) { return b.maxY - b.minY > b.maxX - b.minX; }

// How many candidate pairs (members that may touch, nails that may lie in a zone) an element may
// ask to be tested: an element of any real size asks for far fewer, and a hostile one is refused
// at once rather than worked on for hours (docs/elements.md "Bounds").
constexpr double kMaxTests = 2e8;

[[noreturn]] void tooMuchWork(const Element& e, const std::string& what) {
    throw InputError((e.file.empty() ? std::string("element '") + e.name + "'" : e.file) + ": " + what + " asks for more than " +
                     std::to_string(static_cast<long long>(kMaxTests)) + " tests");
}

// Joints where a member running along y ends on the long side of one running along x (a stud on
// a plate) or a member running along x ends on the side of one running along y (a noggin on a
// stud). The sides are sorted, so each end looks only at the sides within touching distance.
std::vector<FramingJoint> framingJoints(const Element& e, const WallNailing& nailing, double face) {
    struct Side {
        double at;  // the side's y (members along x) or x (members along y)
        int member;
    };
    std::vector<PlanBox> box(e.members.size());
    std::vector<Side> alongX, alongY;  // the long sides of the members running along x, along y
    for (size_t i = 0; i < e.members.size(); ++i) {
        if (!isFrameMember(e.members[i])) continue;
        box[i] = boundsOf(e.members[i].outline);
        auto& sides = runsAlongY(box[i]) ? alongY : alongX;
        const bool y = runsAlongY(box[i]);
        sides.push_back({y ? box[i].minX : box[i].minY, static_cast<int>(i)});
        sides.push_back({y ? box[i].maxX : box[i].maxY, static_cast<int>(i)});
    }
    auto byPosition = [](const Side& a, const Side& b) { return a.at < b.at || (a.at == b.at && a.member < b.member); };
    std::sort(alongX.begin(), alongX.end(), byPosition);
    std::sort(alongY.begin(), alongY.end(), byPosition);
    std::vector<FramingJoint> joints;
    double tests = 0;
    for (size_t i = 0; i < e.members.size(); ++i) {
        const ElementMember& a = e.members[i];
        if (!isFrameMember(a)) continue;
        const PlanBox& ab = box[i];
        const bool aAlongY = runsAlongY(ab);
        const std::vector<Side>& sides = aAlongY ? alongX : alongY;
        for (const double end : {aAlongY ? ab.minY : ab.minX, aAlongY ? ab.maxY : ab.maxX}) {
            auto it = std::lower_bound(sides.begin(), sides.end(), Side{end - kTouch, -1}, byPosition);
            for (; it != sides.end() && it->at <= end + kTouch; ++it) {
                if (++tests > kMaxTests) tooMuchWork(e, "finding the framing joints");
                const size_t j = static_cast<size_t>(it->member);
                const ElementMember& b = e.members[j];
                const PlanBox& bb = box[j];
                if (a.zMax < b.zMin - kTouch || b.zMax < a.zMin - kTouch) continue;
                // The end must meet the side along its width: the other member must span it.
                if (aAlongY ? (ab.maxX < bb.minX + kTouch || ab.minX > bb.maxX - kTouch) : (ab.maxY < bb.minY + kTouch || ab.minY > bb.maxY - kTouch))
                    continue;
                // ... from outside: the end touches the side that faces it, not the one behind it.
                const bool facing = end == (aAlongY ? ab.minY : ab.minX) ? it->at == (aAlongY ? bb.maxY : bb.maxX) : it->at == (aAlongY ? bb.minY : bb.minX);
                if (!facing) continue;
                const Point3 p = aAlongY ? Point3{(ab.minX + ab.maxX) / 2, (bb.minY + bb.maxY) / 2, face}
                                         : Point3{(bb.minX + bb.maxX) / 2, (ab.minY + ab.maxY) / 2, face};
                joints.push_back({p, aAlongY ? nailing.studToPlate : nailing.nogginToStud, {static_cast<int>(j), static_cast<int>(i)}});
            }
        }
    }
    return joints;
}

// Whether a zone blocks nails of `phase`: a layer's PSF its own layer's, a member's PSF and SZ
// every phase (the nails go into that member); a PSF of another code than 0 blocks no nails.
bool blocks(const ElementZone& z, const std::optional<LayerId>& layer) {
    if (z.kind == ZoneKind::Protection || (z.kind == ZoneKind::BlockedSurface && z.code != 0)) return false;
    if (!z.onLayer) return true;
    return layer && z.layer == *layer;
}

// Which of `points` lie in a zone that blocks `layer`: the points sorted along x, each zone tests
// only those within its bounds.
std::vector<char> blockedPoints(const Element& e, const std::optional<LayerId>& layer, const std::vector<Point3>& points, double& tests) {
    std::vector<char> out(points.size(), 0);
    std::vector<size_t> order(points.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return points[a].x < points[b].x; });
    for (const ElementZone& z : e.zones) {
        if (!blocks(z, layer)) continue;
        const PlanBox b = boundsOf(z.outline);
        auto first = std::lower_bound(order.begin(), order.end(), b.minX, [&](size_t k, double x) { return points[k].x < x; });
        auto last = std::upper_bound(first, order.end(), b.maxX, [&](double x, size_t k) { return x < points[k].x; });
        tests += static_cast<double>(last - first) * static_cast<double>(z.outline.size() + 1);
        if (tests > kMaxTests) tooMuchWork(e, "taking the nails of its blocked zones out");
        for (auto it = first; it != last; ++it) {
            const Point3& p = points[*it];
            if (!out[*it] && p.y >= b.minY && p.y <= b.maxY && containsPoint(z.outline, p.x, p.y)) out[*it] = 1;
        }
    }
    return out;
}

std::string label(const std::string& what, int line) { return what + (line > 0 ? " line " + std::to_string(line) : ""); }

// The solids standing at the phase: members, and the boards laid by then (layers up to this one
// on the side facing up, every layer of the side below), put in the phase's frame; those that
// stand proud of the work plane are obstacles, with the protection zones standing then.
std::vector<PhaseObstacle> phaseObstacles(const Element& e, const ElementPhase& phase, const std::vector<LayerId>& laid) {
    std::vector<PhaseObstacle> out;
    auto add = [&](const Polygon& outline, double zMin, double zMax, const std::string& what) {
        const double lo = phase.turned ? phase.workPlane - zMax : zMin - phase.workPlane;
        const double hi = phase.turned ? phase.workPlane - zMin : zMax - phase.workPlane;
        if (hi > kProud) out.push_back({outline, std::max(0.0, lo), hi, false, what});
    };
    for (const ElementMember& m : e.members)
        if (m.kind != ElementMemberKind::Unprocessed) add(m.outline, m.zMin, m.zMax, label(m.keyword, m.line));
    for (const ElementBoard& b : e.boards)
        if (std::find(laid.begin(), laid.end(), b.layer) != laid.end()) add(b.outline, b.z, b.z + b.thickness, label(b.layer.name(), b.line));
    for (const ElementZone& z : e.zones) {
        if (z.kind != ZoneKind::Protection) continue;
        if (z.onLayer && std::find(laid.begin(), laid.end(), z.layer) == laid.end()) continue;
        out.push_back({z.outline, 0, 0, true, label("PSZ", z.line)});
    }
    return out;
}

}  // namespace

int ElementPhase::nails() const {
    int n = 0;
    for (const FramingJoint& j : joints) n += j.demandNails;
    for (const NailLine& l : lines) n += static_cast<int>(l.nails.size());
    return n;
}

int ElementWork::nails() const {
    int n = 0;
    for (const ElementPhase& p : phases) n += p.nails();
    return n;
}

int ElementWork::nailsBlocked() const {
    int n = 0;
    for (const ElementPhase& p : phases) n += p.nailsBlocked;
    return n;
}

ElementWork elementWork(const Element& e, const ElementWorkRules& rules) {
    ElementWork work;
    double tests = 0;
    const std::vector<LayerId> layers = e.layers();
    std::vector<LayerId> laid;
    if (rules.nailsFraming) {
        ElementPhase frame;
        frame.name = "frame";
        // The frame is nailed from the side that faces up first (ELA).
        frame.turned = e.viewedFrom == ElementSide::Outside;
        frame.workPlane = frame.turned ? e.frameBottom() : e.frameTop();
        const std::vector<FramingJoint> joints = framingJoints(e, rules.nailing, frame.workPlane);
        std::vector<Point3> at;
        for (const FramingJoint& j : joints) at.push_back(j.position);
        const std::vector<char> out = blockedPoints(e, std::nullopt, at, tests);
        for (size_t k = 0; k < joints.size(); ++k) {
            if (out[k]) frame.nailsBlocked += joints[k].demandNails;
            else frame.joints.push_back(joints[k]);
        }
        frame.obstacles = phaseObstacles(e, frame, laid);
        work.phases.push_back(std::move(frame));
    }
    for (const LayerId& id : layers) {
        ElementPhase phase;
        phase.name = id.name();
        phase.layer = id;
        phase.workPlane = e.nailingFace(id);
        phase.turned = id.side == ElementSide::Outside;
        laid.push_back(id);
        std::vector<Point3> at;
        for (const NailLine& line : e.nailLines)
            if (line.layer == id)
                for (const Nail& n : line.nails) at.push_back(n.position);
        const std::vector<char> out = blockedPoints(e, id, at, tests);
        size_t k = 0;
        for (const NailLine& line : e.nailLines) {
            if (!(line.layer == id)) continue;
            NailLine kept = line;
            kept.nails.clear();
            for (const Nail& n : line.nails) {
                if (out[k++]) ++phase.nailsBlocked;
                else kept.nails.push_back(n);
            }
            if (!kept.nails.empty()) phase.lines.push_back(std::move(kept));
        }
        phase.obstacles = phaseObstacles(e, phase, laid);
        work.phases.push_back(std::move(phase));
    }
    return work;
}

}  // namespace gantryplan
