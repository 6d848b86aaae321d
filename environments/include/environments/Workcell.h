#pragma once
// A gantry workcell: the 3D box the tool tip may occupy, the storage location, the travel height,
// the nailing tool's collision shape, the connection tasks and the obstacles (primitives and/or a
// real OctoMap). Metres and nails. File schema "gantryplan.workcell" v1 (docs/workcells.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "highlevel/Instance.h"

namespace gantryplan {

// The tool body relative to its tip (the reference point): a box sizeX x sizeY centred on the tip
// horizontally, or a cylinder of `radius`, extending `height` upwards from the tip.
struct ToolShape {
    enum class Kind { Box, Cylinder };
    Kind kind = Kind::Box;
    double sizeX = 0.12, sizeY = 0.12, radius = 0.06, height = 0.5;
    double halfExtentX() const { return kind == Kind::Box ? sizeX / 2 : radius; }
    double halfExtentY() const { return kind == Kind::Box ? sizeY / 2 : radius; }
};

struct BoxObstacle {
    Point3 min, max;
    std::string label;
};

struct CylinderObstacle {  // vertical
    double x = 0, y = 0, radius = 0, zMin = 0, zMax = 0;
    std::string label;
};

struct WorkcellTask {
    Point3 position;  // the nailing point on the connection plane
    int demandNails = 0;
};

struct Workcell {
    std::string name;
    Point3 workspaceMin, workspaceMax;  // tip positions allowed
    Point3 storage;                    // refill point (tip position over the storage)
    double travelHeight = 0.5;         // tip height for moves between tasks
    ToolShape tool;
    int capacityNails = 100;
    std::vector<WorkcellTask> tasks;
    std::vector<BoxObstacle> boxes;
    std::vector<CylinderObstacle> cylinders;
    double resolution = 0.05;          // OctoMap voxel size for the primitives
    std::optional<std::filesystem::path> octomapFile;  // real map (.bt/.ot), absolute after loading
    std::string family;                // generator family, or "" for hand-written files

    // Depot = storage, tasks in order, 2D Euclidean costs between the points above them.
    Instance euclideanInstance() const;
    // Tip position above a node (0 = storage, i = task i) at travel height.
    Point3 travelPoint(int node) const;
    void validate() const;  // throws InputError naming the problem
};

// Whether an obstacle spanning [zMin, zMax] meets the tool's body at travel height: the ones that
// block a move at travel height. The others are passed over.
bool blocksTravel(const Workcell& workcell, double zMin, double zMax);

Workcell readWorkcellFile(const std::filesystem::path& path);  // throws InputError naming file and field
void writeWorkcellFile(const std::filesystem::path& path, const Workcell& workcell);
std::string workcellToJsonText(const Workcell& workcell);  // also the cache-key source

}  // namespace gantryplan
