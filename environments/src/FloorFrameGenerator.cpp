#include "gantryplan/environments/FloorFrameGenerator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"

namespace gantryplan {

std::string toString(DemandDraw v) { return v == DemandDraw::PerInstance ? "per-instance" : "per-task"; }
std::string toString(StrongJoists v) {
    switch (v) {
        case StrongJoists::EndsAndMiddle: return "ends-middle";
        case StrongJoists::Ends: return "ends";
        case StrongJoists::None: return "none";
    }
    return "?";
}

DemandDraw parseDemandDraw(const std::string& text) {
    if (text == "per-instance") return DemandDraw::PerInstance;
    if (text == "per-task") return DemandDraw::PerTask;
    throw InputError("demand draw '" + text + "' is not one of per-instance, per-task");
}
StrongJoists parseStrongJoists(const std::string& text) {
    for (auto v : {StrongJoists::EndsAndMiddle, StrongJoists::Ends, StrongJoists::None})
        if (toString(v) == text) return v;
    throw InputError("strong joists (--strong-joists) '" + text + "' is not one of ends-middle, ends, none");
}

WorkspaceRules FloorFrameRules::workspace() const {
    WorkspaceRules w;
    w.sizing = workspaceSizing;
    w.widthMin = workspaceWidthMin, w.widthMax = workspaceWidthMax;
    w.depthMin = workspaceDepthMin, w.depthMax = workspaceDepthMax;
    w.marginMin = workspaceMarginMin, w.marginMax = workspaceMarginMax;
    w.framePlacement = framePlacement;
    w.storagePlacement = storagePlacement;
    return w;
}

bool FloorFrameRules::isPaperFrame() const {
    const FloorFrameRules paper;
    return crossJoists == paper.crossJoists && joistLengthMin == paper.joistLengthMin &&
           joistLengthMax == paper.joistLengthMax && spacingMin == paper.spacingMin && spacingMax == paper.spacingMax &&
           strongJoists == paper.strongJoists && !doubledStrongJoists && blockingRows == 0;
}

void FloorFrameRules::validate() const {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw InputError("floor-frame rules: " + what);
    };
    require(crossJoists >= 2 && crossJoists <= 40, "cross joists (--joists) must be 2..40, got " + std::to_string(crossJoists));
    require(joistLengthMin > 0 && joistLengthMin <= joistLengthMax,
            "joist length range (--joist-length) must be positive and ordered");
    require(spacingMin > 0 && spacingMin <= spacingMax, "joist spacing range (--joist-spacing) must be positive and ordered");
    require(memberThickness > 0 && 3 * memberThickness <= spacingMin,
            "joist spacing (--joist-spacing) must leave room for a doubled ply and blocking: at least 3 member widths");
    workspace().validate(maxFrameWidth(), joistLengthMax, "floor-frame rules");
    require(demandMin >= 0 && demandMin <= demandMax, "demand range must be non-negative and ordered");
    require(strengthenedFactor >= 1, "strengthened factor must be >= 1");
    require(capacityNails > 0, "capacity must be positive");
    require(blockingRows >= 0 && blockingRows <= 6, "blocking rows (--blocking-rows) must be 0..6, got " + std::to_string(blockingRows));
    require(blockingNails >= 1 && plyNails >= 1 && plyNailSpacing > 0, "blocking and ply nailing need at least one nail");
}

FloorFrameGenerator::FloorFrameGenerator(FloorFrameRules rules) : rules_(rules) { rules_.validate(); }

std::string FloorFrameGenerator::instanceName(std::uint64_t seed, int index) {
    std::ostringstream os;
    os << "frame-s" << seed << "-" << (index < 10 ? "00" : index < 100 ? "0" : "") << index;
    return os.str();
}

Frame FloorFrameGenerator::panel(Rng& rng) const {
    const FloorFrameRules& r = rules_;
    const double b = r.memberThickness;
    // Draw order (fixed; changing it changes every instance): joist length, spacings.
    const double length = rng.uniformReal(r.joistLengthMin, r.joistLengthMax);
    std::vector<double> joistX(1, 0.0);
    for (int j = 1; j < r.crossJoists; ++j) joistX.push_back(joistX.back() + rng.uniformReal(r.spacingMin, r.spacingMax));

    Frame f;
    f.kind = FrameKind::Floor;
    f.generator = r.isPaperFrame() ? "paper-4.1-floor-frame" : "floor-frame";
    f.capacityNails = r.capacityNails;
    f.frames.push_back(FrameBox{FrameKind::Floor, Point3{0.0, 0.0, 0.0}, joistX.back(), length});
    f.members.push_back({MemberKind::HeaderJoist, Point3{0.0, 0.0, 0.0}, Point3{joistX.back(), 0.0, 0.0}});
    f.members.push_back({MemberKind::HeaderJoist, Point3{0.0, length, 0.0}, Point3{joistX.back(), length, 0.0}});

    const int last = r.crossJoists - 1, middle = r.crossJoists / 2;
    const bool hasMidSpan = r.crossJoists % 2 == 1;  // an even count has no single mid-span joist
    auto strong = [&](int j) {
        switch (r.strongJoists) {
            case StrongJoists::EndsAndMiddle: return j == 0 || j == last || (hasMidSpan && j == middle);
            case StrongJoists::Ends: return j == 0 || j == last;
            case StrongJoists::None: return false;
        }
        return false;
    };
    // Plies of every joist, left to right; a doubled joist's second ply lies inside the frame.
    std::vector<std::vector<int>> plies(r.crossJoists);
    for (int j = 0; j < r.crossJoists; ++j) {
        std::vector<double> xs{joistX[j]};
        if (strong(j) && r.doubledStrongJoists) {
            if (j == last) xs.insert(xs.begin(), joistX[j] - b);
            else xs.push_back(joistX[j] + b);
        }
        for (double x : xs) {
            plies[j].push_back(static_cast<int>(f.members.size()));
            f.members.push_back({MemberKind::Joist, Point3{x, 0.0, 0.0}, Point3{x, length, 0.0}});
        }
    }
    auto plyX = [&](int member) { return f.members[member].start.x; };

    // Both ends of every joist ply: the bottom header left to right, then the top header.
    for (int row = 0; row < 2; ++row)
        for (int j = 0; j < r.crossJoists; ++j)
            for (int ply : plies[j]) {
                FrameConnection t;
                t.type = strong(j) ? ConnectionType::StrongJoistToHeader : ConnectionType::JoistToHeader;
                t.position = Point3{plyX(ply), row ? length : 0.0, 0.0};
                t.members = {row, ply};
                f.tasks.push_back(t);
            }
    // Blocking rows at equal intervals along the span; neighbouring bays are staggered by one
    // member thickness so each block can be end-nailed through its joist.
    std::vector<std::vector<double>> bayCrossings(r.crossJoists - 1);
    for (int row = 0; row < r.blockingRows; ++row)
        for (int j = 0; j + 1 < r.crossJoists; ++j) {
            const double y = length * (row + 1) / (r.blockingRows + 1) + (j % 2 ? 0.5 : -0.5) * b;
            const int left = plies[j].back(), right = plies[j + 1].front();
            const int block = static_cast<int>(f.members.size());
            f.members.push_back({MemberKind::Blocking, Point3{plyX(left), y, 0.0}, Point3{plyX(right), y, 0.0}});
            for (int joist : {left, right}) {
                FrameConnection t;
                t.type = ConnectionType::BlockingToJoist;
                t.position = Point3{plyX(joist), y, 0.0};
                t.members = {joist, block};
                t.demandNails = r.blockingNails;
                f.tasks.push_back(t);
            }
            bayCrossings[j].push_back(y);
        }
    // Plies of a doubled joist face-nailed together in every stretch between the header joists and
    // blocking rows (clear of the blocks' end nails), at equal intervals no longer than the spacing.
    std::vector<double> plyPoints;
    for (int stretch = 0; stretch <= r.blockingRows; ++stretch) {
        const double from = length * stretch / (r.blockingRows + 1), to = length * (stretch + 1) / (r.blockingRows + 1);
        const int points = std::max(1, static_cast<int>(std::ceil((to - from) / r.plyNailSpacing - 1e-9)) - 1);
        for (int k = 1; k <= points; ++k) plyPoints.push_back(from + (to - from) * k / (points + 1));
    }
    for (int j = 0; j < r.crossJoists; ++j) {
        if (plies[j].size() < 2) continue;
        for (double y : plyPoints) {
            FrameConnection t;
            t.type = ConnectionType::JoistPlies;
            t.position = Point3{plyX(plies[j][1]), y, 0.0};  // through the right ply into the left
            t.members = {plies[j][1], plies[j][0]};
            t.demandNails = r.plyNails;
            f.tasks.push_back(t);
        }
    }
    for (int j = 0; j + 1 < r.crossJoists; ++j)
        f.bays.push_back(FrameBay{plyX(plies[j].back()), plyX(plies[j + 1].front()), 0.0, length, bayCrossings[j]});
    return f;
}

void FloorFrameGenerator::drawDemands(Frame& f, Rng& rng) const {
    const FloorFrameRules& r = rules_;
    const int standard = r.demandDraw == DemandDraw::PerInstance ? rng.uniformInt(r.demandMin, r.demandMax) : 0;
    for (FrameConnection& t : f.tasks) {
        if (t.type != ConnectionType::JoistToHeader && !t.strengthened()) continue;  // fixed counts
        const int base = r.demandDraw == DemandDraw::PerInstance ? standard : rng.uniformInt(r.demandMin, r.demandMax);
        t.demandNails = t.strengthened() ? base * r.strengthenedFactor : base;
    }
}

Frame FloorFrameGenerator::frame(std::uint64_t seed, int index) const {
    if (index < 0) throw InputError("instance index must be >= 0");
    Rng rng(seed, static_cast<std::uint64_t>(index));
    // Draw order (fixed; changing it changes every instance): joist length, spacings, workspace
    // width and depth, frame position (random placement only), storage, demands.
    Frame f = panel(rng);
    const WorkspaceRules workspace = rules_.workspace();
    placeOnTable(f, workspace, workspace.resolved(rules_.maxFrameWidth(), rules_.joistLengthMax), rng);
    drawDemands(f, rng);
    return f;
}

Instance FloorFrameGenerator::instance(std::uint64_t seed, int index) const {
    std::map<std::string, std::string> entries{{"demand_draw", toString(rules_.demandDraw)}};
    if (!rules_.isPaperFrame()) {
        std::ostringstream size;
        size << "joists=" << rules_.crossJoists << " spacing=" << rules_.spacingMin << "-" << rules_.spacingMax
             << " length=" << rules_.joistLengthMin << "-" << rules_.joistLengthMax
             << " strong=" << toString(rules_.strongJoists) << (rules_.doubledStrongJoists ? " doubled" : "")
             << " blocking_rows=" << rules_.blockingRows;
        entries["floor_rules"] = size.str();
    }
    return generatedFrameInstance(frame(seed, index), instanceName(seed, index), seed, index, rules_.workspace(), std::move(entries));
}

std::vector<Instance> FloorFrameGenerator::batch(std::uint64_t seed, int count) const {
    std::vector<Instance> out;
    out.reserve(count);
    for (int i = 0; i < count; ++i) out.push_back(instance(seed, i));
    return out;
}

}  // namespace gantryplan
