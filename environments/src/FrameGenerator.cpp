#include "gantryplan/environments/FrameGenerator.h"

#include <utility>

namespace gantryplan {

void FrameRules::validate() const {
    switch (kind) {
        case FrameKind::Floor: floor.validate(); break;
        case FrameKind::Wall: wall.validate(); break;
        case FrameKind::Multi: MultiFrameLayout(multi, floor, wall); break;  // validates the layout's reach too
    }
}

FrameGenerator::FrameGenerator(FrameRules rules) : rules_(std::move(rules)) { rules_.validate(); }

Frame FrameGenerator::frame(std::uint64_t seed, int index) const {
    switch (rules_.kind) {
        case FrameKind::Wall: return WallFrameGenerator(rules_.wall).frame(seed, index);
        case FrameKind::Multi: return MultiFrameLayout(rules_.multi, rules_.floor, rules_.wall).frame(seed, index);
        case FrameKind::Floor: break;
    }
    return FloorFrameGenerator(rules_.floor).frame(seed, index);
}

Instance FrameGenerator::instance(std::uint64_t seed, int index) const {
    switch (rules_.kind) {
        case FrameKind::Wall: return WallFrameGenerator(rules_.wall).instance(seed, index);
        case FrameKind::Multi: return MultiFrameLayout(rules_.multi, rules_.floor, rules_.wall).instance(seed, index);
        case FrameKind::Floor: break;
    }
    return FloorFrameGenerator(rules_.floor).instance(seed, index);
}

std::vector<Instance> FrameGenerator::batch(std::uint64_t seed, int count) const {
    std::vector<Instance> out;
    out.reserve(count);
    for (int i = 0; i < count; ++i) out.push_back(instance(seed, i));
    return out;
}

std::string FrameGenerator::instanceName(std::uint64_t seed, int index) const {
    switch (rules_.kind) {
        case FrameKind::Wall: return WallFrameGenerator::instanceName(seed, index);
        case FrameKind::Multi: return MultiFrameLayout::instanceName(seed, index);
        case FrameKind::Floor: break;
    }
    return FloorFrameGenerator::instanceName(seed, index);
}

}  // namespace gantryplan
