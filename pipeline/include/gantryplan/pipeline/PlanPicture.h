#pragma once
// Plan-view SVG pictures like the paper's Fig. 3: workspace, obstacle footprints shaded by height
// (dashed when the tool passes over them), the frame outline, tasks sized by demand, the storage,
// each tour in its own colour along its real collision-free path, and a legend. Several panels
// side by side share one scale (compare's Euclidean vs path-cost sequencing).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

struct PlanPanel {
    std::string title;
    std::vector<std::vector<Point3>> tourPaths;  // one travel polyline per tour, storage to storage
    std::vector<std::string> legend;             // lines under the per-tour entries
};

// What a continued plan's pictures add (docs/replanning.md): the job's ids on its tasks, the work
// done before it and the tasks cancelled, the tool where it was, the obstacles that appeared.
struct PlanProgressView {
    std::vector<int> taskLabels;                                    // the label of workcell task i (its job id); <= 0: not drawn
    std::vector<std::pair<int, Point3>> doneTasks, cancelledTasks;  // job id, nailing point
    std::optional<Point3> tool;
    std::vector<BoxObstacle> addedBoxes;
    std::vector<CylinderObstacle> addedCylinders;
};

// The travel polyline of every tour, along the matrix's cached paths (a continued plan's first
// tour from its start).
std::vector<std::vector<Point3>> tourPaths(const PathCostMatrix& matrix, const Solution& solution);
// The same along a move table's moves (standoff point to standoff point, 3D).
std::vector<std::vector<Point3>> tourPaths(const MoveTable& moves, const Solution& solution);

std::string planSvg(const Workcell& workcell, const std::vector<PlanPanel>& panels, const PlanProgressView* progress = nullptr);

// Text for SVG or HTML element content: <, > and & escaped.
std::string escapeMarkup(const std::string& text);

}  // namespace gantryplan
