#include "gantryplan/environments/WorkcellMap.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/TriangleMesh.h"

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

// Cells overlapping [lo, hi] along one axis (what cellCentres returns, counted).
double cellCount(double lo, double hi, double res) {
    return hi <= lo ? 0.0 : std::ceil(hi / res) - std::floor(lo / res);
}

// Where the tool's body can be, with room for a margin of up to a metre (the travel plane's
// reach): primitives matter only inside it.
struct Reach {
    Point3 min, max;
};
Reach toolReach(const Workcell& w) {
    const double r = std::max(w.tool.halfExtentX(), w.tool.halfExtentY()) + 1.0;
    return Reach{{w.workspaceMin.x - r, w.workspaceMin.y - r, w.workspaceMin.z},
                 {w.workspaceMax.x + r, w.workspaceMax.y + r, w.workspaceMax.z + w.tool.height}};
}

// A primitive's bounding box clipped to the reach; false when nothing of it is inside.
bool clipToReach(const Reach& reach, Point3& lo, Point3& hi) {
    lo = {std::max(lo.x, reach.min.x), std::max(lo.y, reach.min.y), std::max(lo.z, reach.min.z)};
    hi = {std::min(hi.x, reach.max.x), std::min(hi.y, reach.max.y), std::min(hi.z, reach.max.z)};
    return lo.x < hi.x && lo.y < hi.y && lo.z < hi.z;
}

// Cells k with [k res, (k + 1) res] touching [lo, hi] (a flat triangle on a grid plane touches
// the cells on both sides).
std::pair<long, long> touchedCells(double lo, double hi, double res) {
    return {static_cast<long>(std::floor(lo / res - 1e-9)), static_cast<long>(std::floor(hi / res + 1e-9))};
}

// A mesh's surface (every cell a triangle touches), and the inside of a closed one: between the
// pairs of crossings of each column's vertical centre line.
void voxeliseMesh(octomap::OcTree& tree, const Reach& reach, const MeshObstacle& m, double res) {
    constexpr double hair = 1e-7;  // touching cells count: the conservative rule
    std::map<std::pair<long, long>, std::vector<size_t>> columns;  // triangles over each column
    for (size_t k = 0; k < m.triangles.size(); ++k) {
        const Triangle& t = m.triangles[k];
        Point3 lo{std::min({t.a.x, t.b.x, t.c.x}), std::min({t.a.y, t.b.y, t.c.y}), std::min({t.a.z, t.b.z, t.c.z})};
        Point3 hi{std::max({t.a.x, t.b.x, t.c.x}), std::max({t.a.y, t.b.y, t.c.y}), std::max({t.a.z, t.b.z, t.c.z})};
        const auto [i0, i1] = touchedCells(std::max(lo.x, reach.min.x), std::min(hi.x, reach.max.x), res);
        const auto [j0, j1] = touchedCells(std::max(lo.y, reach.min.y), std::min(hi.y, reach.max.y), res);
        const auto [k0, k1] = touchedCells(std::max(lo.z, reach.min.z), std::min(hi.z, reach.max.z), res);
        for (long i = i0; i <= i1; ++i)
            for (long j = j0; j <= j1; ++j) {
                columns[{i, j}].push_back(k);
                for (long z = k0; z <= k1; ++z)
                    if (triangleMeetsBox(t, {i * res - hair, j * res - hair, z * res - hair},
                                         {(i + 1) * res + hair, (j + 1) * res + hair, (z + 1) * res + hair}))
                        markOccupied(tree, (i + 0.5) * res, (j + 0.5) * res, (z + 0.5) * res);
            }
    }
    for (const auto& [column, triangles] : columns) {
        MeshObstacle near;
        for (size_t k : triangles) near.triangles.push_back(m.triangles[k]);
        const double x = (column.first + 0.5) * res, y = (column.second + 0.5) * res;
        const std::vector<double> z = verticalCrossings(near, x, y);
        if (z.size() % 2 != 0) continue;  // an open surface has no inside
        for (size_t k = 0; k + 1 < z.size(); k += 2)
            for (double c : cellCentres(std::max(z[k], reach.min.z), std::min(z[k + 1], reach.max.z), res)) markOccupied(tree, x, y, c);
    }
}

std::string formatCount(double count) {
    std::ostringstream os;
    os << std::setprecision(3) << count;
    return os.str();
}

// Holds the library's own diagnostics while it reads a map (it prints them on std::cerr/std::cout
// and returns only false): they are kept for the error message instead of printed.
// What OctoMap prints while it reads a file (std::cout, std::cerr, and stderr itself, where its
// OCTOMAP_ERROR writes): kept off the terminal and given back as the reason a read failed, so
// that an error is one line of ours. Redirecting stderr is process-wide: maps are read before any
// other thread of ours writes there.
class CapturedLibraryOutput {
public:
    CapturedLibraryOutput() : err_(std::cerr.rdbuf(text_.rdbuf())), out_(std::cout.rdbuf(text_.rdbuf())) {
        std::fflush(stderr);
        file_ = std::tmpfile();
        saved_ = file_ ? ::dup(STDERR_FILENO) : -1;
        if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
    }
    ~CapturedLibraryOutput() {
        restoreStderr();
        if (file_) std::fclose(file_);
        std::cerr.rdbuf(err_);
        std::cout.rdbuf(out_);
    }
    CapturedLibraryOutput(const CapturedLibraryOutput&) = delete;
    CapturedLibraryOutput& operator=(const CapturedLibraryOutput&) = delete;
    // The last "ERROR: ..." line the library printed, as ": ..." (or "").
    std::string lastError() {
        restoreStderr();
        std::string all = text_.str();
        if (file_) {
            std::rewind(file_);
            char buffer[4096];
            for (size_t got; (got = std::fread(buffer, 1, sizeof buffer, file_)) > 0;) all.append(buffer, got);
        }
        std::istringstream lines(all);
        std::string line, last;
        while (std::getline(lines, line))
            if (line.rfind("ERROR: ", 0) == 0) last = line.substr(7);
        for (char& c : last)
            if (static_cast<unsigned char>(c) < 0x20) c = ' ';
        while (!last.empty() && last.back() == ' ') last.pop_back();
        return last.empty() ? "" : ": " + last;
    }

private:
    void restoreStderr() {
        if (saved_ < 0) return;
        std::fflush(stderr);
        ::dup2(saved_, STDERR_FILENO);
        ::close(saved_);
        saved_ = -1;
    }
    std::ostringstream text_;
    std::streambuf* err_;
    std::streambuf* out_;
    std::FILE* file_ = nullptr;
    int saved_ = -1;
};

// The header both OctoMap formats share ("id", "size", "res", then "data"), checked before the
// library sees the file: it trusts the header (a resolution of 1e-300 is taken as given).
struct OctomapHeader {
    std::string id;
    double resolution = 0;
};
OctomapHeader readOctomapHeader(std::istream& in, const std::string& file, const std::string& firstLine) {
    std::string line;
    if (!std::getline(in, line) || line.rfind(firstLine, 0) != 0)
        throw InputError(file + ": not an OctoMap file (the first line must be '" + firstLine + "')");
    OctomapHeader header;
    bool sawSize = false, sawRes = false;
    for (int lineNo = 2; std::getline(in, line); ++lineNo) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        std::string key, value, extra;
        words >> key >> value;
        const std::string where = file + ": header line " + std::to_string(lineNo);
        if (key == "data") {
            if (header.id.empty() || !sawSize || !sawRes) throw InputError(where + ": 'data' before 'id', 'size' and 'res'");
            if (header.id != "OcTree")
                throw InputError(file + ": header 'id' is '" + header.id + "', expected an occupancy map 'OcTree'");
            return header;
        }
        if (value.empty() || (words >> extra)) throw InputError(where + ": expected 'id', 'size', 'res' or 'data' with one value");
        char* end = nullptr;
        if (key == "id") {
            header.id = value;
        } else if (key == "size") {
            errno = 0;
            const long long size = std::strtoll(value.c_str(), &end, 10);
            if (*end != '\0' || errno == ERANGE || size < 0)
                throw InputError(where + ": 'size' must be a node count, not '" + value + "'");
            sawSize = true;
        } else if (key == "res") {
            errno = 0;
            header.resolution = std::strtod(value.c_str(), &end);
            if (*end != '\0' || errno == ERANGE || !(header.resolution > WorkcellBounds::minResolutionMetres) ||
                !(header.resolution <= WorkcellBounds::maxResolutionMetres))
                throw InputError(where + ": 'res' is '" + value + "', must be a resolution in (0.005, 1] m");
            sawRes = true;
        } else {
            throw InputError(where + ": unknown header entry '" + key + "'");
        }
    }
    throw InputError(file + ": the header ends without 'data'");
}
}  // namespace

void requireBoundedMap(const Workcell& w, double res) {
    using B = WorkcellBounds;
    const Reach reach = toolReach(w);
    // OctoMap keys address cells -32768..32767 around the origin on every axis.
    const double addressable = 32767.0 * res;
    for (double c : {reach.min.x, reach.min.y, reach.min.z, reach.max.x, reach.max.y, reach.max.z})
        if (std::fabs(c) >= addressable)
            throw InputError(w.describe() + ": the workspace reaches " + formatCount(c) + " m from the origin; a map of " +
                             formatCount(res) + " m cells addresses only +-" + formatCount(addressable) + " m");
    const double columns = cellCount(reach.min.x, reach.max.x, res) * cellCount(reach.min.y, reach.max.y, res);
    if (columns > B::maxPlanViewCells)
        throw InputError(w.describe() + ": the workspace covers " + formatCount(columns) + " map columns of " + formatCount(res) +
                         " m, at most " + formatCount(B::maxPlanViewCells) + " (a smaller workspace or a coarser resolution)");
    double voxels = 0;
    // Exact geometry voxelises nothing of the primitives (buildOccupancyMap).
    const bool voxelised = w.geometry == ObstacleGeometry::Voxels;
    for (const BoxObstacle& b : w.boxes) {
        if (!voxelised) break;
        Point3 lo = b.min, hi = b.max;
        if (clipToReach(reach, lo, hi))
            voxels += cellCount(lo.x, hi.x, res) * cellCount(lo.y, hi.y, res) * cellCount(lo.z, hi.z, res);
    }
    for (const CylinderObstacle& c : w.cylinders) {
        if (!voxelised) break;
        Point3 lo{c.x - c.radius, c.y - c.radius, c.zMin}, hi{c.x + c.radius, c.y + c.radius, c.zMax};
        if (clipToReach(reach, lo, hi))
            voxels += cellCount(lo.x, hi.x, res) * cellCount(lo.y, hi.y, res) * cellCount(lo.z, hi.z, res);
    }
    for (const MeshObstacle& m : w.meshes) {  // at most its bounding box, filled
        if (!voxelised) break;
        Point3 lo = m.min, hi = m.max;
        if (clipToReach(reach, lo, hi))
            voxels += (cellCount(lo.x, hi.x, res) + 1) * (cellCount(lo.y, hi.y, res) + 1) * (cellCount(lo.z, hi.z, res) + 1);
    }
    if (voxels > B::maxObstacleVoxels)
        throw InputError(w.describe() + ": the obstacles fill about " + formatCount(voxels) + " map voxels of " + formatCount(res) +
                         " m where the tool can reach, at most " + formatCount(B::maxObstacleVoxels) +
                         " (smaller obstacles or a coarser resolution_m)");
}

std::shared_ptr<octomap::OcTree> loadOctomapFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    const std::string ext = path.extension().string();
    if (ext != ".bt" && ext != ".ot") throw InputError(file + ": OctoMap files must end in .bt or .ot");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(file + ": no such OctoMap file");
    std::istringstream in(readTextFile(path));
    if (ext == ".bt") {
        const OctomapHeader header = readOctomapHeader(in, file, "# Octomap OcTree binary file");
        in.clear();
        in.seekg(0);
        auto tree = std::make_shared<octomap::OcTree>(header.resolution);
        CapturedLibraryOutput library;
        if (!tree->readBinary(in) || tree->size() == 0)
            throw InputError(file + ": cannot read binary OctoMap (.bt)" + library.lastError());
        return tree;
    }
    readOctomapHeader(in, file, "# Octomap OcTree file");
    in.clear();
    in.seekg(0);
    CapturedLibraryOutput library;
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
    if (!tree) throw InputError(file + ": cannot read OctoMap (.ot) as an occupancy OcTree" + library.lastError());
    any.release();
    return std::shared_ptr<octomap::OcTree>(tree);
}

std::shared_ptr<octomap::OcTree> buildOccupancyMap(const Workcell& w) {
    std::shared_ptr<octomap::OcTree> tree =
        w.octomapFile ? loadOctomapFile(*w.octomapFile) : std::make_shared<octomap::OcTree>(w.resolution);
    const double res = tree->getResolution();
    requireBoundedMap(w, res);
    // Exact geometry: the checker reads the primitives themselves; the map holds only what was sensed.
    if (w.geometry == ObstacleGeometry::Exact) return tree;
    const Reach reach = toolReach(w);
    for (const BoxObstacle& b : w.boxes) {
        Point3 lo = b.min, hi = b.max;
        if (!clipToReach(reach, lo, hi)) continue;
        for (double x : cellCentres(lo.x, hi.x, res))
            for (double y : cellCentres(lo.y, hi.y, res))
                for (double z : cellCentres(lo.z, hi.z, res)) markOccupied(*tree, x, y, z);
    }
    for (const CylinderObstacle& c : w.cylinders) {
        Point3 lo{c.x - c.radius, c.y - c.radius, c.zMin}, hi{c.x + c.radius, c.y + c.radius, c.zMax};
        if (!clipToReach(reach, lo, hi)) continue;
        for (double x : cellCentres(lo.x, hi.x, res))
            for (double y : cellCentres(lo.y, hi.y, res)) {
                // Cell overlaps the disc when the disc centre is within radius of the cell's box.
                const double dx = std::max(std::fabs(x - c.x) - res / 2, 0.0), dy = std::max(std::fabs(y - c.y) - res / 2, 0.0);
                if (dx * dx + dy * dy > c.radius * c.radius) continue;
                for (double z : cellCentres(lo.z, hi.z, res)) markOccupied(*tree, x, y, z);
            }
    }
    for (const MeshObstacle& m : w.meshes) voxeliseMesh(*tree, reach, m, res);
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
