#pragma once
// The paper's §4.1 instance generator, deterministic by (seed, index). The places where the paper
// is ambiguous are options (docs/generator.md explains each choice and the default).
#include <cstdint>
#include <string>
#include <vector>

#include "environments/FloorFrame.h"
#include "highlevel/Instance.h"

namespace gantryplan {

enum class DemandDraw {
    PerInstance,  // one standard demand per instance (§4.2.1: "each standard task requires 9 nails")
    PerTask,      // an independent draw for every task
};

enum class FramePlacement {
    Centered,  // frame centred in the workspace
    Random,    // frame's bounding box uniform inside the workspace
};

enum class StoragePlacement {
    PerimeterOutsideSpan,  // uniform over the boundary points not facing the frame (see docs)
    PerimeterAny,          // uniform over the whole boundary
    SideEdges,             // uniform over the left and right edges (x = 0 or x = width)
};

struct FloorFrameRules {
    int crossJoists = 9;
    double joistLengthMin = 1.0, joistLengthMax = 2.0;   // m
    double spacingMin = 0.3, spacingMax = 0.5;           // m, centre to centre
    double workspaceWidthMin = 4.0, workspaceWidthMax = 8.0;
    double workspaceDepthMin = 2.0, workspaceDepthMax = 6.0;
    int demandMin = 5, demandMax = 11;                   // standard task, nails, inclusive
    int strengthenedFactor = 2;
    int capacityNails = 100;
    DemandDraw demandDraw = DemandDraw::PerInstance;
    FramePlacement framePlacement = FramePlacement::Centered;
    StoragePlacement storagePlacement = StoragePlacement::PerimeterOutsideSpan;

    void validate() const;  // throws InputError naming the bad rule
};

std::string toString(DemandDraw v);
std::string toString(FramePlacement v);
std::string toString(StoragePlacement v);
DemandDraw parseDemandDraw(const std::string& text);          // throws InputError
FramePlacement parseFramePlacement(const std::string& text);
StoragePlacement parseStoragePlacement(const std::string& text);

class FloorFrameGenerator {
public:
    explicit FloorFrameGenerator(FloorFrameRules rules = {});

    // Instance `index` of the batch `seed`: independent of the other indices.
    FloorFrame frame(std::uint64_t seed, int index) const;
    Instance instance(std::uint64_t seed, int index) const;
    std::vector<Instance> batch(std::uint64_t seed, int count) const;

    const FloorFrameRules& rules() const { return rules_; }
    static std::string instanceName(std::uint64_t seed, int index);

private:
    FloorFrameRules rules_;
};

// The SDVRP instance of a frame: storage = depot, tasks in frame order, 2D Euclidean costs,
// generator provenance in the metadata.
Instance frameToInstance(const FloorFrame& frame, const std::string& name);

}  // namespace gantryplan
