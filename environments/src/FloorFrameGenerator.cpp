#include "environments/FloorFrameGenerator.h"

#include <sstream>
#include <stdexcept>

#include "core/Random.h"
#include "core/Error.h"

namespace gantryplan {

std::string toString(DemandDraw v) { return v == DemandDraw::PerInstance ? "per-instance" : "per-task"; }
std::string toString(FramePlacement v) { return v == FramePlacement::Centered ? "centered" : "random"; }
std::string toString(StoragePlacement v) {
    switch (v) {
        case StoragePlacement::PerimeterOutsideSpan: return "perimeter-outside-span";
        case StoragePlacement::PerimeterAny: return "perimeter-any";
        case StoragePlacement::SideEdges: return "side-edges";
    }
    return "?";
}

DemandDraw parseDemandDraw(const std::string& text) {
    if (text == "per-instance") return DemandDraw::PerInstance;
    if (text == "per-task") return DemandDraw::PerTask;
    throw InputError("demand draw '" + text + "' is not one of per-instance, per-task");
}
FramePlacement parseFramePlacement(const std::string& text) {
    if (text == "centered") return FramePlacement::Centered;
    if (text == "random") return FramePlacement::Random;
    throw InputError("frame placement '" + text + "' is not one of centered, random");
}
StoragePlacement parseStoragePlacement(const std::string& text) {
    for (auto v : {StoragePlacement::PerimeterOutsideSpan, StoragePlacement::PerimeterAny, StoragePlacement::SideEdges})
        if (toString(v) == text) return v;
    throw InputError("storage placement '" + text +
                                "' is not one of perimeter-outside-span, perimeter-any, side-edges");
}

void FloorFrameRules::validate() const {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw InputError("floor-frame rules: " + what);
    };
    require(crossJoists >= 2, "need at least 2 cross joists");
    require(joistLengthMin > 0 && joistLengthMin <= joistLengthMax, "joist length range must be positive and ordered");
    require(spacingMin > 0 && spacingMin <= spacingMax, "joist spacing range must be positive and ordered");
    require(workspaceWidthMin <= workspaceWidthMax && workspaceDepthMin <= workspaceDepthMax,
            "workspace ranges must be ordered");
    require(spacingMax * (crossJoists - 1) <= workspaceWidthMin + 1e-12,
            "the widest frame must fit the narrowest workspace");
    require(joistLengthMax <= workspaceDepthMin + 1e-12, "the longest joist must fit the shallowest workspace");
    require(demandMin >= 0 && demandMin <= demandMax, "demand range must be non-negative and ordered");
    require(strengthenedFactor >= 1, "strengthened factor must be >= 1");
    require(capacityNails > 0, "capacity must be positive");
}

FloorFrameGenerator::FloorFrameGenerator(FloorFrameRules rules) : rules_(rules) { rules_.validate(); }

std::string FloorFrameGenerator::instanceName(std::uint64_t seed, int index) {
    std::ostringstream os;
    os << "frame-s" << seed << "-" << (index < 10 ? "00" : index < 100 ? "0" : "") << index;
    return os.str();
}

namespace {
// Storage on the boundary, per the placement rule. Draw order is fixed: one uniform for the
// position along the allowed boundary length.
Point3 placeStorage(const FloorFrame& f, StoragePlacement placement, Rng& rng) {
    const double W = f.workspaceWidth, D = f.workspaceDepth;
    const double fx0 = f.frameMin.x, fx1 = f.frameMin.x + f.frameWidth;
    const double fy0 = f.frameMin.y, fy1 = f.frameMin.y + f.joistLength;
    // Boundary pieces as (start point, direction, length).
    struct Piece { double x, y, dx, dy, length; };
    std::vector<Piece> pieces;
    auto add = [&](double x, double y, double dx, double dy, double length) {
        if (length > 1e-12) pieces.push_back({x, y, dx, dy, length});
    };
    switch (placement) {
        case StoragePlacement::PerimeterAny:
            add(0, 0, 1, 0, W); add(0, D, 1, 0, W); add(0, 0, 0, 1, D); add(W, 0, 0, 1, D);
            break;
        case StoragePlacement::SideEdges:
            add(0, 0, 0, 1, D); add(W, 0, 0, 1, D);
            break;
        case StoragePlacement::PerimeterOutsideSpan:
            for (double y : {0.0, D}) { add(0, y, 1, 0, fx0); add(fx1, y, 1, 0, W - fx1); }
            for (double x : {0.0, W}) { add(x, 0, 0, 1, fy0); add(x, fy1, 0, 1, D - fy1); }
            break;
    }
    double total = 0;
    for (const Piece& p : pieces) total += p.length;
    const double u = rng.uniform01();
    if (total <= 1e-12) {  // the frame spans the whole workspace: only the corners face nothing
        const int corner = static_cast<int>(u * 4) % 4;
        return Point3{(corner & 1) ? W : 0.0, (corner & 2) ? D : 0.0, 0.0};
    }
    double s = u * total;
    for (const Piece& p : pieces) {
        if (s <= p.length) return Point3{p.x + p.dx * s, p.y + p.dy * s, 0.0};
        s -= p.length;
    }
    const Piece& last = pieces.back();
    return Point3{last.x + last.dx * last.length, last.y + last.dy * last.length, 0.0};
}
}  // namespace

FloorFrame FloorFrameGenerator::frame(std::uint64_t seed, int index) const {
    if (index < 0) throw InputError("instance index must be >= 0");
    const FloorFrameRules& r = rules_;
    Rng rng(seed, static_cast<std::uint64_t>(index));
    FloorFrame f;
    f.capacityNails = r.capacityNails;
    // Draw order (fixed; changing it changes every instance): joist length, spacings, workspace
    // width and depth, frame position (random placement only), storage, demands.
    f.joistLength = rng.uniformReal(r.joistLengthMin, r.joistLengthMax);
    f.joistX.assign(1, 0.0);
    for (int j = 1; j < r.crossJoists; ++j) f.joistX.push_back(f.joistX.back() + rng.uniformReal(r.spacingMin, r.spacingMax));
    f.frameWidth = f.joistX.back();
    f.workspaceWidth = rng.uniformReal(r.workspaceWidthMin, r.workspaceWidthMax);
    f.workspaceDepth = rng.uniformReal(r.workspaceDepthMin, r.workspaceDepthMax);
    if (r.framePlacement == FramePlacement::Centered) {
        f.frameMin = Point3{(f.workspaceWidth - f.frameWidth) / 2, (f.workspaceDepth - f.joistLength) / 2, 0.0};
    } else {
        f.frameMin.x = rng.uniformReal(0.0, f.workspaceWidth - f.frameWidth);
        f.frameMin.y = rng.uniformReal(0.0, f.workspaceDepth - f.joistLength);
    }
    for (double& x : f.joistX) x += f.frameMin.x;
    f.storage = placeStorage(f, r.storagePlacement, rng);

    const int standard = r.demandDraw == DemandDraw::PerInstance ? rng.uniformInt(r.demandMin, r.demandMax) : 0;
    const int middle = r.crossJoists / 2;
    const bool hasMidSpan = r.crossJoists % 2 == 1;  // an even count has no single mid-span joist
    for (int row = 0; row < 2; ++row)
        for (int j = 0; j < r.crossJoists; ++j) {
            ConnectionTask t;
            t.joist = j;
            t.topHeader = row == 1;
            t.position = Point3{f.joistX[j], f.frameMin.y + (row ? f.joistLength : 0.0), 0.0};
            t.strengthened = j == 0 || j == r.crossJoists - 1 || (hasMidSpan && j == middle);
            const int base = r.demandDraw == DemandDraw::PerInstance ? standard : rng.uniformInt(r.demandMin, r.demandMax);
            t.demandNails = t.strengthened ? base * r.strengthenedFactor : base;
            f.tasks.push_back(t);
        }
    return f;
}

Instance frameToInstance(const FloorFrame& frame, const std::string& name) {
    std::vector<Point3> nodes{frame.storage};
    std::vector<int> demands;
    std::string strengthened;
    for (size_t i = 0; i < frame.tasks.size(); ++i) {
        nodes.push_back(frame.tasks[i].position);
        demands.push_back(frame.tasks[i].demandNails);
        if (frame.tasks[i].strengthened) strengthened += (strengthened.empty() ? "" : ",") + std::to_string(i + 1);
    }
    auto fmt = [](double v) {
        std::ostringstream os;
        os.precision(17);
        os << v;
        return os.str();
    };
    std::map<std::string, std::string> meta{
        {"generator", "paper-4.1-floor-frame"},
        {"workspace_m", fmt(frame.workspaceWidth) + "x" + fmt(frame.workspaceDepth)},
        {"frame_min_m", fmt(frame.frameMin.x) + "," + fmt(frame.frameMin.y)},
        {"frame_size_m", fmt(frame.frameWidth) + "x" + fmt(frame.joistLength)},
        {"strengthened_tasks", strengthened},
    };
    return Instance::fromCoordinates(name, nodes, demands, frame.capacityNails, 2).withMetadata(meta);
}

Instance FloorFrameGenerator::instance(std::uint64_t seed, int index) const {
    Instance inst = frameToInstance(frame(seed, index), instanceName(seed, index));
    auto meta = inst.metadata();
    meta["seed"] = std::to_string(seed);
    meta["index"] = std::to_string(index);
    meta["demand_draw"] = toString(rules_.demandDraw);
    meta["frame_placement"] = toString(rules_.framePlacement);
    meta["storage_placement"] = toString(rules_.storagePlacement);
    return inst.withMetadata(meta);
}

std::vector<Instance> FloorFrameGenerator::batch(std::uint64_t seed, int count) const {
    std::vector<Instance> out;
    out.reserve(count);
    for (int i = 0; i < count; ++i) out.push_back(instance(seed, i));
    return out;
}

}  // namespace gantryplan
