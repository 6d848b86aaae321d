#include "gantryplan/environments/MultiFrameLayout.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

std::string toString(MultiFrameKinds v) {
    switch (v) {
        case MultiFrameKinds::Mixed: return "mixed";
        case MultiFrameKinds::Floor: return "floor";
        case MultiFrameKinds::Wall: return "wall";
    }
    return "?";
}

MultiFrameKinds parseMultiFrameKinds(const std::string& text) {
    for (auto v : {MultiFrameKinds::Mixed, MultiFrameKinds::Floor, MultiFrameKinds::Wall})
        if (toString(v) == text) return v;
    throw InputError("multi-frame kinds (--multi-kinds) '" + text + "' is not one of mixed, floor, wall");
}

void MultiFrameRules::validate(const FloorFrameRules& floor, const WallFrameRules& wall) const {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw InputError("multi-frame rules: " + what);
    };
    require(framesMin >= 2 && framesMin <= framesMax && framesMax <= 4,
            "frames per table (--frames) must be 2..4, got " + std::to_string(framesMin) +
                (framesMin == framesMax ? "" : ".." + std::to_string(framesMax)));
    require(columns >= 1 && columns <= 4, "columns must be 1..4");
    require(gapMin > 0 && gapMin <= gapMax, "gaps between frames (--frame-gap) must be positive and ordered");
    require(capacityNails > 0, "capacity must be positive");
    floor.validate();
    wall.validate();
}

MultiFrameLayout::MultiFrameLayout(MultiFrameRules rules, FloorFrameRules floor, WallFrameRules wall)
    : rules_(rules), floor_(floor), wall_(wall) {
    rules_.validate(floor, wall);
    const auto [width, depth] = largestLayout();
    rules_.workspace.validate(width, depth, "multi-frame rules");
}

std::string MultiFrameLayout::instanceName(std::uint64_t seed, int index) {
    std::ostringstream os;
    os << "multi-s" << seed << "-" << (index < 10 ? "00" : index < 100 ? "0" : "") << index;
    return os.str();
}

std::pair<double, double> MultiFrameLayout::largestLayout() const {
    const bool floors = rules_.kinds != MultiFrameKinds::Wall, walls = rules_.kinds != MultiFrameKinds::Floor;
    const double width = std::max(floors ? floor_.rules().maxFrameWidth() : 0.0, walls ? wall_.rules().lengthMax : 0.0);
    const double depth = std::max(floors ? floor_.rules().joistLengthMax : 0.0, walls ? wall_.rules().heightMax : 0.0);
    const int columns = std::min(rules_.columns, rules_.framesMax);
    const int rows = (rules_.framesMax + rules_.columns - 1) / rules_.columns;
    return {columns * width + (columns - 1) * rules_.gapMax, rows * depth + (rows - 1) * rules_.gapMax};
}

Frame MultiFrameLayout::frame(std::uint64_t seed, int index) const {
    if (index < 0) throw InputError("instance index must be >= 0");
    Rng rng(seed, static_cast<std::uint64_t>(index));
    // Draw order (layout stream): frame count, each frame's kind (mixed only), the gaps, then
    // workspace, position and storage. Frame k draws from its own stream, so the frames of a
    // table do not shift when one of them changes.
    const int count = rng.uniformInt(rules_.framesMin, rules_.framesMax);
    Frame table;
    table.kind = FrameKind::Multi;
    table.generator = "multi-frame";
    table.capacityNails = rules_.capacityNails;
    double rowY = 0, x = 0, rowDepth = 0;
    for (int k = 0; k < count; ++k) {
        const bool wall = rules_.kinds == MultiFrameKinds::Wall || (rules_.kinds == MultiFrameKinds::Mixed && rng.bernoulli(0.5));
        Rng own(seed ^ 0x6D756C74696672ULL, static_cast<std::uint64_t>(index) * 8 + static_cast<std::uint64_t>(k));
        Frame one;
        if (wall) {
            one = wall_.panel(own);
        } else {
            one = floor_.panel(own);
            floor_.drawDemands(one, own);
        }
        // Rows of `columns` frames, bottom-aligned, left to right.
        if (k % rules_.columns == 0 && k > 0) {
            rowY += rowDepth + rng.uniformReal(rules_.gapMin, rules_.gapMax);
            x = 0, rowDepth = 0;
        } else if (k > 0) {
            x += rng.uniformReal(rules_.gapMin, rules_.gapMax);
        }
        const FrameBox box = one.bounds();
        one.translate(x - box.min.x, rowY - box.min.y);
        x += box.width;
        rowDepth = std::max(rowDepth, box.depth);
        table.append(one);
    }
    const auto [width, depth] = largestLayout();
    placeOnTable(table, rules_.workspace, rules_.workspace.resolved(width, depth), rng);
    return table;
}

Instance MultiFrameLayout::instance(std::uint64_t seed, int index) const {
    const Frame f = frame(seed, index);
    std::ostringstream size;
    size << "frames=" << f.frames.size() << " kinds=" << toString(rules_.kinds) << " columns=" << rules_.columns
         << " gap=" << rules_.gapMin << "-" << rules_.gapMax;
    return generatedFrameInstance(f, instanceName(seed, index), seed, index, rules_.workspace, {{"multi_rules", size.str()}});
}

}  // namespace gantryplan
