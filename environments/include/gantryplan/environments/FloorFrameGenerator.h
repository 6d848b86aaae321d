#pragma once
// Floor frames: the paper's §4.1 instance generator and its generalisation to floor cassettes of
// any size (joist count, spacing and length ranges, strong and doubled joists, blocking rows),
// deterministic by (seed, index). The defaults are the paper's frame; the places where the paper
// is ambiguous are options (docs/generator.md explains each choice and the default).
#include <cstdint>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/environments/Frame.h"
#include "gantryplan/environments/WorkspaceLayout.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

enum class DemandDraw {
    PerInstance,  // one standard demand per instance (§4.2.1: "each standard task requires 9 nails")
    PerTask,      // an independent draw for every task
};

// Which joists are strong (their ends are strengthened joints).
enum class StrongJoists {
    EndsAndMiddle,  // the paper: the outermost joists and the mid-span one (odd joist counts only)
    Ends,           // the outermost joists
    None,
};

std::string toString(DemandDraw v);
std::string toString(StrongJoists v);
DemandDraw parseDemandDraw(const std::string& text);  // throws InputError
StrongJoists parseStrongJoists(const std::string& text);

struct FloorFrameRules {
    int crossJoists = 9;                                // 2..40
    double joistLengthMin = 1.0, joistLengthMax = 2.0;  // m
    double spacingMin = 0.3, spacingMax = 0.5;          // m, centre to centre
    double workspaceWidthMin = 4.0, workspaceWidthMax = 8.0;
    double workspaceDepthMin = 2.0, workspaceDepthMax = 6.0;
    int demandMin = 5, demandMax = 11;  // standard task, nails, inclusive
    int strengthenedFactor = 2;
    int capacityNails = 100;
    DemandDraw demandDraw = DemandDraw::PerInstance;
    FramePlacement framePlacement = FramePlacement::Centered;
    StoragePlacement storagePlacement = StoragePlacement::PerimeterOutsideSpan;
    // Beyond the paper (the defaults leave its frame as it was).
    WorkspaceSizing workspaceSizing = WorkspaceSizing::Auto;    // Auto: the paper's ranges while the frame fits them
    double workspaceMarginMin = 0.5, workspaceMarginMax = 2.0;  // m per side, Margin sizing
    StrongJoists strongJoists = StrongJoists::EndsAndMiddle;
    bool doubledStrongJoists = false;  // every strong joist is two plies side by side, nailed together
    int blockingRows = 0;              // rows of blocking across the frame at equal intervals along the span, 0..6
    double memberThickness = 0.045;    // m: a ply's offset, the blocking's stagger
    int blockingNails = 3;             // per blocking end
    int plyNails = 2;                  // per ply-to-ply nailing point
    double plyNailSpacing = 0.6;       // m, most between ply nailing points along a doubled joist

    void validate() const;  // throws InputError naming the bad rule
    WorkspaceRules workspace() const;
    double maxFrameWidth() const { return spacingMax * (crossJoists - 1); }
    // The paper's frame: every structural option at its default (demands and Q may differ).
    bool isPaperFrame() const;
};

class FloorFrameGenerator {
public:
    explicit FloorFrameGenerator(FloorFrameRules rules = {});

    // Instance `index` of the batch `seed`: independent of the other indices.
    Frame frame(std::uint64_t seed, int index) const;
    Instance instance(std::uint64_t seed, int index) const;
    std::vector<Instance> batch(std::uint64_t seed, int count) const;

    // The two halves of frame(): one frame at the origin (geometry draws), then its demands (the
    // paper draws the workspace and the storage in between). MultiFrameLayout uses them.
    Frame panel(Rng& rng) const;
    void drawDemands(Frame& frame, Rng& rng) const;

    const FloorFrameRules& rules() const { return rules_; }
    static std::string instanceName(std::uint64_t seed, int index);

private:
    FloorFrameRules rules_;
};

}  // namespace gantryplan
