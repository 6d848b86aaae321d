#pragma once
// The workcell's 3D occupancy map (OctoMap). Primitives are voxelised conservatively: every voxel
// whose cell touches a primitive is occupied. With a real map the tree takes the map's resolution
// and the primitives are added into it. Unknown cells stay unknown (treated as free by the
// collision checker; positions outside the workspace box are never valid).
#include <filesystem>
#include <memory>

#include "environments/Workcell.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

std::shared_ptr<octomap::OcTree> buildOccupancyMap(const Workcell& workcell);
// .bt (binary) or .ot (full) OctoMap files; InputError naming the file when missing or unreadable.
std::shared_ptr<octomap::OcTree> loadOctomapFile(const std::filesystem::path& path);

}  // namespace gantryplan
