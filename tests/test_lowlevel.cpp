#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "TestHelpers.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

using namespace gantryplan;

namespace {
// 4 m x 3 m workspace, box tool 0.1 x 0.1 x 0.4 m, travel height 0.5 m, voxels of 0.05 m.
Workcell emptyCell() {
    Workcell w;
    w.name = "test";
    w.workspaceMin = {0, 0, 0};
    w.workspaceMax = {4, 3, 2};
    w.storage = {0.2, 1.5, 0.2};
    w.travelHeight = 0.5;
    w.tool.kind = ToolShape::Kind::Box;
    w.tool.sizeX = w.tool.sizeY = 0.1;
    w.tool.height = 0.4;
    w.resolution = 0.05;
    w.tasks = {{{1.0, 1.5, 0.2}, 5}, {{3.0, 1.5, 0.2}, 5}};
    return w;
}

ToolCollisionChecker checkerFor(const Workcell& w) { return ToolCollisionChecker(buildOccupancyMap(w), w); }
}  // namespace

TEST(ToolCollision, BoxToolAgainstVoxelsByHand) {
    Workcell w = emptyCell();
    w.boxes.push_back({{2.0, 1.0, 0.0}, {2.1, 2.0, 1.5}, "wall"});  // voxels x in [2.0, 2.1]
    const ToolCollisionChecker c = checkerFor(w);
    // Tool half width 0.05: touching from the left when the tip is at x > 1.95.
    EXPECT_TRUE(c.isFree({1.94, 1.5, 0.5}));
    EXPECT_FALSE(c.isFree({1.97, 1.5, 0.5}));
    EXPECT_FALSE(c.isFree({2.05, 1.5, 0.5}));
    EXPECT_FALSE(c.isFree({2.13, 1.5, 0.5}));
    EXPECT_TRUE(c.isFree({2.16, 1.5, 0.5}));
    EXPECT_TRUE(c.isFree({2.05, 2.06, 0.5}));  // past the wall's end (y 2.0 + 0.05)
    EXPECT_TRUE(c.isFree({2.05, 1.5, 1.55}));  // tip above the wall's top
    EXPECT_FALSE(c.isFree({-0.01, 1.5, 0.5}));  // outside the workspace is never valid
    EXPECT_FALSE(c.isFree({1.0, 1.5, 2.01}));
}

TEST(ToolCollision, LowObstacleIsPassedOverAndEmptyMapIsFree) {
    Workcell w = emptyCell();
    w.boxes.push_back({{1.5, 1.0, 0.0}, {2.5, 2.0, 0.45}, "low stack"});  // top 0.45 < travel 0.5
    const ToolCollisionChecker c = checkerFor(w);
    EXPECT_TRUE(c.isFree({2.0, 1.5, 0.5}));
    EXPECT_FALSE(c.isFree({2.0, 1.5, 0.4}));  // the tool body would reach into it
    EXPECT_TRUE(c.isSegmentFree({0.5, 1.5, 0.5}, {3.5, 1.5, 0.5}, 0.01));
    const ToolCollisionChecker empty = checkerFor(emptyCell());  // no occupied voxel at all
    EXPECT_TRUE(empty.isFree({2.0, 1.5, 0.5}));
    EXPECT_TRUE(empty.isSegmentFree({0.1, 0.1, 0.5}, {3.9, 2.9, 0.5}, 0.01));
}

TEST(OctomapFiles, MissingOrCorruptFilesGiveClearErrors) {
    const auto dir = test::freshTempDir("octomap");
    EXPECT_THROW(loadOctomapFile(dir / "missing.bt"), InputError);
    std::ofstream(dir / "junk.bt") << "hello, not a map";
    try {
        loadOctomapFile(dir / "junk.bt");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("junk.bt"), std::string::npos);
    }
    std::ofstream(dir / "truncated.bt") << "# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.1\ndata\n";
    EXPECT_THROW(loadOctomapFile(dir / "truncated.bt"), InputError);
    const auto real = std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "environments/scenarios/maps/geb079.bt";
    const auto tree = loadOctomapFile(real);
    EXPECT_NEAR(tree->getResolution(), 0.08, 1e-9);
    EXPECT_GT(tree->size(), 1000u);
}

TEST(TravelPlanning, OneWallDetourMatchesTheAnalyticLength) {
    Workcell w = emptyCell();
    // Wall from y = 0 to 2.0 between the tasks; the tip must pass its end, grown by the tool.
    w.boxes.push_back({{1.9, 0.0, 0.0}, {2.1, 2.0, 1.5}, "wall"});
    w.tasks = {{{1.0, 1.0, 0.2}, 5}, {{3.0, 1.0, 0.2}, 5}};
    const auto map = buildOccupancyMap(w);
    const auto checker = std::make_shared<const ToolCollisionChecker>(map, w, 0.5 * PlannerSettings{}.resolvedStep(0.05));
    TravelPlanner planner(checker, w, PlannerSettings{});
    const PlannedPath p = planner.plan(w.travelPoint(1), w.travelPoint(2), 3);
    ASSERT_TRUE(p.found);
    EXPECT_FALSE(p.straight);
    // Corners of the grown wall: (1.85, 2.05) and (2.15, 2.05).
    const double analytic = std::hypot(0.85, 1.05) + 0.3 + std::hypot(0.85, 1.05);
    EXPECT_GE(p.length, analytic - 1e-6);
    EXPECT_LE(p.length, analytic * 1.02);  // the planning margin (1.25 cm) costs a little at the corners
    EXPECT_TRUE(ToolCollisionChecker(map, w).isPathFree(p.waypoints, 0.002));  // real tool, 2 mm re-check
}

TEST(CostMatrices, OpenWorkcellRrtStarEqualsEuclidean) {
    const Workcell w = WorkcellGenerator().generate(WorkcellFamily::Open, 123, 0);
    const PathCostMatrix m = RrtStarCostBuilder().build(w, {});
    const Instance e = w.euclideanInstance();
    for (int i = 0; i < m.nodes(); ++i)
        for (int j = 0; j < m.nodes(); ++j) EXPECT_NEAR(m.cost(i, j), e.cost(i, j), 1e-9);
    EXPECT_EQ(m.detourPairs(), 0);
}

TEST(CostMatrices, RrtStarAgreesWithOracleAndPathsRecheckFree) {
    const Workcell w = WorkcellGenerator().generate(WorkcellFamily::Mixed, 123, 0);
    const PathCostMatrix rrt = RrtStarCostBuilder().build(w, {});
    const PathCostMatrix oracle = OracleCostBuilder().build(w, {});
    const ToolCollisionChecker checker = checkerFor(w);
    double sum = 0;
    int pairs = 0, blocked = 0;
    const Instance e = w.euclideanInstance();
    for (int i = 0; i < rrt.nodes(); ++i)
        for (int j = i + 1; j < rrt.nodes(); ++j) {
            ASSERT_TRUE(std::isfinite(rrt.cost(i, j)));
            EXPECT_NEAR(rrt.cost(i, j), rrt.cost(j, i), 1e-12);
            EXPECT_GE(rrt.cost(i, j), e.cost(i, j) - 1e-9);
            // Independent re-check at 5 mm (not OMPL's motion validator).
            EXPECT_TRUE(checker.isPathFree(rrt.path(i, j), 0.005)) << i << "-" << j;
            EXPECT_NEAR(pathLength(rrt.path(i, j)), rrt.cost(i, j), 1e-6);
            sum += (rrt.cost(i, j) - oracle.cost(i, j)) / oracle.cost(i, j);
            blocked += oracle.cost(i, j) > e.cost(i, j) + 1e-9;
            ++pairs;
        }
    EXPECT_GT(blocked, 0);
    EXPECT_LT(std::fabs(sum / pairs), 0.01);  // mean agreement within 1 %
}

TEST(CostMatrices, RrtStarThreadsAPassageMillimetresWiderThanTheTool) {
    Workcell w = emptyCell();
    w.tool.sizeX = w.tool.sizeY = 0.12;  // grown by the 1.25 cm margin: 0.145 m wide
    // One wall across x = 2 with a 0.15 m gap at y 1.4..1.55 (5 mm of play) and open ends.
    w.boxes.push_back({{1.95, 0.3, 0.0}, {2.05, 1.4, 1.5}, "south wall"});
    w.boxes.push_back({{1.95, 1.55, 0.0}, {2.05, 2.7, 1.5}, "north wall"});
    w.tasks = {{{1.0, 1.0, 0.2}, 5}, {{3.0, 2.0, 0.2}, 5}};
    const PathCostMatrix oracle = OracleCostBuilder().build(w, {});
    // Through the gap about 2.26 m, around either end of the wall more than 3.3 m.
    ASSERT_LT(oracle.cost(1, 2), 2.3);
    const PathCostMatrix rrt = RrtStarCostBuilder().build(w, {});
    // Within 1 % either way: sampled checks with the margin-grown tool may graze a corner by less
    // than the margin, which the oracle's continuous geometry does not.
    EXPECT_NEAR(rrt.cost(1, 2), oracle.cost(1, 2), 0.01 * oracle.cost(1, 2));
    EXPECT_TRUE(checkerFor(w).isPathFree(rrt.path(1, 2), 0.002));  // the real tool, 2 mm re-check
}

TEST(CostMatrices, UnreachableTaskIsReportedByIdAndPosition) {
    Workcell w = emptyCell();
    // A closed ring of tall boxes around task 2 at (3.0, 1.5).
    w.boxes.push_back({{2.6, 1.1, 0}, {3.4, 1.2, 2}, "s"});
    w.boxes.push_back({{2.6, 1.8, 0}, {3.4, 1.9, 2}, "n"});
    w.boxes.push_back({{2.6, 1.1, 0}, {2.7, 1.9, 2}, "w"});
    w.boxes.push_back({{3.3, 1.1, 0}, {3.4, 1.9, 2}, "e"});
    PlannerSettings quick;
    quick.iterations = 300;
    quick.attempts = 1;
    CostMapOptions options;
    options.planner = quick;
    for (const auto* builder : std::vector<const CostMatrixBuilder*>{new RrtStarCostBuilder(), new OracleCostBuilder()}) {
        std::unique_ptr<const CostMatrixBuilder> owned(builder);
        try {
            builder->build(w, options);
            FAIL() << builder->name() << ": expected UnreachableTaskError";
        } catch (const UnreachableTaskError& e) {
            EXPECT_NE(std::string(e.what()).find("task 2 at (3, 1.5)"), std::string::npos) << e.what();
        }
    }
}

TEST(CostMatrices, DiskCacheReturnsTheSameMatrix) {
    const auto dir = test::freshTempDir("cache");
    const Workcell w = WorkcellGenerator().generate(WorkcellFamily::Stacks, 123, 1);
    const RrtStarCostBuilder builder;
    const PathCostMatrix first = buildCached(builder, w, {}, dir);
    const PathCostMatrix second = buildCached(builder, w, {}, dir);
    EXPECT_FALSE(first.fromCache);
    EXPECT_TRUE(second.fromCache);
    EXPECT_EQ(first.costs(), second.costs());
    EXPECT_EQ(first.paths().size(), second.paths().size());
    EXPECT_EQ(first.path(0, 5).size(), second.path(0, 5).size());
    CostMapOptions other;
    other.seed = 2;
    EXPECT_NE(costMatrixCacheKey(builder, w, {}), costMatrixCacheKey(builder, w, other));
}

TEST(WorkcellGenerator, ObstaclesStayClearAndEveryFamilyIsReachable) {
    const WorkcellGenerator gen;
    for (WorkcellFamily f : allWorkcellFamilies())
        for (int i = 0; i < 8; ++i) {
            const Workcell w = gen.generate(f, 7, i);
            const ToolCollisionChecker c = checkerFor(w);
            for (int node = 0; node <= static_cast<int>(w.tasks.size()); ++node)
                ASSERT_TRUE(c.isFree(w.travelPoint(node))) << w.name << " node " << node;
            const PathCostMatrix m = OracleCostBuilder().build(w, {});  // throws if a task is unreachable
            if (f == WorkcellFamily::Open) EXPECT_TRUE(w.boxes.empty() && w.cylinders.empty());
            else EXPECT_FALSE(w.boxes.empty() && w.cylinders.empty()) << w.name;
            EXPECT_EQ(m.nodes(), 19);
        }
}

TEST(WorkcellGenerator, BeamsForceLongDetoursBetweenTheHeaderRows) {
    const WorkcellGenerator gen;
    double ratioSum = 0;
    int blocked = 0;
    for (int i = 0; i < 8; ++i) {
        const Workcell w = gen.generate(WorkcellFamily::Beams, 7, i);
        const PathCostMatrix m = OracleCostBuilder().build(w, {});
        for (int a = 1; a < m.nodes(); ++a)
            for (int b = a + 1; b < m.nodes(); ++b) {
                const Point3 p = w.travelPoint(a), q = w.travelPoint(b);
                const double straight = std::hypot(p.x - q.x, p.y - q.y);
                if (m.cost(a, b) > straight * (1 + 1e-9)) ratioSum += m.cost(a, b) / straight, ++blocked;
            }
    }
    ASSERT_GT(blocked, 8 * 20);  // of 8 x 153 task pairs
    EXPECT_GT(ratioSum / blocked, 1.2);
}

TEST(WorkcellGenerator, NarrowGapsNearTheStorageAreRedrawn) {
    // Regression: the generator's reachability grid once ignored voxel snapping, and this draw
    // left the storage enclosed for the planners.
    const Workcell w = WorkcellGenerator().generate(WorkcellFamily::Mixed, 7921, 71);
    EXPECT_NO_THROW(OracleCostBuilder().build(w, {}));
}

TEST(WorkcellMap, TravelBlockingFootprintHoldsTallObstaclesOnly) {
    Workcell w = emptyCell();
    w.geometry = ObstacleGeometry::Voxels;  // the footprint of the voxels
    w.boxes.push_back({{2.0, 1.0, 0.0}, {2.1, 2.0, 1.5}, "wall"});
    w.boxes.push_back({{0.5, 0.5, 0.0}, {1.0, 1.0, 0.3}, "low stack"});  // under the travel height
    const auto cells = travelBlockingFootprint(*buildOccupancyMap(w), w);
    ASSERT_FALSE(cells.empty());
    for (const FootprintCell& c : cells) {
        EXPECT_GE(c.x, 2.0 - 0.05);
        EXPECT_LE(c.x, 2.1 + 0.05);
        EXPECT_GT(c.top, w.travelHeight);
    }
    EXPECT_NEAR(static_cast<double>(cells.size()), 2 * 20, 4);  // 2 x 20 voxel columns
}

TEST(ToolCollision, TravelPlaneCornersOfOneWallByHand) {
    Workcell w = emptyCell();
    w.geometry = ObstacleGeometry::Voxels;  // the corners of the wall's voxels
    w.boxes.push_back({{2.0, 1.0, 0.0}, {2.1, 2.0, 1.5}, "wall"});  // voxels x in [2.0, 2.1], y in [1.0, 2.0]
    const auto map = buildOccupancyMap(w);
    EXPECT_TRUE(ToolCollisionChecker(map, w).travelPlaneCorners(1e-3).empty());  // no travel plane
    const auto plane = ToolCollisionChecker(map, w, 0.01).withTravelPlane(w.travelHeight);
    // Box tool: half width 0.05 + margin 0.01 -> the four corners of [1.94, 2.16] x [0.94, 2.06], pushed 1 mm.
    auto corners = plane->travelPlaneCorners(1e-3);
    ASSERT_EQ(corners.size(), 4u);
    std::sort(corners.begin(), corners.end(), [](const Point3& a, const Point3& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    const double expected[4][2] = {{1.939, 0.939}, {1.939, 2.061}, {2.161, 0.939}, {2.161, 2.061}};
    for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(corners[k].x, expected[k][0], 1e-9);
        EXPECT_NEAR(corners[k].y, expected[k][1], 1e-9);
        EXPECT_NEAR(corners[k].z, w.travelHeight, 1e-12);
        EXPECT_TRUE(plane->isFree(corners[k]));
        // Just inside the corner, towards the wall, the tool collides: the corner is tight.
        EXPECT_FALSE(plane->isFree({corners[k].x + (corners[k].x < 2.05 ? 0.002 : -0.002),
                                    corners[k].y + (corners[k].y < 1.5 ? 0.002 : -0.002), w.travelHeight}));
    }
    // A cylinder tool adds the middle of each rounded corner: radius 0.06 at 45 degrees.
    w.tool.kind = ToolShape::Kind::Cylinder;
    w.tool.radius = 0.05;
    const auto round = ToolCollisionChecker(map, w, 0.01).withTravelPlane(w.travelHeight)->travelPlaneCorners(1e-3);
    ASSERT_EQ(round.size(), 8u);
    int diagonal = 0;
    for (const Point3& c : round)
        diagonal += std::abs(std::abs(c.x - (c.x < 2.05 ? 2.0 : 2.1)) - (0.06 / std::sqrt(2.0) + 1e-3)) < 1e-9;
    EXPECT_EQ(diagonal, 4);
}

TEST(ToolCollision, TravelPlaneAgreesWithFclEverywhere) {
    // Random tips at travel height on every shipped scene (the real map included), box and
    // cylinder tools, with and without margin: the grid answer must equal FCL's.
    Rng rng(5, 0);
    for (const char* name : {"clamps", "mixed", "beams", "stacks", "map-geb079"}) {
        Workcell w = readWorkcellFile(std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/scenarios/" + name + "-s123-000.json");
        for (int shape = 0; shape < 2; ++shape) {
            if (shape == 1) w.tool.kind = ToolShape::Kind::Cylinder, w.tool.radius = 0.07;
            const auto map = buildOccupancyMap(w);
            for (double margin : {0.0, 0.0125, 0.0375}) {
                const ToolCollisionChecker fcl(map, w, margin);
                const auto plane = fcl.withTravelPlane(w.travelHeight);
                int collisions = 0;
                for (int k = 0; k < 4000; ++k) {
                    const Point3 p{rng.uniformReal(w.workspaceMin.x - 0.1, w.workspaceMax.x + 0.1),
                                   rng.uniformReal(w.workspaceMin.y - 0.1, w.workspaceMax.y + 0.1), w.travelHeight};
                    const bool expected = fcl.isFree(p);
                    collisions += !expected;
                    ASSERT_EQ(plane->isFree(p), expected) << name << " shape " << shape << " margin " << margin << " at " << p.x << "," << p.y;
                }
                EXPECT_GT(collisions, 40) << name;  // the scenes do block the plane
                // Off the plane it is FCL again.
                const Point3 low{w.tasks[0].position.x, w.tasks[0].position.y, w.tasks[0].position.z};
                EXPECT_EQ(plane->isFree(low), fcl.isFree(low));
            }
        }
    }
}

TEST(WorkcellFiles, RoundTripAndBadFields) {
    const auto dir = test::freshTempDir("workcell");
    const Workcell w = WorkcellGenerator().generate(WorkcellFamily::Mixed, 123, 2);
    writeWorkcellFile(dir / "w.json", w);
    const Workcell back = readWorkcellFile(dir / "w.json");
    EXPECT_EQ(workcellToJsonText(back), workcellToJsonText(w));
    std::ofstream(dir / "bad.json") << "{\"schema\":\"gantryplan.workcell\",\"version\":1,\"workspace_m\":{\"min\":[0,0],\"max\":[1,1,1]}}";
    try {
        readWorkcellFile(dir / "bad.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("workspace_m.min"), std::string::npos) << e.what();
    }
}

TEST(WorkcellGenerator, EveryFamilyMeetsWallAndMultiFramesOfEverySize) {
    // Obstacles placed relative to any frame: every task clear of them and reachable, inside the
    // workspace, for walls, tables of several frames and a large floor cassette.
    std::vector<std::pair<std::string, FrameRules>> frames;
    for (FrameKind kind : {FrameKind::Wall, FrameKind::Multi, FrameKind::Floor}) {
        FrameRules r;
        r.kind = kind;
        if (kind == FrameKind::Floor) r.floor.crossJoists = 25, r.floor.blockingRows = 1;
        if (kind == FrameKind::Wall) r.wall.nogginRows = 1, r.wall.openings = 2, r.wall.lengthMin = 6, r.wall.lengthMax = 8;
        frames.push_back({toString(kind), r});
    }
    for (const auto& [label, frame] : frames) {
        WorkcellRules rules;
        rules.frame = frame;
        const WorkcellGenerator gen(rules);
        const Frame plan = FrameGenerator(frame).frame(7, 0);
        for (WorkcellFamily f : allWorkcellFamilies()) {
            const Workcell w = gen.generate(f, 7, 0);
            SCOPED_TRACE(w.name);
            EXPECT_EQ(w.name, WorkcellGenerator::name(f, frame.kind, 7, 0));
            ASSERT_EQ(w.tasks.size(), plan.tasks.size());
            for (const WorkcellTask& t : w.tasks)
                EXPECT_TRUE(t.position.x > 0 && t.position.x < w.workspaceMax.x && t.position.y > 0 && t.position.y < w.workspaceMax.y);
            const ToolCollisionChecker c = checkerFor(w);
            for (int node = 0; node <= static_cast<int>(w.tasks.size()); ++node)
                ASSERT_TRUE(c.isFree(w.travelPoint(node))) << "node " << node;
            EXPECT_NO_THROW(OracleCostBuilder().build(w, {}));  // throws if a task is unreachable
            if (f != WorkcellFamily::Open) {
                EXPECT_FALSE(w.boxes.empty() && w.cylinders.empty());
            }
        }
    }
}
