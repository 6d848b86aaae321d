#include "environments/WorkcellMap.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "core/Error.h"

namespace gantryplan {

namespace {
void markOccupied(octomap::OcTree& tree, double x, double y, double z) {
    tree.setNodeValue(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)),
                      tree.getClampingThresMaxLog(), true);
}

// Voxel centres of every cell overlapping [lo, hi] along one axis.
std::vector<double> cellCentres(double lo, double hi, double res) {
    std::vector<double> out;
    for (long k = static_cast<long>(std::floor(lo / res)); k * res < hi; ++k) out.push_back((k + 0.5) * res);
    return out;
}
}  // namespace

std::shared_ptr<octomap::OcTree> loadOctomapFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(file + ": no such OctoMap file");
    {
        std::ifstream probe(path, std::ios::binary);
        std::string first;
        std::getline(probe, first);
        if (first.rfind("# Octomap OcTree", 0) != 0)
            throw InputError(file + ": not an OctoMap file (missing '# Octomap OcTree' header)");
    }
    const std::string ext = path.extension().string();
    if (ext == ".bt") {
        auto tree = std::make_shared<octomap::OcTree>(0.1);
        if (!tree->readBinary(file) || tree->size() == 0) throw InputError(file + ": cannot read binary OctoMap (.bt)");
        return tree;
    }
    if (ext == ".ot") {
        std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(file));
        auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
        if (!tree) throw InputError(file + ": cannot read OctoMap (.ot) as an occupancy OcTree");
        any.release();
        return std::shared_ptr<octomap::OcTree>(tree);
    }
    throw InputError(file + ": OctoMap files must end in .bt or .ot");
}

std::shared_ptr<octomap::OcTree> buildOccupancyMap(const Workcell& w) {
    std::shared_ptr<octomap::OcTree> tree =
        w.octomapFile ? loadOctomapFile(*w.octomapFile) : std::make_shared<octomap::OcTree>(w.resolution);
    const double res = tree->getResolution();
    for (const BoxObstacle& b : w.boxes)
        for (double x : cellCentres(b.min.x, b.max.x, res))
            for (double y : cellCentres(b.min.y, b.max.y, res))
                for (double z : cellCentres(b.min.z, b.max.z, res)) markOccupied(*tree, x, y, z);
    for (const CylinderObstacle& c : w.cylinders)
        for (double x : cellCentres(c.x - c.radius, c.x + c.radius, res))
            for (double y : cellCentres(c.y - c.radius, c.y + c.radius, res)) {
                // Cell overlaps the disc when the disc centre is within radius of the cell's box.
                const double dx = std::max(std::fabs(x - c.x) - res / 2, 0.0), dy = std::max(std::fabs(y - c.y) - res / 2, 0.0);
                if (dx * dx + dy * dy > c.radius * c.radius) continue;
                for (double z : cellCentres(c.zMin, c.zMax, res)) markOccupied(*tree, x, y, z);
            }
    tree->updateInnerOccupancy();
    return tree;
}

std::vector<FootprintCell> travelBlockingFootprint(const octomap::OcTree& map, const Workcell& w) {
    const double zLo = w.travelHeight, zHi = w.travelHeight + w.tool.height;
    std::map<std::pair<long, long>, FootprintCell> columns;
    const double res = map.getResolution();
    for (auto it = map.begin_leafs(), end = map.end_leafs(); it != end; ++it) {
        if (!map.isNodeOccupied(*it)) continue;
        const double size = it.getSize(), half = 0.5 * size;
        const double x = it.getX(), y = it.getY(), z = it.getZ();
        if (z + half <= zLo || z - half >= zHi) continue;
        if (x + half < w.workspaceMin.x || x - half > w.workspaceMax.x || y + half < w.workspaceMin.y || y - half > w.workspaceMax.y)
            continue;
        // Pruned inner leaves are larger than one voxel: split them into voxel columns.
        const int cells = std::max(1, static_cast<int>(std::lround(size / res)));
        for (int i = 0; i < cells; ++i)
            for (int j = 0; j < cells; ++j) {
                const double cx = x - half + (i + 0.5) * res, cy = y - half + (j + 0.5) * res;
                const std::pair<long, long> key{std::lround(cx / res), std::lround(cy / res)};
                FootprintCell& c = columns[key];
                c.x = cx, c.y = cy, c.size = res;
                c.top = std::max(c.top, std::min(z + half, zHi));
            }
    }
    std::vector<FootprintCell> out;
    for (const auto& [key, c] : columns) out.push_back(c);
    return out;
}

}  // namespace gantryplan
