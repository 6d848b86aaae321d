// Geometry "exact": primitives checked as the real boxes and cylinders (ToolCollisionChecker),
// continuous segment decisions, and the oracle's tangent graph, against hand-computed geometry.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "ExactCells.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/costmap/LayeredMoveOracle.h"
#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

using namespace gantryplan;
using gantryplan::test::exactCell;

namespace {
// Two walls at x in [1.95, 2.05] across y in [0.5, 2.5], with a gap of `gap` centred on y = 1.5.
Workcell wallsWithGap(double gap) {
    Workcell w = exactCell();
    w.boxes.push_back({{1.95, 0.5, 0.0}, {2.05, 1.5 - gap / 2, 1.5}, "lower wall"});
    w.boxes.push_back({{1.95, 1.5 + gap / 2, 0.0}, {2.05, 2.5, 1.5}, "upper wall"});
    return w;
}

ToolCollisionChecker realTool(const Workcell& w) { return ToolCollisionChecker(buildOccupancyMap(w), w, 0.0); }

CostMapOptions seeded(int seed) {
    CostMapOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    return o;
}
}  // namespace

TEST(ExactGeometry, GapOneCentimetreWiderThanTheToolIsPassedStraight) {
    Workcell w = wallsWithGap(0.11);
    const Point3 a = w.travelPoint(1), b = w.travelPoint(2);
    EXPECT_TRUE(realTool(w).isSegmentFree(a, b, 0.025));
    EXPECT_NEAR(OracleCostBuilder().build(w, {}).cost(1, 2), 2.0, 1e-12);
    const PathCostMatrix rrt = RrtStarCostBuilder().build(w, seeded(1));
    EXPECT_NEAR(rrt.cost(1, 2), 2.0, 1e-12);
    EXPECT_EQ(rrt.path(1, 2).size(), 2u);
    // The same cell voxelised at 5 cm: the walls snap to 1.45 and 1.55, the gap closes to the
    // tool's width and the planners' margin closes it: the move goes around a wall's end.
    w.geometry = ObstacleGeometry::Voxels;
    EXPECT_FALSE(realTool(w).isSegmentFree(a, b, 0.025));
    EXPECT_GT(RrtStarCostBuilder().build(w, seeded(1)).cost(1, 2), 2.5);
    EXPECT_GT(OracleCostBuilder().build(w, {}).cost(1, 2), 2.5);
}

TEST(ExactGeometry, GapOneCentimetreNarrowerThanTheToolIsNotPassed) {
    const Workcell w = wallsWithGap(0.09);
    EXPECT_FALSE(realTool(w).isSegmentFree(w.travelPoint(1), w.travelPoint(2), 0.025));
    EXPECT_FALSE(realTool(w).withTravelPlane(w.travelHeight)->isFree({2.0, 1.5, 0.5}));
    // Around either wall's end, grown by the tool's half width: to (1.9, 2.55), along 0.2 m, down.
    const double detour = 2 * std::hypot(0.9, 1.05) + 0.2;
    EXPECT_NEAR(OracleCostBuilder().build(w, {}).cost(1, 2), detour, 1e-9);
    for (int seed = 1; seed <= 5; ++seed)
        EXPECT_NEAR(RrtStarCostBuilder().build(w, seeded(seed)).cost(1, 2), detour, 0.005 * detour) << "seed " << seed;
}

TEST(ExactGeometry, DetourAroundOneBoxHasItsHandComputedLength) {
    Workcell w = exactCell();
    w.boxes.push_back({{1.8, 1.0, 0.0}, {2.2, 2.0, 1.0}, "stack"});
    // The grown box spans x [1.75, 2.25], y [0.95, 2.05]: over its top corners.
    const double detour = 2 * std::hypot(0.75, 0.55) + 0.5;
    EXPECT_NEAR(OracleCostBuilder().build(w, {}).cost(1, 2), detour, 1e-9);
    for (int seed = 1; seed <= 5; ++seed)
        EXPECT_NEAR(RrtStarCostBuilder().build(w, seeded(seed)).cost(1, 2), detour, 0.005 * detour) << "seed " << seed;
}

TEST(ExactGeometry, DetourAroundACylinderIsTangentArcTangent) {
    Workcell w = exactCell();
    w.tool.kind = ToolShape::Kind::Cylinder;
    w.tool.radius = 0.05;
    w.cylinders.push_back({2.0, 1.5, 0.3, 0.0, 1.0, "column"});
    // Tool and column together: a disc of R = 0.35 centred between the tasks, d = 1 from each.
    const double R = 0.35, d = 1.0;
    const double detour = 2 * std::sqrt(d * d - R * R) + R * (M_PI - 2 * std::acos(R / d));
    const PathCostMatrix oracle = OracleCostBuilder().build(w, {});
    EXPECT_NEAR(oracle.cost(1, 2), detour, 1e-4 * detour);
    EXPECT_GE(oracle.cost(1, 2), detour - 1e-12);  // the followed polyline circumscribes the arc
    EXPECT_TRUE(realTool(w).isPathFree(oracle.path(1, 2), 0.001));
    for (int seed = 1; seed <= 5; ++seed)
        EXPECT_NEAR(RrtStarCostBuilder().build(w, seeded(seed)).cost(1, 2), detour, 0.005 * detour) << "seed " << seed;
}

TEST(ExactGeometry, BoxToolAgainstACylinderMeetsARoundedRectangle) {
    Workcell w = exactCell();
    w.cylinders.push_back({2.0, 1.5, 0.2, 0.0, 1.0, "column"});
    const auto c = realTool(w).withTravelPlane(w.travelHeight);
    // The tool's corner (2.05 + .., 1.55 + ..) meets the disc along the diagonal at 0.2 m.
    const double diagonal = 0.2 / std::sqrt(2.0);
    EXPECT_TRUE(c->isFree({2.05 + diagonal + 0.001, 1.55 + diagonal + 0.001, 0.5}));
    EXPECT_FALSE(c->isFree({2.05 + diagonal - 0.001, 1.55 + diagonal - 0.001, 0.5}));
    EXPECT_TRUE(c->isFree({2.0, 1.5 + 0.05 + 0.2 + 0.001, 0.5}));  // side on: the tool's half width + radius
    EXPECT_FALSE(c->isFree({2.0, 1.5 + 0.05 + 0.2 - 0.001, 0.5}));
    EXPECT_TRUE(c->isFree({2.0, 1.5, 1.001}));  // above the column's top
    // A segment passing the rounded corner 1 mm inside it, although both ends are free.
    const double inside = 0.05 + 0.2 - 0.001;
    EXPECT_FALSE(c->isSegmentFree({2.0 - 1, 1.5 + inside, 0.5}, {2.0 + 1, 1.5 + inside, 0.5}, 0.025));
    EXPECT_TRUE(c->isSegmentFree({2.0 - 1, 1.5 + inside + 0.002, 0.5}, {2.0 + 1, 1.5 + inside + 0.002, 0.5}, 0.025));
    // Corner samples: pushed out of every grown footprint, and near it.
    const std::vector<Point3> corners = c->travelPlaneCorners(1e-3);
    ASSERT_FALSE(corners.empty());
    for (const Point3& p : corners) {
        EXPECT_TRUE(c->isFree(p));
        const double dx = std::max(std::fabs(p.x - 2.0) - 0.05, 0.0), dy = std::max(std::fabs(p.y - 1.5) - 0.05, 0.0);
        EXPECT_LT(std::hypot(dx, dy), 0.2 + 0.002);
    }
}

TEST(ExactGeometry, ExactCheckerAgreesWithFclPrimitivesAtOtherHeights) {
    for (const ToolShape::Kind kind : {ToolShape::Kind::Box, ToolShape::Kind::Cylinder}) {
        Workcell w = exactCell();
        w.tool.kind = kind;
        w.tool.sizeX = 0.12, w.tool.sizeY = 0.08, w.tool.radius = 0.07;
        w.boxes.push_back({{1.0, 0.8, 0.0}, {1.6, 1.2, 0.9}, "low"});
        w.boxes.push_back({{2.2, 1.6, 0.3}, {2.5, 2.6, 1.6}, "shelf"});
        w.cylinders.push_back({3.0, 1.0, 0.25, 0.0, 1.2, "column"});
        w.cylinders.push_back({1.5, 2.2, 0.15, 0.7, 1.9, "hanging"});
        const ToolCollisionChecker checker = realTool(w);
        std::shared_ptr<fcl::CollisionGeometry<double>> tool;
        if (kind == ToolShape::Kind::Box) tool = std::make_shared<fcl::Box<double>>(w.tool.sizeX, w.tool.sizeY, w.tool.height);
        else tool = std::make_shared<fcl::Cylinder<double>>(w.tool.radius, w.tool.height);
        std::vector<std::unique_ptr<fcl::CollisionObject<double>>> obstacles;
        auto place = [&](std::shared_ptr<fcl::CollisionGeometry<double>> shape, double x, double y, double z) {
            fcl::Transform3<double> pose = fcl::Transform3<double>::Identity();
            pose.translation() = fcl::Vector3<double>(x, y, z);
            obstacles.push_back(std::make_unique<fcl::CollisionObject<double>>(std::move(shape), pose));
        };
        for (const BoxObstacle& b : w.boxes)
            place(std::make_shared<fcl::Box<double>>(b.max.x - b.min.x, b.max.y - b.min.y, b.max.z - b.min.z), 0.5 * (b.min.x + b.max.x),
                  0.5 * (b.min.y + b.max.y), 0.5 * (b.min.z + b.max.z));
        for (const CylinderObstacle& c : w.cylinders)
            place(std::make_shared<fcl::Cylinder<double>>(c.radius, c.zMax - c.zMin), c.x, c.y, 0.5 * (c.zMin + c.zMax));
        Rng rng(2024);
        int collisions = 0;
        for (int k = 0; k < 4000; ++k) {
            const Point3 tip{rng.uniformReal(0.5, 3.5), rng.uniformReal(0.4, 2.9), rng.uniformReal(0.0, 1.9)};
            fcl::Transform3<double> pose = fcl::Transform3<double>::Identity();
            pose.translation() = fcl::Vector3<double>(tip.x, tip.y, tip.z + w.tool.height / 2);
            const fcl::CollisionObject<double> toolObject(tool, pose);
            bool fclHit = false;
            for (const auto& o : obstacles) {
                fcl::CollisionRequest<double> request;
                fcl::CollisionResult<double> result;
                fcl::collide(&toolObject, o.get(), request, result);
                fclHit = fclHit || result.isCollision();
            }
            collisions += fclHit;
            EXPECT_EQ(checker.isFree(tip), !fclHit) << "tip (" << tip.x << ", " << tip.y << ", " << tip.z << ")";
        }
        EXPECT_GT(collisions, 200);  // the poses do reach the obstacles
    }
}

TEST(ExactGeometry, ContinuousSegmentsAreNeverFreerThanDenseSamples) {
    Workcell w = exactCell();
    w.tool.kind = ToolShape::Kind::Cylinder;
    w.boxes.push_back({{1.0, 0.8, 0.0}, {1.6, 1.2, 0.9}, "stack"});
    w.cylinders.push_back({3.0, 1.0, 0.25, 0.0, 1.2, "column"});
    w.cylinders.push_back({2.2, 2.0, 0.1, 0.6, 1.0, "hanging"});
    const auto checker = realTool(w).withTravelPlane(w.travelHeight);
    Rng rng(7);
    int free = 0, blocked = 0;
    for (int k = 0; k < 600; ++k) {
        Point3 a{rng.uniformReal(0.1, 3.9), rng.uniformReal(0.1, 2.9), 0.5}, b{rng.uniformReal(0.1, 3.9), rng.uniformReal(0.1, 2.9), 0.5};
        if (k % 3 == 1) a.z = b.z = rng.uniformReal(0.0, 1.5);  // level, off the travel plane
        if (k % 3 == 2) b = {a.x, a.y, rng.uniformReal(0.0, 1.5)};  // vertical
        const bool exact = checker->isSegmentFree(a, b, 0.025);
        bool sampled = true;
        for (int s = 0; s <= 20000 && sampled; ++s) {
            const double t = s / 20000.0;
            sampled = checker->isFree({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)});
        }
        if (exact) {
            EXPECT_TRUE(sampled) << k;
        }
        (exact ? free : blocked) += 1;
    }
    EXPECT_GT(free, 50);
    EXPECT_GT(blocked, 50);
}

TEST(ExactGeometry, PrimitivesAreNotVoxelisedUnlessAskedAndTheFieldIsWrittenOnlyForVoxels) {
    Workcell w = wallsWithGap(0.11);
    EXPECT_EQ(Workcell{}.geometry, ObstacleGeometry::Exact);
    EXPECT_EQ(WorkcellGenerator().generate(WorkcellFamily::Mixed, 123, 0).geometry, ObstacleGeometry::Exact);
    auto occupiedVoxels = [](const Workcell& cell) {
        const auto map = buildOccupancyMap(cell);
        int occupied = 0;
        for (auto it = map->begin_leafs(); it != map->end_leafs(); ++it) occupied += map->isNodeOccupied(*it);
        return occupied;
    };
    EXPECT_EQ(occupiedVoxels(w), 0);
    const std::string exactText = workcellToJsonText(w);
    EXPECT_EQ(exactText.find("geometry"), std::string::npos);
    EXPECT_EQ(workcellFromJson(nlohmann::json::parse(exactText), "cell.json").geometry, ObstacleGeometry::Exact);
    w.geometry = ObstacleGeometry::Voxels;
    EXPECT_GT(occupiedVoxels(w), 0);
    const std::string voxelText = workcellToJsonText(w);
    EXPECT_NE(voxelText.find("\"geometry\": \"voxels\""), std::string::npos);
    EXPECT_EQ(workcellFromJson(nlohmann::json::parse(voxelText), "cell.json").geometry, ObstacleGeometry::Voxels);
}

TEST(ExactGeometry, AnUnknownGeometryIsRefusedNamingTheFileAndField) {
    nlohmann::json doc = nlohmann::json::parse(workcellToJsonText(exactCell()));
    doc["geometry"] = "exakt";
    try {
        workcellFromJson(doc, "cells/bad.json");
        FAIL() << "accepted geometry 'exakt'";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("cells/bad.json"), std::string::npos) << message;
        EXPECT_NE(message.find("field 'geometry'"), std::string::npos) << message;
        EXPECT_NE(message.find("exakt"), std::string::npos) << message;
    }
    doc["geometry"] = 3;
    EXPECT_THROW(workcellFromJson(doc, "cells/bad.json"), InputError);
}

TEST(ExactGeometry, RrtStarThreadsAGapThreeMillimetresWiderThanTheToolAtTheDefaultStep) {
    // Tasks off the gap's line: the shortest move bends through the 0.103 m gap. The tree's edges
    // are decided continuously for the real tool, so the default 2.5 cm check step does not close it.
    Workcell w = wallsWithGap(0.103);
    w.tasks = {{{1.0, 1.2, 0.2}, 5}, {{3.0, 1.8, 0.2}, 5}};
    const PathCostMatrix oracle = OracleCostBuilder().build(w, {});
    ASSERT_LT(oracle.cost(1, 2), 2.3);  // through the gap; around a wall's end is longer than 2.6 m
    for (int seed = 1; seed <= 5; ++seed) {
        const PathCostMatrix rrt = RrtStarCostBuilder().build(w, seeded(seed));
        EXPECT_NEAR(rrt.cost(1, 2), oracle.cost(1, 2), 0.005 * oracle.cost(1, 2)) << "seed " << seed;
        EXPECT_TRUE(realTool(w).isPathFree(rrt.path(1, 2), 1e-3)) << "seed " << seed;
    }
}

TEST(ExactGeometry, RrtStarWithTheCornerRoadmapMatchesTheOracleOnEveryPair) {
    // A wall with slots 5 mm, 1 cm and 3 cm wider than a cylinder tool, and two columns: the
    // cases where RRT* alone took another side or missed a slot (docs/benchmarks.md).
    Workcell w = exactCell();
    w.tool.kind = ToolShape::Kind::Cylinder;
    w.tool.radius = 0.06;
    w.tasks.clear();
    for (const double x : {0.6, 1.2, 2.8, 3.4})
        for (const double y : {0.5, 1.5, 2.5}) w.tasks.push_back({{x, y, 0.2}, 5});
    double y = 0.3;
    const double centres[] = {0.9, 1.5, 2.1}, extras[] = {0.005, 0.01, 0.03};
    for (int k = 0; k < 3; ++k) {
        const double half = 0.5 * (0.12 + extras[k]);
        w.boxes.push_back({{1.93, y, 0}, {2.07, centres[k] - half, 1.2}, "wall"});
        y = centres[k] + half;
    }
    w.boxes.push_back({{1.93, y, 0}, {2.07, 2.7, 1.2}, "wall end"});
    w.cylinders = {{1.0, 2.0, 0.2, 0, 1.5, "column"}, {3.0, 1.0, 0.15, 0, 1.5, "post"}};
    const PathCostMatrix oracle = OracleCostBuilder().build(w, {});
    const PathCostMatrix rrt = RrtStarCostBuilder().build(w, seeded(1));
    const ToolCollisionChecker tool = realTool(w);
    int detours = 0;
    for (int i = 0; i < oracle.nodes(); ++i)
        for (int j = i + 1; j < oracle.nodes(); ++j) {
            detours += oracle.cost(i, j) > euclideanDistance(w.travelPoint(i), w.travelPoint(j)) + 1e-6;
            EXPECT_GE(rrt.cost(i, j), oracle.cost(i, j) - 1e-6) << i << "-" << j << ": shorter than the geodesic";
            EXPECT_LE(rrt.cost(i, j), oracle.cost(i, j) * 1.005) << i << "-" << j;
            EXPECT_TRUE(tool.isPathFree(rrt.path(i, j), 1e-3)) << i << "-" << j;
        }
    EXPECT_GT(detours, 30);
}

TEST(ExactGeometry, LayeredOracleLiftsOverALowRailByHandAndTheMoveTableMatchesIt) {
    // Tasks 1 (1, 1.5) and 2 (3, 1.5) either side of a rail 0.4 m high across the whole table:
    // over it, the shortest layered move is 2 x (0.4 - standoff height) + 2 m.
    Workcell w = exactCell();
    w.boxes.push_back({{1.95, 0.0, 0.0}, {2.05, 3.0, 0.4}, "rail"});
    w.cylinders.push_back({3.0, 0.6, 0.2, 0.0, 1.5, "column"});
    const CostMapOptions o = seeded(1);
    const PathCostMatrix matrix = RrtStarCostBuilder().build(w, o);
    MotionSettings motion;
    motion.threeD = true;
    const auto moves = buildMoveTable(w, buildOccupancyMap(w), matrix, motion, StitchSettings{}, o);
    const MoveTable& table = *moves;
    std::vector<Point3> standoff;  // a node's move to itself is its standoff point
    for (int i = 0; i < 3; ++i) standoff.push_back(table.move(i, i).waypoints.front());
    const LayeredMoves oracle = layeredMoveOracle(w, standoff);
    const double s = standoff[1].z;
    EXPECT_NEAR(oracle.length[1][2], 2 * (0.4 - s) + 2.0, 1e-9);
    EXPECT_NEAR(oracle.height[1][2], 0.4, 1e-12);
    // The storage (0.2, 0.2) to task 1, on the same side: straight at the standoff height.
    EXPECT_NEAR(oracle.height[0][1], s, 1e-12);
    EXPECT_NEAR(oracle.length[0][1], euclideanDistance(standoff[0], standoff[1]), 1e-9);
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
            EXPECT_GE(table.cost(i, j), oracle.length[i][j] - 1e-6) << i << "-" << j;
            EXPECT_LE(table.cost(i, j), oracle.length[i][j] * 1.005) << i << "-" << j;
        }
    EXPECT_EQ(table.move(1, 2).shape, MoveShape::Hop);
    Workcell voxels = w;
    voxels.geometry = ObstacleGeometry::Voxels;
    EXPECT_THROW(layeredMoveOracle(voxels, standoff), InputError);
}

TEST(ExactGeometry, TheClearanceClosesAGapNarrowerThanTheToolAndTwiceIt) {
    // 3 mm wider than the tool: threaded with no clearance; with 5 mm each side it is closed, and
    // every planner goes around a wall's end on paths that keep the clearance.
    const Workcell w = wallsWithGap(0.103);
    CostMapOptions kept;
    kept.clearance = 0.005;
    EXPECT_NEAR(OracleCostBuilder().build(w, {}).cost(1, 2), 2.0, 1e-12);
    const PathCostMatrix oracle = OracleCostBuilder().build(w, kept);
    EXPECT_GT(oracle.cost(1, 2), 2.6);
    const ToolCollisionChecker grown(buildOccupancyMap(w), w, 0.0049, 0.0049);
    EXPECT_TRUE(grown.isPathFree(oracle.path(1, 2), 1e-3));
    kept.seed = 1;
    const PathCostMatrix rrt = RrtStarCostBuilder().build(w, kept);
    EXPECT_NEAR(rrt.cost(1, 2), oracle.cost(1, 2), 0.005 * oracle.cost(1, 2));
    EXPECT_TRUE(grown.isPathFree(rrt.path(1, 2), 1e-3));
}
