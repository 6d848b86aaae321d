// How far RRT* cost matrices are from the true geodesic, voxel vs exact geometry
// (docs/benchmarks.md, "Exact geometry"). The reference is the exact oracle on the real geometry
// (tangent graph; hand-checked in tests/test_exact_geometry.cpp). Check cells: boxes with gaps a
// few millimetres to a few centimetres wider than the tool, and cylinders. Then the build time of
// the shipped scenes' RRT* matrices in both modes. Mode "meshes": the exact cell with every box
// given as a triangle mesh instead (cylinders stay), against the same reference.
//   geometry_accuracy [exact resolution_m (0.05)] [exact check step m (0: half the resolution)] [scenario files...]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/LayeredMoveOracle.h"
#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/environments/TriangleMesh.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

using namespace gantryplan;

namespace {
Workcell baseCell(const std::string& name) {
    Workcell w;
    w.name = name;
    w.workspaceMin = {0, 0, 0};
    w.workspaceMax = {4, 3, 2};
    w.storage = {0.2, 0.2, 0.2};
    w.travelHeight = 0.5;
    w.tool.kind = ToolShape::Kind::Box;
    w.tool.sizeX = w.tool.sizeY = 0.12;
    w.tool.height = 0.5;
    for (const double x : {0.6, 1.2, 2.8, 3.4})
        for (const double y : {0.5, 1.5, 2.5}) w.tasks.push_back({{x, y, 0.2}, 5});
    return w;
}

// A wall across x = 2 with gaps `extra` wider than the tool (from y = 0.3 to 2.7: around its ends too).
void addSlottedWall(Workcell& w, double toolWidth, const std::vector<double>& extras) {
    const double gapCentres[] = {0.9, 1.5, 2.1};
    double y = 0.3;
    for (size_t k = 0; k < extras.size(); ++k) {
        const double half = 0.5 * (toolWidth + extras[k]);
        w.boxes.push_back({{1.93, y, 0}, {2.07, gapCentres[k] - half, 1.2}, "wall " + std::to_string(k)});
        y = gapCentres[k] + half;
    }
    w.boxes.push_back({{1.93, y, 0}, {2.07, 2.7, 1.2}, "wall end"});
}

std::vector<Workcell> checkCells() {
    std::vector<Workcell> cells;
    Workcell slots = baseCell("slots");  // box tool, gaps +3 mm, +8 mm, +2 cm
    addSlottedWall(slots, 0.12, {0.003, 0.008, 0.02});
    cells.push_back(slots);
    Workcell columns = baseCell("columns");  // box tool among cylinders
    columns.cylinders = {{2.0, 0.9, 0.25, 0, 1.5, "c1"}, {2.0, 1.75, 0.17, 0, 1.5, "c2"}, {1.6, 2.3, 0.12, 0, 1.5, "c3"},
                         {2.4, 2.4, 0.1, 0, 1.5, "c4"}};
    cells.push_back(columns);
    Workcell round = baseCell("round-tool");  // cylinder tool, box gaps +5 mm, +1 cm, +3 cm
    round.tool.kind = ToolShape::Kind::Cylinder;
    round.tool.radius = 0.06;
    addSlottedWall(round, 0.12, {0.005, 0.01, 0.03});
    cells.push_back(round);
    Workcell mixed = baseCell("mixed");  // boxes and cylinders, gaps of a few mm to cm
    mixed.boxes = {{{1.5, 0.8, 0}, {2.0, 1.3, 1.0}, "stack"}, {{2.0 + 0.12 + 0.006, 0.6, 0}, {2.4, 1.4, 1.0}, "stack 2"},
                   {{1.2, 1.9, 0}, {1.7, 2.2, 0.4}, "low"}};
    mixed.cylinders = {{2.0, 2.0, 0.3, 0, 1.2, "column"}, {2.0 + 0.3 + 0.12 + 0.015 + 0.15, 2.1, 0.15, 0, 1.2, "post"}};
    cells.push_back(mixed);
    return cells;
}

// Obstacles of several heights for 3D moves: a low rail across the table (passed over at the
// travel height, lifted over low), a tall post, low crates.
Workcell heightsCell() {
    Workcell w = baseCell("heights");
    w.boxes = {{{1.93, 0.3, 0}, {2.07, 2.7, 0.4}, "low rail"}, {{0.85, 0.95, 0}, {0.95, 1.05, 1.5}, "post"},
               {{2.95, 1.9, 0}, {3.25, 2.1, 0.3}, "crate"}, {{3.05, 0.9, 0}, {3.25, 1.1, 0.8}, "stack"}};
    w.cylinders = {{1.5, 2.0, 0.15, 0, 1.5, "column"}};
    return w;
}

struct Errors {
    double sum = 0, max = 0;
    int count = 0, over = 0;  // over: pairs more than 0.5 % above the reference
};
}  // namespace

int main(int argc, char** argv) {
    const double exactResolution = argc > 1 ? std::atof(argv[1]) : 0.05;
    const double exactStep = argc > 2 ? std::atof(argv[2]) : 0.0;
    std::printf("cell        mode    blocked  mean %%   max %%   pairs>0.5%%  build s (seeds 1-5)\n");
    for (Workcell w : checkCells()) {
        Workcell exact = w;
        exact.geometry = ObstacleGeometry::Exact;
        exact.resolution = exactResolution;
        w.geometry = ObstacleGeometry::Voxels;  // the cell's own mode is the default, exact
        w.resolution = 0.05;
        const PathCostMatrix reference = OracleCostBuilder().build(exact, {});
        const int n = reference.nodes();
        // Cross-check: every reference path is free for the real tool (exact continuous checks).
        const ToolCollisionChecker realTool(buildOccupancyMap(exact), exact, 0.0);
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                if (!realTool.isPathFree(reference.path(i, j), 1e-3)) std::printf("  %s: reference path %d-%d is NOT free\n", w.name.c_str(), i, j);
        Workcell meshes = exact;
        meshes.boxes.clear();
        for (const BoxObstacle& b : exact.boxes) meshes.meshes.push_back(meshOfBox(b));
        for (const Workcell* cell : {&w, &exact, &meshes}) {
            if (cell == &meshes && meshes.meshes.empty()) continue;
            Errors e;
            double seconds = 0;
            int blocked = 0;
            for (int seed = 1; seed <= 5; ++seed) {
                CostMapOptions o;
                o.seed = static_cast<std::uint64_t>(seed);
                o.threads = 1;
                if (cell != &w) o.planner.checkStep = exactStep;
                const PathCostMatrix m = RrtStarCostBuilder().build(*cell, o);
                seconds += m.seconds;
                blocked = 0;
                for (int i = 0; i < n; ++i)
                    for (int j = i + 1; j < n; ++j) {
                        const Point3 a = w.travelPoint(i), b = w.travelPoint(j);
                        if (reference.cost(i, j) <= std::hypot(a.x - b.x, a.y - b.y) + 1e-9) continue;
                        ++blocked;
                        const double rel = (m.cost(i, j) - reference.cost(i, j)) / reference.cost(i, j);
                        e.sum += rel, e.max = std::max(e.max, std::fabs(rel)), ++e.count;
                        e.over += std::fabs(rel) > 0.005;
                        if (std::getenv("GEOMETRY_ACCURACY_VERBOSE") && std::fabs(rel) > 0.02)
                            std::printf("  %s seed %d pair %d-%d: %.4f vs reference %.4f (%zu points)\n", cell->name.c_str(), seed, i, j,
                                        m.cost(i, j), reference.cost(i, j), m.path(i, j).size());
                    }
            }
            std::printf("%-11s %-7s %7d  %6.3f  %6.3f  %10d  %6.2f\n", w.name.c_str(), cell == &w ? "voxels" : cell == &exact ? "exact" : "meshes", blocked,
                        100 * e.sum / std::max(1, e.count), 100 * e.max, e.over, seconds);
        }
    }
    // 3D moves (distance objective, no blending) on exact geometry: the move table's entries
    // against the layered oracle, both closed under chains through other nodes.
    std::printf("\n3D moves    pairs  mean %%   max %%   pairs>0.5%%  (move table vs layered oracle, distance, exact geometry)\n");
    std::vector<Workcell> cells3d = checkCells();
    cells3d.push_back(heightsCell());
    for (Workcell w : cells3d) {
        w.geometry = ObstacleGeometry::Exact;
        w.resolution = exactResolution;
        CostMapOptions o;
        o.seed = 1;
        o.threads = 1;
        const PathCostMatrix matrix = RrtStarCostBuilder().build(w, o);
        MotionSettings motion;
        motion.threeD = true;
        const auto table = buildMoveTable(w, buildOccupancyMap(w), matrix, motion, StitchSettings{}, o);
        const int n = table->nodes();
        std::vector<Point3> standoff;  // a node's move to itself is its standoff point
        for (int i = 0; i < n; ++i) standoff.push_back(table->move(i, i).waypoints.front());
        LayeredMoves oracle = layeredMoveOracle(w, standoff);
        for (int k = 0; k < n; ++k)
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) oracle.length[i][j] = std::min(oracle.length[i][j], oracle.length[i][k] + oracle.length[k][j]);
        Errors e;
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                const double rel = (table->cost(i, j) - oracle.length[i][j]) / oracle.length[i][j];
                e.sum += rel, e.max = std::max(e.max, std::fabs(rel)), ++e.count, e.over += std::fabs(rel) > 0.005;
                if (std::getenv("GEOMETRY_ACCURACY_VERBOSE") && std::fabs(rel) > 0.005)
                    std::printf("  %s pair %d-%d: %s %.4f vs layered %.4f (layer %.3f m)\n", w.name.c_str(), i, j,
                                toString(table->move(i, j).shape).c_str(), table->cost(i, j), oracle.length[i][j], oracle.height[i][j]);
            }
        std::printf("%-11s %5d  %6.3f  %6.3f  %10d   %s\n", w.name.c_str(), e.count, 100 * e.sum / std::max(1, e.count), 100 * e.max,
                    e.over, table->shapeSummary().c_str());
    }
    for (int k = 3; k < argc; ++k) {
        Workcell w = readWorkcellFile(argv[k]);
        for (const ObstacleGeometry g : {ObstacleGeometry::Voxels, ObstacleGeometry::Exact}) {
            w.geometry = g;
            CostMapOptions o;
            o.threads = 1;
            const PathCostMatrix m = RrtStarCostBuilder().build(w, o);
            std::printf("%s %s: %.2f s\n", w.name.c_str(), g == ObstacleGeometry::Exact ? "exact" : "voxels", m.seconds);
        }
    }
}
