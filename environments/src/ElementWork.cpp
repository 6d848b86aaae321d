#include "environments/ElementWork.h"

#include <algorithm>
#include <cmath>

namespace gantryplan {

namespace {

constexpr double kTouch = 2e-3;   // members closer than this touch (the mm rounding of exports)
constexpr double kProud = 1e-4;   // a solid this far above the work plane stands proud of it

bool runsAlongY(const ElementMember& m) {
    const PlanBox b = boundsOf(m.outline);
    return b.maxY - b.minY > b.maxX - b.minX;
}

bool isFraming(const ElementMember& m) { return m.kind != ElementMemberKind::Unprocessed && m.kind != ElementMemberKind::BuiltIn; }

// Joints where a member running along y ends on one running along x (a stud on a plate) or a
// member running along x ends on the side of one running along y (a noggin on a stud).
std::vector<FramingJoint> framingJoints(const Element& e, const WallNailing& nailing) {
    std::vector<FramingJoint> joints;
    const double top = e.frameTop();
    for (size_t i = 0; i < e.members.size(); ++i) {
        const ElementMember& a = e.members[i];
        if (!isFraming(a)) continue;
        const PlanBox ab = boundsOf(a.outline);
        const bool aAlongY = runsAlongY(a);
        for (size_t j = 0; j < e.members.size(); ++j) {
            const ElementMember& b = e.members[j];
            if (i == j || !isFraming(b) || runsAlongY(b) == aAlongY) continue;
            const PlanBox bb = boundsOf(b.outline);
            if (a.zMax < b.zMin - kTouch || b.zMax < a.zMin - kTouch) continue;
            if (aAlongY) {  // a stud: does one of its ends sit on b's long side?
                if (ab.maxX < bb.minX + kTouch || ab.minX > bb.maxX - kTouch) continue;
                const double x = (ab.minX + ab.maxX) / 2, y = (bb.minY + bb.maxY) / 2;
                if (std::abs(ab.minY - bb.maxY) <= kTouch || std::abs(ab.maxY - bb.minY) <= kTouch)
                    joints.push_back({{x, y, top}, nailing.studToPlate, {static_cast<int>(j), static_cast<int>(i)}});
            } else {  // a cross member: does one of its ends meet b's side?
                if (ab.maxY < bb.minY + kTouch || ab.minY > bb.maxY - kTouch) continue;
                const double y = (ab.minY + ab.maxY) / 2, x = (bb.minX + bb.maxX) / 2;
                if (std::abs(ab.minX - bb.maxX) <= kTouch || std::abs(ab.maxX - bb.minX) <= kTouch)
                    joints.push_back({{x, y, top}, nailing.nogginToStud, {static_cast<int>(j), static_cast<int>(i)}});
            }
        }
    }
    return joints;
}

// Whether a zone blocks nails of `phase`: a layer's PSF its own layer's, a member's PSF and SZ
// every phase (the nails go into that member).
bool blocks(const ElementZone& z, const std::optional<LayerId>& layer) {
    if (z.kind == ZoneKind::Protection) return false;
    if (!z.onLayer) return true;
    return layer && z.layer == *layer;
}

bool blocked(const Element& e, const std::optional<LayerId>& layer, double x, double y) {
    for (const ElementZone& z : e.zones)
        if (blocks(z, layer) && containsPoint(z.outline, x, y)) return true;
    return false;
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
    const std::vector<LayerId> layers = e.layers();
    std::vector<LayerId> laid;
    if (rules.nailsFraming) {
        ElementPhase frame;
        frame.name = "frame";
        frame.workPlane = e.frameTop();
        for (const FramingJoint& j : framingJoints(e, rules.nailing)) {
            if (blocked(e, std::nullopt, j.position.x, j.position.y)) frame.nailsBlocked += j.demandNails;
            else frame.joints.push_back(j);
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
        for (const NailLine& line : e.nailLines) {
            if (!(line.layer == id)) continue;
            NailLine kept = line;
            kept.nails.clear();
            for (const Nail& n : line.nails) {
                if (blocked(e, id, n.position.x, n.position.y)) ++phase.nailsBlocked;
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
