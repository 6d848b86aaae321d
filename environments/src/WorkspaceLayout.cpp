#include "gantryplan/environments/WorkspaceLayout.h"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gantryplan/core/Error.h"

namespace gantryplan {

std::string toString(FramePlacement v) { return v == FramePlacement::Centered ? "centered" : "random"; }
std::string toString(StoragePlacement v) {
    switch (v) {
        case StoragePlacement::PerimeterOutsideSpan: return "perimeter-outside-span";
        case StoragePlacement::PerimeterAny: return "perimeter-any";
        case StoragePlacement::SideEdges: return "side-edges";
    }
    return "?";
}
std::string toString(WorkspaceSizing v) {
    switch (v) {
        case WorkspaceSizing::Auto: return "auto";
        case WorkspaceSizing::Ranges: return "ranges";
        case WorkspaceSizing::Margin: return "margin";
    }
    return "?";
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
WorkspaceSizing parseWorkspaceSizing(const std::string& text) {
    for (auto v : {WorkspaceSizing::Auto, WorkspaceSizing::Ranges, WorkspaceSizing::Margin})
        if (toString(v) == text) return v;
    throw InputError("workspace sizing (--workspace) '" + text + "' is not one of auto, ranges, margin");
}

WorkspaceSizing WorkspaceRules::resolved(double maxWidth, double maxDepth) const {
    if (sizing != WorkspaceSizing::Auto) return sizing;
    const bool fits = maxWidth <= widthMin + 1e-12 && maxDepth <= depthMin + 1e-12;
    return fits ? WorkspaceSizing::Ranges : WorkspaceSizing::Margin;
}

void WorkspaceRules::validate(double maxWidth, double maxDepth, const std::string& what) const {
    auto require = [&](bool ok, const std::string& message) {
        if (!ok) throw InputError(what + ": " + message);
    };
    require(widthMin > 0 && depthMin > 0 && widthMin <= widthMax && depthMin <= depthMax,
            "workspace ranges must be positive and ordered");
    require(marginMin >= 0 && marginMin <= marginMax, "workspace margin (--workspace-margin) must be non-negative and ordered");
    if (resolved(maxWidth, maxDepth) == WorkspaceSizing::Ranges) {
        require(maxWidth <= widthMin + 1e-12, "the widest frame must fit the narrowest workspace (--workspace ranges)");
        require(maxDepth <= depthMin + 1e-12, "the deepest frame must fit the shallowest workspace (--workspace ranges)");
    }
}

namespace {
// [0, length] without the union of `spans`, in increasing order.
std::vector<std::pair<double, double>> uncovered(double length, std::vector<std::pair<double, double>> spans) {
    std::sort(spans.begin(), spans.end());
    std::vector<std::pair<double, double>> free;
    double from = 0.0;
    for (const auto& [a, b] : spans) {
        if (a > from) free.push_back({from, a});
        from = std::max(from, b);
    }
    free.push_back({from, length});
    return free;
}

// Storage on the boundary, per the placement rule: one uniform draw for the position along the
// allowed boundary length.
Point3 placeStorage(const Frame& f, StoragePlacement placement, Rng& rng) {
    const double W = f.workspaceWidth, D = f.workspaceDepth;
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
        case StoragePlacement::PerimeterOutsideSpan: {
            // "Outside the range of the frame": on the bottom and top edges x outside every frame's
            // x-span, on the left and right edges y outside every y-span (gaps between frames count).
            std::vector<std::pair<double, double>> xSpans, ySpans;
            for (const FrameBox& b : f.frames) xSpans.push_back({b.min.x, b.maxX()}), ySpans.push_back({b.min.y, b.maxY()});
            const auto alongX = uncovered(W, xSpans), alongY = uncovered(D, ySpans);
            for (double y : {0.0, D})
                for (const auto& [a, b] : alongX) add(a, y, 1, 0, b - a);
            for (double x : {0.0, W})
                for (const auto& [a, b] : alongY) add(x, a, 0, 1, b - a);
            break;
        }
    }
    double total = 0;
    for (const Piece& p : pieces) total += p.length;
    const double u = rng.uniform01();
    if (total <= 1e-12) {  // the frames span the whole workspace: only the corners face nothing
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

void placeOnTable(Frame& frame, const WorkspaceRules& rules, WorkspaceSizing sizing, Rng& rng) {
    const FrameBox box = frame.bounds();
    if (sizing == WorkspaceSizing::Margin) {
        frame.workspaceWidth = box.width + rng.uniformReal(2 * rules.marginMin, 2 * rules.marginMax);
        frame.workspaceDepth = box.depth + rng.uniformReal(2 * rules.marginMin, 2 * rules.marginMax);
    } else {
        frame.workspaceWidth = rng.uniformReal(rules.widthMin, rules.widthMax);
        frame.workspaceDepth = rng.uniformReal(rules.depthMin, rules.depthMax);
    }
    double x, y;
    if (rules.framePlacement == FramePlacement::Centered) {
        x = (frame.workspaceWidth - box.width) / 2;
        y = (frame.workspaceDepth - box.depth) / 2;
    } else {
        x = rng.uniformReal(0.0, frame.workspaceWidth - box.width);
        y = rng.uniformReal(0.0, frame.workspaceDepth - box.depth);
    }
    frame.translate(x - box.min.x, y - box.min.y);
    frame.storage = placeStorage(frame, rules.storagePlacement, rng);
}

}  // namespace gantryplan
