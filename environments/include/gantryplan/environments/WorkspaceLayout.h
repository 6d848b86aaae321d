#pragma once
// The gantry workspace around the frames on its table: how big it is drawn, where the frames sit
// in it and where on its boundary the nail storage goes. The rules are the paper's §4.1 ones,
// generalised to frames of any size and to several frames (docs/generator.md).
#include <map>
#include <string>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/environments/Frame.h"

namespace gantryplan {

enum class FramePlacement {
    Centered,  // frame centred in the workspace
    Random,    // frame's bounding box uniform inside the workspace
};

enum class StoragePlacement {
    PerimeterOutsideSpan,  // uniform over the boundary points not facing any frame (see docs)
    PerimeterAny,          // uniform over the whole boundary
    SideEdges,             // uniform over the left and right edges (x = 0 or x = width)
};

enum class WorkspaceSizing {
    Auto,    // Ranges when the largest frame the rules allow fits the smallest ranged workspace, else Margin
    Ranges,  // the paper: width and depth drawn from their ranges, independent of the frame
    Margin,  // the frames' bounding box plus a drawn margin on every side
};

std::string toString(FramePlacement v);
std::string toString(StoragePlacement v);
std::string toString(WorkspaceSizing v);
FramePlacement parseFramePlacement(const std::string& text);  // throw InputError
StoragePlacement parseStoragePlacement(const std::string& text);
WorkspaceSizing parseWorkspaceSizing(const std::string& text);

struct WorkspaceRules {
    WorkspaceSizing sizing = WorkspaceSizing::Auto;
    double widthMin = 4.0, widthMax = 8.0;  // m, Ranges (the paper's)
    double depthMin = 2.0, depthMax = 6.0;
    double marginMin = 0.5, marginMax = 2.0;  // m per side, Margin: the paper's mean free space around its frame
    FramePlacement framePlacement = FramePlacement::Centered;
    StoragePlacement storagePlacement = StoragePlacement::PerimeterOutsideSpan;

    // The sizing used for frames up to maxWidth x maxDepth (Auto resolved).
    WorkspaceSizing resolved(double maxWidth, double maxDepth) const;
    // Throws InputError naming the bad rule; `what` prefixes the message.
    void validate(double maxWidth, double maxDepth, const std::string& what) const;
};

// frameToInstance of a generated frame with what every generator records in the metadata: seed,
// index, frame and storage placement, plus the generator's own `entries` (its rules).
Instance generatedFrameInstance(const Frame& frame, const std::string& name, std::uint64_t seed, int index,
                                const WorkspaceRules& workspace, std::map<std::string, std::string> entries);

// Draws the workspace around `frame` (its boxes anywhere, e.g. from the origin), moves the frame
// into it and puts the storage on the boundary. Draw order (fixed): workspace width, depth (Ranges)
// or the two margins (Margin), the frame's position (Random placement only), the storage.
void placeOnTable(Frame& frame, const WorkspaceRules& rules, WorkspaceSizing sizing, Rng& rng);

}  // namespace gantryplan
