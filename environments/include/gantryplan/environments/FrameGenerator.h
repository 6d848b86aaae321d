#pragma once
// One entry point for every frame kind: the rules of the floor, wall and multi-frame generators
// and the kind to draw, and the generator that dispatches to them (docs/generator.md).
#include <cstdint>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/Frame.h"
#include "gantryplan/environments/MultiFrameLayout.h"
#include "gantryplan/environments/WallFrameGenerator.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

struct FrameRules {
    FrameKind kind = FrameKind::Floor;
    FloorFrameRules floor;  // also the floor frames of a multi-frame table
    WallFrameRules wall;    // also its wall frames
    MultiFrameRules multi;

    FrameRules() = default;
    // The floor frame of these rules (the paper's by default): code written for the paper frame,
    // e.g. `workcellRules.frame = floorRules`, keeps working.
    FrameRules(const FloorFrameRules& floorRules) : floor(floorRules) {}  // NOLINT(google-explicit-constructor)

    void validate() const;  // throws InputError naming the bad rule
};

class FrameGenerator {
public:
    explicit FrameGenerator(FrameRules rules = {});

    Frame frame(std::uint64_t seed, int index) const;
    Instance instance(std::uint64_t seed, int index) const;
    std::vector<Instance> batch(std::uint64_t seed, int count) const;
    // frame-s<seed>-<index> (floor, as the paper's), wall-s..., multi-s...
    std::string instanceName(std::uint64_t seed, int index) const;

    const FrameRules& rules() const { return rules_; }

private:
    FrameRules rules_;
};

}  // namespace gantryplan
