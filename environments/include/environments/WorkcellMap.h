#pragma once
// The workcell's 3D occupancy map (OctoMap). Primitives are voxelised conservatively: every voxel
// whose cell touches a primitive is occupied. With a real map the tree takes the map's resolution
// and the primitives are added into it. Unknown cells stay unknown (treated as free by the
// collision checker; positions outside the workspace box are never valid).
#include <filesystem>
#include <memory>
#include <vector>

#include "environments/Workcell.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

std::shared_ptr<octomap::OcTree> buildOccupancyMap(const Workcell& workcell);
// .bt (binary) or .ot (full) OctoMap files; InputError naming the file when missing or unreadable.
std::shared_ptr<octomap::OcTree> loadOctomapFile(const std::filesystem::path& path);

// Plan-view footprint of the occupied cells inside the workspace that meet the tool's body at
// travel height (what moves must go around), for pictures: one square per (x, y) column.
struct FootprintCell {
    double x = 0, y = 0, size = 0;  // centre and edge, m
    double top = 0;                 // highest occupied z in the band, m
};
std::vector<FootprintCell> travelBlockingFootprint(const octomap::OcTree& map, const Workcell& workcell);

}  // namespace gantryplan
