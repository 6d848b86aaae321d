#pragma once
// The small exact-geometry workcell the geometry tests build on (test_exact_geometry.cpp,
// test_meshes.cpp).
#include "gantryplan/environments/Workcell.h"

namespace gantryplan::test {

// 4 m x 3 m workspace, box tool 0.1 x 0.1 x 0.4 m, travel height 0.5 m, tasks at (1, 1.5) and
// (3, 1.5), the storage at (0.2, 0.2).
inline Workcell exactCell(double resolution = 0.05) {
    Workcell w;
    w.name = "exact";
    w.workspaceMin = {0, 0, 0};
    w.workspaceMax = {4, 3, 2};
    w.storage = {0.2, 0.2, 0.2};
    w.travelHeight = 0.5;
    w.tool.kind = ToolShape::Kind::Box;
    w.tool.sizeX = w.tool.sizeY = 0.1;
    w.tool.height = 0.4;
    w.resolution = resolution;
    w.geometry = ObstacleGeometry::Exact;
    w.tasks = {{{1.0, 1.5, 0.2}, 5}, {{3.0, 1.5, 0.2}, 5}};
    return w;
}

}  // namespace gantryplan::test
