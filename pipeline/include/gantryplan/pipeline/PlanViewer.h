#pragma once
// The 3D plan viewer (plan.html, docs/viewer.md): one self-contained page that draws the
// workcell, its obstacles, the tasks coloured by tour, each tour's collision-free travel path and
// the tool moving along the trajectory, with three.js compiled into the binary. The scene is plain
// data filled from the domain objects, so the page knows nothing of how the plan was made.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/Solution.h"
#include "gantryplan/lowlevel/Trajectory.h"
#include "gantryplan/pipeline/PlanPicture.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

struct PlanViewVoxel {
    Point3 centre;
    double size = 0;  // edge, m (a pruned leaf of the map is larger than one cell)
};

struct PlanViewTask {
    int id = 0;  // 1..n, the node of the instance (a continued plan: the job's task id)
    Point3 position;
    int demandNails = 0;
    std::vector<int> tours;  // 0-based tours that deliver to it, in tour order (several: split)
    std::string state;       // a continued plan: "owed", "done" (before it) or "cancelled"; else ""
};

struct PlanViewTour {
    std::vector<Point3> path;  // travel polyline at travel height, storage to storage
    int nails = 0;
};

struct PlanViewSample {
    double time = 0;
    Point3 position;          // tool tip
    std::string segmentKind;  // travel | approach | retract | nail | refill
    int task = 0;             // the segment's node: 0 = storage; for travel its destination
    int tour = 0;             // 0-based
};

// A part drawn but not avoided (an element's members and boards on the table; its obstacles are
// among the boxes).
struct PlanViewSolid {
    std::string label;
    std::vector<Point3> outline;  // x, y; closed
    double zMin = 0, zMax = 0;
    bool board = false;
    bool highlighted = false;  // the boards being nailed
};

// A nail line: its nails, when each is shot and by which tour, and each pass along it.
struct PlanViewLine {
    std::string label;
    std::vector<Point3> nails;
    std::vector<double> shotTimes;  // per nail: s into the trajectory when its shot is done; -1: not in it
    std::vector<int> shotTours;     // per nail: the 0-based tour that shoots it (-1: none)
    struct Pass {
        int fromNail = 0, toNail = 0;  // 0-based along the line, in the direction nailed
        int tour = 0;
    };
    std::vector<Pass> passes;
};

struct PlanViewScene {
    std::string title;
    std::vector<std::string> legend;
    Point3 workspaceMin, workspaceMax;
    double travelHeight = 0;
    std::vector<BoxObstacle> boxes;
    std::vector<CylinderObstacle> cylinders;
    std::vector<MeshObstacle> meshes;              // drawn as their triangles (up to PlanViewLimits::maxMeshTriangles in all)
    std::vector<bool> addedBoxes, addedCylinders;  // a continued plan: the obstacles that appeared
    std::optional<Point3> toolStart;               // a continued plan: where the tool was
    std::vector<PlanViewVoxel> voxels;             // a real map's occupied cells in the workspace, primitives' cells left out
    int mapVoxelsInWorkspace = 0;                  // before the cap on `voxels`
    ToolShape tool;
    Point3 storage;
    std::vector<PlanViewTask> tasks;
    std::vector<PlanViewSolid> solids;  // an element's plan: what lies on the table
    std::vector<PlanViewLine> lines;    // an element's plan: its nail lines (they replace the task markers)
    std::vector<PlanViewTour> tours;
    std::vector<PlanViewSample> samples;  // by time; the page moves the tool linearly between them
    double duration = 0;                  // s
};

struct PlanViewLimits {
    double sampleSeconds = 0.1;    // trajectory sample interval, widened when...
    int maxSamples = 6000;         // ...a long plan would need more (the page stays small)
    int maxMeshTriangles = 50000;  // more than this in all: meshes are drawn as their bounding boxes
    int maxVoxels = 20000;         // map cells beyond this: those nearest the travel band are kept
};

// `map` is the workcell's occupancy map (buildOccupancyMap); its cells are drawn only for a
// workcell with a real map file, since primitives are drawn as solids.
// `tourPaths` holds each tour's polyline, storage to storage (tourPaths() in PlanPicture.h).
PlanViewScene planViewScene(const Workcell& workcell, const octomap::OcTree& map,
                            const std::vector<std::vector<Point3>>& tourPaths, const Solution& solution,
                            const Trajectory& trajectory, const std::string& title, const std::vector<std::string>& legend,
                            const PlanViewLimits& limits = {}, const PlanProgressView* progress = nullptr);

// The scene as the page reads it (positions rounded to 0.1 mm, times to 0.1 ms).
nlohmann::json planViewJson(const PlanViewScene& scene);

// The whole page: template, scene JSON, viewer script and three.js inlined (no network, no files).
std::string planHtml(const PlanViewScene& scene);

}  // namespace gantryplan
