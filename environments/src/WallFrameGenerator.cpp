#include "gantryplan/environments/WallFrameGenerator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

int WallNailing::nails(ConnectionType type) const {
    switch (type) {
        case ConnectionType::StudToPlate: return studToPlate;
        case ConnectionType::KingToHeader: return kingToHeader;
        case ConnectionType::JackToKing: return jackToKing;
        case ConnectionType::CrippleToHeader: return crippleToHeader;
        case ConnectionType::CrippleToSill: return crippleToSill;
        case ConnectionType::SillToJack: return sillToJack;
        case ConnectionType::NogginToStud: return nogginToStud;
        case ConnectionType::CapToTopPlate: return capToTopPlate;
        default: return 0;
    }
}

namespace {
// The clear distance between the king studs of neighbouring openings (and from the panel's ends)
// that guarantees `studs` common studs on layout between them, each a member's width clear of
// the kings.
double gapForStuds(int studs, double spacing, double thickness) { return studs * spacing + 3 * thickness + 1e-6; }
}  // namespace

double WallFrameRules::shortestLengthForOpenings() const {
    if (openings == 0) return 3 * memberThickness;
    const double widest = std::max(doorShare > 0 ? doorWidthMax : 0.0, doorShare < 1 ? windowWidthMax : 0.0);
    return openings * (widest + 4 * memberThickness) +
           (openings + 1) * gapForStuds(minStudsBetweenOpenings, studSpacing, memberThickness);
}

void WallFrameRules::validate() const {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw InputError("wall rules: " + what);
    };
    auto num = [](double v) {
        std::ostringstream os;
        os << v;
        return os.str();
    };
    const double b = memberThickness;
    require(b > 0 && b <= 0.1, "member thickness must be in (0, 0.1] m");
    require(lengthMin > 0 && lengthMin <= lengthMax && lengthMax <= 20,
            "wall length (--wall-length) must be positive, ordered and at most 20 m");
    require(heightMin >= 1.0 && heightMin <= heightMax && heightMax <= 4.0, "wall height (--wall-height) must be ordered within 1..4 m");
    require(studSpacing >= 0.2 && studSpacing <= 1.2 && studSpacing >= 3 * b,
            "stud spacing (--stud-spacing) must be 0.2..1.2 m, got " + num(studSpacing));
    require(openings >= 0 && openings <= 12, "openings (--openings) must be 0..12, got " + std::to_string(openings));
    require(doorShare >= 0 && doorShare <= 1, "door share (--door-share) must be in 0..1, got " + num(doorShare));
    require(windowWidthMin >= 0.3 && windowWidthMin <= windowWidthMax, "window width range must be ordered and at least 0.3 m");
    require(doorWidthMin >= 0.3 && doorWidthMin <= doorWidthMax, "door width range must be ordered and at least 0.3 m");
    require(minStudsBetweenOpenings >= 0, "studs between openings must be >= 0");
    require(lengthMin >= shortestLengthForOpenings(),
            std::to_string(openings) + " openings with " + std::to_string(minStudsBetweenOpenings) +
                " studs between them need a wall of at least " + num(std::ceil(shortestLengthForOpenings() * 100) / 100) +
                " m (--wall-length, --openings)");
    if (openings > 0) {
        const double underTop = heightMin - (doubledTopPlate ? 2 : 1) * b;
        const double widest = std::max(windowWidthMax, doorWidthMax);
        const double depth = widest > deepHeaderSpan ? deepHeaderDepth : headerDepth;
        const double lowestHead = std::min(headHeight, underTop - depth);
        require(headerDepth > 0 && headerDepth <= deepHeaderDepth && minCrippleLength > 0, "header depths must be ordered");
        require(sillHeightMin <= sillHeightMax && sillHeightMin - 2 * b >= minCrippleLength,
                "sill heights must be ordered and leave room for cripples under the sill");
        require(doorShare == 0 || lowestHead >= 1.8, "doors need 1.8 m under the header: raise --wall-height");
        require(doorShare == 1 || lowestHead - sillHeightMax >= 0.3, "windows need 0.3 m between sill and header: raise --wall-height");
    }
    require(nogginRows >= 0 && nogginRows <= 4, "noggin rows (--noggin-rows) must be 0..4, got " + std::to_string(nogginRows));
    require(capNailSpacing > 0, "cap-plate nail spacing must be positive");
    for (ConnectionType t : {ConnectionType::StudToPlate, ConnectionType::KingToHeader, ConnectionType::JackToKing,
                             ConnectionType::CrippleToHeader, ConnectionType::CrippleToSill, ConnectionType::SillToJack,
                             ConnectionType::NogginToStud, ConnectionType::CapToTopPlate})
        require(nails.nails(t) >= 1, "every connection type needs at least one nail (" + toString(t) + ")");
    require(capacityNails > 0, "capacity must be positive");
    workspace.validate(lengthMax, heightMax, "wall rules");
}

WallFrameGenerator::WallFrameGenerator(WallFrameRules rules) : rules_(rules) { rules_.validate(); }

std::string WallFrameGenerator::instanceName(std::uint64_t seed, int index) {
    std::ostringstream os;
    os << "wall-s" << seed << "-" << (index < 10 ? "00" : index < 100 ? "0" : "") << index;
    return os.str();
}

Frame WallFrameGenerator::panel(Rng& rng) const {
    const WallFrameRules& r = rules_;
    const double b = r.memberThickness, s = r.studSpacing;
    // Draw order (fixed): length, height, per opening (door or window, width, sill height), the
    // share of the free length before each opening.
    const double length = rng.uniformReal(r.lengthMin, r.lengthMax);
    const double height = rng.uniformReal(r.heightMin, r.heightMax);
    struct Opening {
        bool door = false;
        double width = 0, sillTop = 0, x0 = 0, x1 = 0;  // rough opening [x0, x1]
    };
    std::vector<Opening> openings(r.openings);
    for (Opening& o : openings) {
        o.door = rng.bernoulli(r.doorShare);
        o.width = o.door ? rng.uniformReal(r.doorWidthMin, r.doorWidthMax) : rng.uniformReal(r.windowWidthMin, r.windowWidthMax);
        o.sillTop = rng.uniformReal(r.sillHeightMin, r.sillHeightMax);
    }
    // Openings left to right, each with its kings and jacks (4 member widths), a gap holding the
    // minimum stud count before each and after the last; the rest of the length is shared out by
    // sorted uniform cuts, so every arrangement that fits is possible.
    const double minGap = gapForStuds(r.minStudsBetweenOpenings, s, b);
    double used = (openings.size() + 1) * minGap;
    for (const Opening& o : openings) used += o.width + 4 * b;
    const double slack = std::max(0.0, length - used);
    std::vector<double> cuts(openings.size());
    for (double& c : cuts) c = rng.uniform01();
    std::sort(cuts.begin(), cuts.end());
    double cursor = 0, previousCut = 0;
    for (size_t k = 0; k < openings.size(); ++k) {
        cursor += minGap + slack * (cuts[k] - previousCut);
        previousCut = cuts[k];
        openings[k].x0 = cursor + 2 * b;
        openings[k].x1 = openings[k].x0 + openings[k].width;
        cursor += openings[k].width + 4 * b;
    }

    Frame f;
    f.kind = FrameKind::Wall;
    f.generator = "wall-panel";
    f.capacityNails = r.capacityNails;
    f.frames.push_back(FrameBox{FrameKind::Wall, Point3{0.0, 0.0, 0.0}, length, height});
    // Centre lines: members end on the centre lines of the members they meet.
    const double yBottom = 0.5 * b, yTop = height - (r.doubledTopPlate ? 1.5 : 0.5) * b, yCap = height - 0.5 * b;
    const double underTop = yTop - 0.5 * b;
    auto addMember = [&](MemberKind kind, double x0, double y0, double x1, double y1) {
        f.members.push_back({kind, Point3{x0, y0, 0.0}, Point3{x1, y1, 0.0}});
        return static_cast<int>(f.members.size()) - 1;
    };
    auto connect = [&](ConnectionType type, double x, double y, int through, int other) {
        FrameConnection t;
        t.type = type;
        t.position = Point3{x, y, 0.0};
        t.members = {through, other};
        t.demandNails = r.nails.nails(type);
        f.tasks.push_back(t);
    };
    const int bottomPlate = addMember(MemberKind::BottomPlate, 0.0, yBottom, length, yBottom);
    const int topPlate = addMember(MemberKind::TopPlate, 0.0, yTop, length, yTop);

    // Full-height studs: the two end studs flush with the panel's ends, common studs on layout
    // (multiples of the spacing from the left end) where they clear the end stud and every
    // opening's kings by a member width, and the king studs.
    struct Upright { double x; MemberKind kind; int member = -1; };
    std::vector<Upright> uprights{{0.5 * b, MemberKind::Stud}, {length - 0.5 * b, MemberKind::Stud}};
    for (int k = 1; k * s <= length - 2.5 * b; ++k) {
        const double x = k * s;
        bool clear = true;
        for (const Opening& o : openings) clear &= x + 0.5 * b <= o.x0 - 3 * b || x - 0.5 * b >= o.x1 + 3 * b;
        if (clear) uprights.push_back({x, MemberKind::Stud});
    }
    for (const Opening& o : openings) {
        uprights.push_back({o.x0 - 1.5 * b, MemberKind::KingStud});
        uprights.push_back({o.x1 + 1.5 * b, MemberKind::KingStud});
    }
    std::sort(uprights.begin(), uprights.end(), [](const Upright& a, const Upright& c) { return a.x < c.x; });
    for (Upright& u : uprights) {
        u.member = addMember(u.kind, u.x, yBottom, u.x, yTop);
        connect(ConnectionType::StudToPlate, u.x, yBottom, bottomPlate, u.member);
        connect(ConnectionType::StudToPlate, u.x, yTop, topPlate, u.member);
    }
    auto uprightAt = [&](double x) {
        for (const Upright& u : uprights)
            if (std::fabs(u.x - x) < 1e-9) return u.member;
        return -1;
    };

    std::vector<FrameBay> bays;
    for (size_t i = 0; i + 1 < uprights.size(); ++i)
        bays.push_back(FrameBay{uprights[i].x, uprights[i + 1].x, yBottom, yTop, {}});
    auto bayAround = [&](double x) -> FrameBay* {
        for (FrameBay& bay : bays)
            if (bay.x0 < x && x < bay.x1) return &bay;
        return nullptr;
    };

    for (const Opening& o : openings) {
        const int kingLeft = uprightAt(o.x0 - 1.5 * b), kingRight = uprightAt(o.x1 + 1.5 * b);
        const double depth = o.width > r.deepHeaderSpan ? r.deepHeaderDepth : r.headerDepth;
        // The header's underside at head height; a gap above it too short for cripples is packed
        // out, the header then sits under the top plate.
        double head = std::min(r.headHeight, underTop - depth);
        const bool packed = underTop - (head + depth) < r.minCrippleLength;
        if (packed) head = underTop - depth;
        const double yHeader = head + 0.5 * depth;
        const int header = addMember(MemberKind::Header, o.x0 - 1.5 * b, yHeader, o.x1 + 1.5 * b, yHeader);
        connect(ConnectionType::KingToHeader, o.x0 - 1.5 * b, yHeader, kingLeft, header);
        connect(ConnectionType::KingToHeader, o.x1 + 1.5 * b, yHeader, kingRight, header);
        int jacks[2];
        int side = 0;
        for (const auto& [x, king] : {std::pair{o.x0 - 0.5 * b, kingLeft}, std::pair{o.x1 + 0.5 * b, kingRight}}) {
            const int jack = jacks[side++] = addMember(MemberKind::JackStud, x, yBottom, x, yHeader);
            connect(ConnectionType::StudToPlate, x, yBottom, bottomPlate, jack);
            connect(ConnectionType::JackToKing, x, 0.5 * (yBottom + head), jack, king);
        }
        // Cripples continue the stud layout inside the rough opening.
        std::vector<double> layout;
        for (int k = static_cast<int>(std::ceil((o.x0 + 0.5 * b) / s - 1e-9)); k * s <= o.x1 - 0.5 * b + 1e-9; ++k)
            layout.push_back(k * s);
        FrameBay* bay = bayAround(0.5 * (o.x0 + o.x1));
        if (bay) bay->crossings.push_back(yHeader);
        if (!packed)
            for (double x : layout) {
                const int cripple = addMember(MemberKind::Cripple, x, yHeader, x, yTop);
                connect(ConnectionType::CrippleToHeader, x, yHeader, header, cripple);
                connect(ConnectionType::StudToPlate, x, yTop, topPlate, cripple);
            }
        if (o.door) continue;  // the bottom plate runs through the doorway; it is cut on site
        const double ySill = o.sillTop - 0.5 * b;
        const int sill = addMember(MemberKind::Sill, o.x0 - 0.5 * b, ySill, o.x1 + 0.5 * b, ySill);
        connect(ConnectionType::SillToJack, o.x0 - 0.5 * b, ySill, jacks[0], sill);
        connect(ConnectionType::SillToJack, o.x1 + 0.5 * b, ySill, jacks[1], sill);
        if (bay) bay->crossings.push_back(ySill);
        for (double x : layout) {
            const int cripple = addMember(MemberKind::Cripple, x, yBottom, x, ySill);
            connect(ConnectionType::StudToPlate, x, yBottom, bottomPlate, cripple);
            connect(ConnectionType::CrippleToSill, x, ySill, sill, cripple);
        }
    }

    // Noggin rows at equal intervals up the studs, in every bay that no opening interrupts and that
    // is wide enough for a piece; neighbouring bays staggered by a member width for end nailing.
    for (int row = 0; row < r.nogginRows; ++row)
        for (size_t i = 0; i + 1 < uprights.size(); ++i) {
            const Upright &a = uprights[i], &c = uprights[i + 1];
            bool spansOpening = false;
            for (const Opening& o : openings) spansOpening |= a.x < o.x0 && c.x > o.x1;
            if (spansOpening || c.x - a.x < 2 * b + 0.1) continue;
            const double y = yBottom + (yTop - yBottom) * (row + 1) / (r.nogginRows + 1) + (i % 2 ? 0.5 : -0.5) * b;
            const int noggin = addMember(MemberKind::Noggin, a.x, y, c.x, y);
            connect(ConnectionType::NogginToStud, a.x, y, a.member, noggin);
            connect(ConnectionType::NogginToStud, c.x, y, c.member, noggin);
            bays[i].crossings.push_back(y);
        }

    if (r.doubledTopPlate) {
        const int cap = addMember(MemberKind::CapPlate, 0.0, yCap, length, yCap);
        const int points = std::max(1, static_cast<int>(std::ceil(length / r.capNailSpacing - 1e-9)));
        for (int k = 0; k < points; ++k) connect(ConnectionType::CapToTopPlate, (k + 0.5) * length / points, yCap, cap, topPlate);
    }
    f.bays = bays;
    return f;
}

Frame WallFrameGenerator::frame(std::uint64_t seed, int index) const {
    if (index < 0) throw InputError("instance index must be >= 0");
    Rng rng(seed, static_cast<std::uint64_t>(index));
    // Draw order: the panel's draws, then workspace, frame position (random placement), storage.
    Frame f = panel(rng);
    placeOnTable(f, rules_.workspace, rules_.workspace.resolved(rules_.lengthMax, rules_.heightMax), rng);
    return f;
}

Instance WallFrameGenerator::instance(std::uint64_t seed, int index) const {
    std::ostringstream size;
    size << "length=" << rules_.lengthMin << "-" << rules_.lengthMax << " height=" << rules_.heightMin << "-"
         << rules_.heightMax << " stud_spacing=" << rules_.studSpacing << " openings=" << rules_.openings
         << " door_share=" << rules_.doorShare << " noggin_rows=" << rules_.nogginRows
         << (rules_.doubledTopPlate ? " doubled_top_plate" : "");
    return generatedFrameInstance(frame(seed, index), instanceName(seed, index), seed, index, rules_.workspace,
                                  {{"wall_rules", size.str()}});
}

}  // namespace gantryplan
