#pragma once
// The workcell's 3D occupancy map (OctoMap). Primitives are voxelised conservatively: every voxel
// whose cell touches a primitive is occupied. With a real map the tree takes the map's resolution
// and the primitives are added into it. Unknown cells stay unknown (treated as free by the
// collision checker; positions outside the workspace box are never valid).
#include <filesystem>
#include <memory>
#include <vector>

#include "gantryplan/environments/Workcell.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

// Primitives are voxelised only where the tool can be (the workspace grown by the tool and a metre
// around it, up to the tool's top): the rest of a primitive can never meet it. With geometry
// "exact" nothing of the primitives is voxelised: the real map alone, or an empty tree at
// `resolution`.
std::shared_ptr<octomap::OcTree> buildOccupancyMap(const Workcell& workcell);

// The occupancy map of `workcell` at `resolution`, estimated before it is built: the plan-view
// columns the travel plane covers, the voxels the primitives fill where the tool can reach, and
// the map's addressable range (OctoMap keys span +-32768 cells around the origin). InputError
// naming the workcell when over WorkcellBounds.
void requireBoundedMap(const Workcell& workcell, double resolution);
// .bt (binary) or .ot (full) OctoMap files; InputError naming the file when missing, unreadable,
// or when its header (read first) is not an occupancy tree of a resolution within
// WorkcellBounds. The library's own diagnostics are not printed: the error says what was wrong.
std::shared_ptr<octomap::OcTree> loadOctomapFile(const std::filesystem::path& path);

// Plan-view footprint of the occupied cells inside the workspace that meet the tool's body at
// travel height (what moves must go around), for pictures: one square per (x, y) column.
struct FootprintCell {
    double x = 0, y = 0, size = 0;  // centre and edge, m
    double top = 0;                 // highest occupied z in the band, m
};
std::vector<FootprintCell> travelBlockingFootprint(const octomap::OcTree& map, const Workcell& workcell);

}  // namespace gantryplan
