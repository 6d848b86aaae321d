#pragma once
// Several frames on one gantry table, deterministic by (seed, index): 2-4 floor or wall frames in
// rows, gaps between them, one workspace and one nail storage for all (docs/generator.md).
#include <cstdint>
#include <string>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/Frame.h"
#include "gantryplan/environments/WallFrameGenerator.h"
#include "gantryplan/environments/WorkspaceLayout.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

enum class MultiFrameKinds {
    Mixed,  // each frame a floor or a wall frame, even odds
    Floor,
    Wall,
};
std::string toString(MultiFrameKinds v);
MultiFrameKinds parseMultiFrameKinds(const std::string& text);  // throws InputError

struct MultiFrameRules {
    int framesMin = 2, framesMax = 4;  // frames per table, drawn uniformly, 2..4
    MultiFrameKinds kinds = MultiFrameKinds::Mixed;
    int columns = 2;                    // frames per row
    double gapMin = 0.4, gapMax = 1.0;  // m between neighbouring frames (rows and columns)
    WorkspaceRules workspace;
    int capacityNails = 100;

    // Throws InputError naming the bad rule; the frames follow `floor` and `wall`.
    void validate(const FloorFrameRules& floor, const WallFrameRules& wall) const;
};

class MultiFrameLayout {
public:
    // Each frame is drawn by the floor or wall rules (their workspace and capacity are not used).
    MultiFrameLayout(MultiFrameRules rules, FloorFrameRules floor, WallFrameRules wall);

    Frame frame(std::uint64_t seed, int index) const;
    Instance instance(std::uint64_t seed, int index) const;
    static std::string instanceName(std::uint64_t seed, int index);

private:
    // The largest table the rules allow (for the Auto workspace sizing).
    std::pair<double, double> largestLayout() const;

    MultiFrameRules rules_;
    FloorFrameGenerator floor_;
    WallFrameGenerator wall_;
};

}  // namespace gantryplan
