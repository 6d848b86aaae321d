#pragma once
// A gantry workcell: the 3D box the tool tip may occupy, the storage location, the travel height,
// the nailing tool's collision shape, the connection tasks and the obstacles (primitives and/or a
// real OctoMap). Metres and nails. File schema "gantryplan.workcell" v1 (docs/workcells.md).
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Instance.h"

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

class JsonView;
// The "tool" object of workcell and machine files: {"shape": "box", "size_m": [x, y, height]} or
// {"shape": "cylinder", "radius_m": r, "height_m": h}; InputError naming the field.
ToolShape toolShapeFromJson(const JsonView& tool);
nlohmann::json toolShapeToJson(const ToolShape& tool);

struct BoxObstacle {
    Point3 min, max;
    std::string label;
};

struct CylinderObstacle {  // vertical
    double x = 0, y = 0, radius = 0, zMin = 0, zMax = 0;
    std::string label;
};

struct Triangle {
    Point3 a, b, c;
};

// A triangle mesh from a CAD export (STL, OBJ, PLY, ... : what assimp reads), placed by a scale
// (file units to metres) and an offset; environments/TriangleMesh.h reads and tests it. The mesh
// is its surface: a closed one is filled when voxelised; in geometry "exact" the tool is checked
// against its triangles (FCL), which a tool coming from outside cannot pass without touching.
struct MeshObstacle {
    std::filesystem::path file;  // absolute after loading
    double scale = 1.0;
    Point3 offset;
    std::string label;
    std::vector<Triangle> triangles;  // workcell frame, m
    Point3 min, max;                  // bounding box of the triangles
};

// How the primitives (boxes, cylinders, meshes) are collision-checked; exact unless a workcell asks
// for voxels. Voxels: voxelised into the OctoMap at `resolution`, every touched voxel occupied
// (conservative: a gap between two boxes can close). Exact: checked as their real shapes
// (ToolCollisionChecker, the oracle); nothing of them is voxelised. A real map (octomapFile) is
// checked as voxels in both modes.
enum class ObstacleGeometry { Voxels, Exact };
// "exact" | "voxels" (the file field "geometry", the CLI's --geometry), or nothing for another name.
std::optional<ObstacleGeometry> obstacleGeometryNamed(const std::string& name);
std::string toString(ObstacleGeometry geometry);

struct WorkcellTask {
    Point3 position;  // the nailing point on the connection plane
    int demandNails = 0;
};

// What a workcell may ask for, so that maps, planners and checks do bounded work (docs/formats.md,
// "Bounds"). The map's size is estimated before it is built (requireBoundedMap).
struct WorkcellBounds {
    static constexpr double maxExtentMetres = 200.0;      // workspace size per axis
    static constexpr double maxCoordinateMetres = 1e4;    // |x|, |y|, |z| of every point and obstacle
    static constexpr double minResolutionMetres = 0.005;  // exclusive
    static constexpr double maxResolutionMetres = 1.0;
    static constexpr double maxToolMetres = 10.0;       // tool sizes, radius and height
    static constexpr size_t maxObstacles = 10000;       // boxes, cylinders and meshes together
    static constexpr size_t maxMeshTriangles = 200000;  // all meshes together
    static constexpr double maxPlanViewCells = 5e7;     // map columns the travel plane covers
    static constexpr double maxObstacleVoxels = 2e7;    // voxels the primitives fill (inside the reach)
};

struct Workcell {
    std::string name;
    std::filesystem::path file;         // where it was read from (messages name it), or empty
    Point3 workspaceMin, workspaceMax;  // tip positions allowed
    Point3 storage;                     // refill point (tip position over the storage)
    double travelHeight = 0.5;          // tip height for moves between tasks
    ToolShape tool;
    int capacityNails = 100;
    std::vector<WorkcellTask> tasks;
    std::vector<BoxObstacle> boxes;
    std::vector<CylinderObstacle> cylinders;
    std::vector<MeshObstacle> meshes;
    double resolution = 0.05;  // OctoMap voxel size for the primitives (and the planners' check step)
    // File field "geometry": the real shapes unless a file asks for "voxels".
    ObstacleGeometry geometry = ObstacleGeometry::Exact;
    std::optional<std::filesystem::path> octomapFile;  // real map (.bt/.ot), absolute after loading
    std::string family;                                // generator family, or "" for hand-written files

    // Depot = storage, tasks in order, 2D Euclidean costs between the points above them.
    Instance euclideanInstance() const;
    // Tip position above a node (0 = storage, i = task i) at travel height.
    Point3 travelPoint(int node) const;
    // Checks values, bounds and that the tool descends freely from travel height to every task
    // and to the storage past the primitive obstacles; InputError naming the file (or the
    // workcell) and the field, task or obstacle.
    void validate() const;
    // validate() without the descent check: a continued plan reports a task that a new obstacle
    // covers as infeasible, not as bad input (pipeline/Replan.h).
    void validateValues() const;
    void requireFreeDescents() const;  // InputError naming the obstacle and the task it covers
    // The first primitive obstacle the tool's body meets with its tip at `tip` ("box 'clamp 2'"),
    // or "" when none does (a sensed map's voxels are not named).
    std::string obstacleAt(const Point3& tip) const;
    // The file when known, else "workcell 'name'": how messages name this workcell.
    std::string describe() const;
};

// Whether an obstacle spanning [zMin, zMax] meets the tool's body at travel height: the ones that
// block a move at travel height. The others are passed over.
bool blocksTravel(const Workcell& workcell, double zMin, double zMax);

Workcell readWorkcellFile(const std::filesystem::path& path);  // throws InputError naming file and field
// The same from a parsed document; `file` names it in messages and anchors a relative map path.
Workcell workcellFromJson(const nlohmann::json& document, const std::filesystem::path& file);
void writeWorkcellFile(const std::filesystem::path& path, const Workcell& workcell);
std::string workcellToJsonText(const Workcell& workcell);  // also the cache-key source

}  // namespace gantryplan
