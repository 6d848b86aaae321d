#pragma once
// Plan-view SVG pictures like the paper's Fig. 3: workspace, obstacle footprints shaded by height
// (dashed when the tool passes over them), the frame outline, tasks sized by demand, the storage,
// each tour in its own colour along its real collision-free path, and a legend. Several panels
// side by side share one scale (compare's Euclidean vs path-cost sequencing).
#include <string>
#include <vector>

#include "costmap/PathCostMatrix.h"
#include "environments/Workcell.h"
#include "highlevel/Solution.h"

namespace gantryplan {

struct PlanPanel {
    std::string title;
    std::vector<std::vector<Point3>> tourPaths;  // one travel polyline per tour, storage to storage
    std::vector<std::string> legend;             // lines under the per-tour entries
};

// The travel polyline of every tour, along the matrix's cached paths.
std::vector<std::vector<Point3>> tourPaths(const PathCostMatrix& matrix, const Solution& solution);

std::string planSvg(const Workcell& workcell, const std::vector<PlanPanel>& panels);

// Text for SVG or HTML element content: <, > and & escaped.
std::string escapeMarkup(const std::string& text);

}  // namespace gantryplan
