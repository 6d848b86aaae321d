// Moves in 3D (direct, hop, lift, around), blended time parameterisation, and the time objective.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "PlanFixture.h"
#include "TestHelpers.h"
#include "TourHelpers.h"
#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/lowlevel/BlendedMove.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"
#include "gantryplan/lowlevel/TrajectoryValidator.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Plan.h"
#include "gantryplan/pipeline/PlanFiles.h"
#include "gantryplan/pipeline/Replan.h"

using namespace gantryplan;

namespace {
double dist(const Point3& a, const Point3& b) { return std::sqrt(std::pow(a.x - b.x, 2) + std::pow(a.y - b.y, 2) + std::pow(a.z - b.z, 2)); }

// Distance from p to the polyline.
double distanceToPolyline(const Point3& p, const std::vector<Point3>& line) {
    double best = 1e300;
    for (size_t k = 1; k < line.size(); ++k) {
        const Point3 &a = line[k - 1], &b = line[k];
        const Point3 ab{b.x - a.x, b.y - a.y, b.z - a.z};
        const double len2 = ab.x * ab.x + ab.y * ab.y + ab.z * ab.z;
        const double t = std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y + (p.z - a.z) * ab.z) / len2, 0.0, 1.0);
        best = std::min(best, dist(p, Point3{a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z}));
    }
    return best;
}

Trajectory asTrajectory(const std::vector<Point3>& line, const BlendedMove& move, double tolerance) {
    Trajectory t(line.front());
    t.appendBlendedMove(SegmentKind::Travel, 1, 0, move, tolerance);
    return t;
}

// Two rows of tasks either side of one box obstacle (a low rail or a tall post), storage in front.
Workcell twoRows(const BoxObstacle& between) {
    Workcell w;
    w.name = "two-rows";
    w.workspaceMin = {0, 0, 0};
    w.workspaceMax = {4, 4, 2};
    w.storage = {2.0, 0.3, 0.2};
    w.travelHeight = 0.6;
    w.capacityNails = 30;
    for (const double y : {1.2, 2.8})
        for (int i = 0; i < 3; ++i) w.tasks.push_back({Point3{1.4 + 0.6 * i, y, 0.2}, 4});
    w.boxes.push_back(between);
    w.validate();
    return w;
}

struct Table {
    Workcell cell;
    PathCostMatrix matrix;
    std::shared_ptr<MoveShaper> shaper;
    std::shared_ptr<MoveTable> table;
};

Table tableFor(const Workcell& w, MotionSettings settings, const AxisLimits& limits = {}) {
    PathCostMatrix matrix = OracleCostBuilder().build(w, {});
    const auto map = buildOccupancyMap(w);
    const CostMapOptions options;
    const double step = options.planner.resolvedStep(w.resolution);
    auto checker = std::make_shared<const ToolCollisionChecker>(map, w, options.margin(w.resolution));
    auto shaper = std::make_shared<MoveShaper>(checker, w, 0.05, step);
    auto table = std::make_shared<MoveTable>(w, matrix, *shaper, settings, limits, 2);
    return Table{w, std::move(matrix), std::move(shaper), std::move(table)};
}
}  // namespace

TEST(BlendedMove, AStraightMoveIsTheRestToRestTrapezoid) {
    const AxisLimits limits;
    for (const double length : {2.0, 0.1}) {  // cruises / never reaches cruise speed
        const Point3 a{0, 0, 0.5}, b{length * 0.6, length * 0.8, 0.5};
        Trajectory reference(a);
        reference.appendMove(SegmentKind::Travel, 1, 0, b, limits, 0);
        const BlendedMove move = blendPolyline({a, b}, {}, limits);
        EXPECT_NEAR(move.duration, reference.duration(), 1e-12) << length;
        EXPECT_NEAR(dist(move.pieces.back().to(), b), 0.0, 1e-12);
    }
}

TEST(BlendedMove, ACornerThatDoesNotTurnIsNoCorner) {
    // Points on one line (a roadmap or chain can leave such): the move is the straight one, within
    // the limits; before, the blend of such a corner was a piece of no length whose acceleration
    // was rounding (125 % of a limit, found by `simulate --moves 3d`).
    const AxisLimits limits;
    const Point3 a{3.6970, 2.4330, 0.25}, c{2.4081, 0.7183, 0.25};
    const Point3 onLine{a.x + 0.4 * (c.x - a.x), a.y + 0.4 * (c.y - a.y), 0.25};
    const BlendedMove straight = blendPolyline({a, c}, {}, limits);
    const BlendedMove through = blendPolyline({a, onLine, c}, {0.01}, limits);
    EXPECT_NEAR(through.duration, straight.duration, 1e-9);
    Trajectory t(a);
    t.appendBlendedMove(SegmentKind::Travel, 1, 0, through, 0.01);
    for (const TrajectorySegment& s : t.segments()) {
        EXPECT_LE(std::abs(s.constantAcceleration.x), limits.maxAcceleration.x * (1 + 1e-9));
        EXPECT_LE(std::abs(s.constantAcceleration.y), limits.maxAcceleration.y * (1 + 1e-9));
    }
}

TEST(BlendedMove, ARightAngleIsRoundedWithinItsToleranceAndTheLimits) {
    const AxisLimits limits;
    const std::vector<Point3> line{{0, 0, 0.5}, {1, 0, 0.5}, {1, 1, 0.5}};
    const double tolerance = 0.01;
    const BlendedMove move = blendPolyline(line, {tolerance}, limits);
    const BlendedMove stops = blendPolyline(line, {0.0}, limits);
    EXPECT_NEAR(stops.duration, 2 * (1.0 / 1.0 + 1.0 / 2.0), 1e-12);
    // By hand: the corner speed the tolerance allows is sqrt(8 tol / (|du| tau)) with du = (-1, 1, 0)
    // and tau = 1/2 s per m/s (either axis turns its velocity fully at 2 m/s^2); the blend takes
    // v tau and eats v^2 tau / 2 of each segment, which speeds up to 1 m/s and slows to v for it.
    const double cornerSpeed = std::sqrt(8 * tolerance / (std::sqrt(2.0) * 0.5)), blend = cornerSpeed * 0.5;
    const double room = 1 - cornerSpeed * cornerSpeed * 0.5 / 2;
    const double up = 1.0 / 2, down = (1 - cornerSpeed) / 2;
    const double cruise = room - 1.0 / 4 - (1 - cornerSpeed * cornerSpeed) / 4;
    EXPECT_NEAR(move.duration, 2 * (up + cruise + down) + blend, 1e-9);
    EXPECT_LT(move.duration, stops.duration);
    // It passes the corner at the tolerance, never further from the polyline, within the limits.
    double deepest = 0, nearestToCorner = 1e300;
    const Trajectory t = asTrajectory(line, move, tolerance);
    for (const TrajectorySample& s : t.sample(0.0005)) {
        deepest = std::max(deepest, distanceToPolyline(s.position, line));
        nearestToCorner = std::min(nearestToCorner, dist(s.position, line[1]));
        EXPECT_LE(std::abs(s.velocity.x), limits.maxVelocity.x + 1e-9);
        EXPECT_LE(std::abs(s.velocity.y), limits.maxVelocity.y + 1e-9);
        EXPECT_LE(std::abs(s.acceleration.x), limits.maxAcceleration.x + 1e-9);
        EXPECT_LE(std::abs(s.acceleration.y), limits.maxAcceleration.y + 1e-9);
    }
    EXPECT_LE(deepest, tolerance + 1e-9);
    EXPECT_NEAR(nearestToCorner, tolerance, 1e-4);
    bool cornerPiece = false;
    for (const BlendPiece& p : move.pieces)
        if (p.corner) {
            cornerPiece = true;
            EXPECT_NEAR(std::hypot(p.velocity.x, p.velocity.y), cornerSpeed, 1e-9);
        }
    EXPECT_TRUE(cornerPiece);
    // The pieces join without a jump in position or velocity and end at rest at the end point.
    for (size_t k = 1; k < move.pieces.size(); ++k) {
        EXPECT_NEAR(dist(move.pieces[k - 1].to(), move.pieces[k].from), 0.0, 1e-9);
        EXPECT_NEAR(dist(move.pieces[k - 1].endVelocity(), move.pieces[k].velocity), 0.0, 1e-9);
    }
    EXPECT_NEAR(dist(move.pieces.back().endVelocity(), {}), 0.0, 1e-9);
    EXPECT_NEAR(dist(move.pieces.back().to(), line.back()), 0.0, 1e-12);
}

TEST(BlendedMove, AStopAtACornerCostsTheTwoTrapezoidsAndTheReverseTakesTheSameTime) {
    const AxisLimits limits{{1.0, 0.8, 0.5}, {2.0, 1.5, 1.0}};
    const std::vector<Point3> line{{0, 0, 0.25}, {0, 0, 0.9}, {0.7, 0.3, 0.9}, {1.5, 0.2, 0.9}, {1.5, 0.2, 0.25}};
    Trajectory stops(line.front());
    for (size_t k = 1; k < line.size(); ++k) stops.appendMove(SegmentKind::Travel, 1, 0, line[k], limits, 0);
    EXPECT_NEAR(blendPolyline(line, {0, 0, 0}, limits).duration, stops.duration(), 1e-12);
    std::vector<Point3> back(line.rbegin(), line.rend());
    for (const double tol : {0.005, 0.02, 0.2}) {
        const double forward = blendPolyline(line, {tol, tol, tol}, limits).duration;
        EXPECT_NEAR(blendPolyline(back, {tol, tol, tol}, limits).duration, forward, 1e-9) << tol;
        EXPECT_LT(forward, stops.duration()) << tol;
    }
    EXPECT_THROW(blendPolyline(line, {0.01}, limits), InputError);
    EXPECT_THROW(blendPolyline(line, {0.01, -1, 0.01}, limits), InputError);
}

TEST(BlendedMove, TheValidatorChecksBlendPiecesForLimitsAndCollisions) {
    Workcell w = twoRows(BoxObstacle{{1.95, 1.95, 0.0}, {2.15, 2.15, 1.6}, "post"});
    const auto map = buildOccupancyMap(w);
    const ToolCollisionChecker realTool(map, w, 0.0);
    const AxisLimits limits;
    // A corner next to the post: rounded within 1 cm it stays clear; rounded within 20 cm it cuts into the post.
    const std::vector<Point3> line{{1.6, 1.6, 0.6}, {2.2, 1.78, 0.6}, {2.3, 2.4, 0.6}};
    ASSERT_TRUE(realTool.isPathFree(line, 0.002));
    const Trajectory tight = asTrajectory(line, blendPolyline(line, {0.01}, limits), 0.01);
    EXPECT_TRUE(validateTrajectory(tight, realTool, limits, 0.005).valid) << validateTrajectory(tight, realTool, limits, 0.005).problem;
    const Trajectory wide = asTrajectory(line, blendPolyline(line, {0.2}, limits), 0.2);
    const TrajectoryCheck cut = validateTrajectory(wide, realTool, limits, 0.005);
    EXPECT_FALSE(cut.valid);
    EXPECT_NE(cut.problem.find("collides"), std::string::npos) << cut.problem;
    // Slower limits than the trajectory was made for are caught.
    AxisLimits slower = limits;
    slower.maxAcceleration.x = 0.5;
    const TrajectoryCheck fast = validateTrajectory(tight, realTool, slower, 0.005);
    EXPECT_FALSE(fast.valid);
    EXPECT_GT(fast.maxAccelerationRatio, 1.0);
}

TEST(MoveTable, DetoursUnderExactGeometryRoundTheirCornersInsteadOfStopping) {
    // Regression: under exact geometry the detours below the travel height hugged the post (no
    // margin), so no corner of theirs could be rounded without cutting into it: every one stopped.
    const Workcell w = twoRows(BoxObstacle{{1.8, 1.8, 0.0}, {2.2, 2.2, 1.6}, "post"});
    ASSERT_EQ(w.geometry, ObstacleGeometry::Exact);
    const PathCostMatrix matrix = OracleCostBuilder().build(w, {});
    const auto map = buildOccupancyMap(w);
    MotionSettings settings;
    settings.threeD = true, settings.objective = Objective::Time, settings.blendTolerance = 0.01;
    const auto blended = buildMoveTable(w, map, matrix, settings, StitchSettings{}, CostMapOptions{});
    settings.blendTolerance = 0;
    const auto stopped = buildMoveTable(w, map, matrix, settings, StitchSettings{}, CostMapOptions{});
    ASSERT_GT(blended->count(MoveShape::Skirt), 0);
    EXPECT_GT(blended->blendedCorners, 0);
    EXPECT_EQ(blended->stoppedCorners, 0);
    double blendedSeconds = 0, stoppedSeconds = 0;
    for (int i = 0; i < blended->nodes(); ++i)
        for (int j = i + 1; j < blended->nodes(); ++j) {
            EXPECT_LE(blended->cost(i, j), stopped->cost(i, j) + 1e-9) << i << "-" << j;
            blendedSeconds += blended->cost(i, j), stoppedSeconds += stopped->cost(i, j);
        }
    EXPECT_LT(blendedSeconds, stoppedSeconds - 0.5);  // the skirts' corners no longer stop
}

TEST(MoveTable, LiftsOverALowRailWhereThatBeatsGoingAround) {
    const Workcell w = twoRows(BoxObstacle{{0.3, 1.9, 0.0}, {3.7, 2.1, 0.8}, "rail"});
    for (const Objective objective : {Objective::Distance, Objective::Time}) {
        MotionSettings settings;
        settings.threeD = true, settings.objective = objective;
        const Table t = tableFor(w, settings);
        // Task 1 (row 1) to task 4 (row 2, same x): the rail is between them.
        const auto candidates = t.shaper->candidates(1, 4, t.matrix.path(1, 4), true);
        auto cost = [&](const ShapedMove& c) {
            return objective == Objective::Time
                       ? blendPolyline(c.waypoints, std::vector<double>(c.waypoints.size() - 2, 0.0), AxisLimits{}).duration
                       : pathLength(c.waypoints);
        };
        const ShapedMove* lift = nullptr;
        double cheapest = 1e300;
        for (const ShapedMove& c : candidates) {
            if (c.shape == MoveShape::Lift) lift = &c;
            cheapest = std::min(cheapest, cost(c));
        }
        ASSERT_NE(lift, nullptr);
        ASSERT_EQ(lift->waypoints.size(), 4u);
        EXPECT_GT(lift->waypoints[1].z, 0.8);                          // over the rail's top
        EXPECT_LT(lift->waypoints[1].z, 0.8 + w.resolution + 0.01);    // and no higher than its voxels need
        // Decided by the numbers: the table keeps the cheapest candidate under the objective.
        EXPECT_NEAR(t.table->cost(1, 4), cheapest, 1e-12);
        if (objective == Objective::Distance) {
            // By hand: 2 x 0.551 m up and down + 1.6 m across, against >= 2.9 m round the rail's end.
            EXPECT_EQ(t.table->move(1, 4).shape, MoveShape::Lift) << toString(t.table->move(1, 4).shape);
            EXPECT_NEAR(t.table->cost(1, 4), 2 * (lift->waypoints[1].z - 0.25) + 1.6, 1e-9);
        } else {
            // Climbing runs at 0.5 m/s, the detour at 1 m/s: round the end at the standoff height is quicker.
            EXPECT_EQ(t.table->move(1, 4).shape, MoveShape::Skirt) << toString(t.table->move(1, 4).shape);
        }
        // Task 1 to task 2 (same row) goes straight at the standoff height.
        EXPECT_EQ(t.table->move(1, 2).shape, MoveShape::Direct);
        EXPECT_NEAR(t.table->move(1, 2).length, 0.6, 1e-12);
    }
}

TEST(MoveTable, GoesAroundATallPostWhereLiftingCostsMore) {
    const Workcell w = twoRows(BoxObstacle{{1.9, 1.9, 0.0}, {2.1, 2.1, 1.6}, "post"});
    MotionSettings settings;
    settings.threeD = true, settings.objective = Objective::Time;
    const Table t = tableFor(w, settings);
    // Task 2 (2.0, 1.2) to task 5 (2.0, 2.8): straight through the post.
    const NodeMove& m = t.table->move(2, 5);
    EXPECT_NE(m.shape, MoveShape::Lift);
    EXPECT_TRUE(m.shape == MoveShape::Around || m.shape == MoveShape::Skirt || m.via > 0) << toString(m.shape);  // round it
    const auto candidates = t.shaper->candidates(2, 5, t.matrix.path(2, 5), true);
    for (const ShapedMove& c : candidates)
        if (c.shape == MoveShape::Lift) {
            EXPECT_GT(c.waypoints[1].z, 1.6);
            EXPECT_GT(blendPolyline(c.waypoints, {0.0, 0.0}, AxisLimits{}).duration, t.table->cost(2, 5));
        }
    // Closed under shortest paths.
    for (int i = 0; i < t.table->nodes(); ++i)
        for (int j = 0; j < t.table->nodes(); ++j)
            for (int k = 0; k < t.table->nodes(); ++k) EXPECT_LE(t.table->cost(i, j), t.table->cost(i, k) + t.table->cost(k, j) + 1e-9);
}

TEST(MoveTable, TimeEntriesAreTheTimesOfTheMovesTheTrajectoryMakes) {
    const Workcell w = twoRows(BoxObstacle{{0.3, 1.9, 0.0}, {3.7, 2.1, 0.8}, "rail"});
    MotionSettings settings;
    settings.threeD = true, settings.objective = Objective::Time, settings.blendTolerance = 0.02;
    const Table t = tableFor(w, settings);
    const std::vector<std::vector<StitchStop>> tours{{{1, 4}, {4, 4}, {5, 4}}, {{2, 4}, {3, 4}, {6, 4}}};
    const StitchSettings stitch;
    const Trajectory trajectory = stitchMoves(w, tours, t.table->moves(), stitch, settings.blendTolerance);
    // The travel segments of each move, summed, are the table's entry for it.
    std::vector<std::pair<int, int>> moves;
    for (const auto& tour : tours) {
        int at = 0;
        for (const StitchStop& s : tour) moves.push_back({at, s.node}), at = s.node;
        moves.push_back({at, 0});
    }
    std::vector<double> seconds;
    int lastNode = -1, lastTour = -1;
    bool inMove = false;
    for (const TrajectorySegment& s : trajectory.segments()) {
        if (s.kind != SegmentKind::Travel) {
            inMove = false;
            continue;
        }
        if (!inMove || s.node != lastNode || s.tour != lastTour) seconds.push_back(0);
        seconds.back() += s.duration;
        inMove = true, lastNode = s.node, lastTour = s.tour;
    }
    ASSERT_EQ(seconds.size(), moves.size());
    double total = 0;
    for (size_t k = 0; k < moves.size(); ++k) {
        EXPECT_NEAR(seconds[k], t.table->cost(moves[k].first, moves[k].second), 1e-9) << moves[k].first << " -> " << moves[k].second;
        total += seconds[k];
    }
    EXPECT_NEAR(trajectory.secondsOf(SegmentKind::Travel), total, 1e-9);
    const auto map = buildOccupancyMap(w);
    const TrajectoryCheck check = validateTrajectory(trajectory, ToolCollisionChecker(map, w, 0.0), stitch.limits, 0.0125);
    EXPECT_TRUE(check.valid) << check.problem;
}

TEST(MotionPlans, TheDefaultScenarioIn3dOnTheTimeObjectiveIsValidAndQuicker) {
    const Workcell w = readWorkcellFile(defaultScenarioFile());
    PlanSettings settings = test::oraclePlanSettings("ls");
    settings.timeLimitSeconds = 1;
    settings.motion = MotionSettings{};  // the paper's model
    const Plan before = planWorkcell(w, settings);
    settings.motion = MotionSettings::shortestCycle();  // the plan's default
    EXPECT_EQ(settings.motion.describe(), PlanSettings{}.motion.describe());
    const Plan after = planWorkcell(w, settings);
    ASSERT_TRUE(after.check.valid) << after.check.problem;
    ASSERT_TRUE(after.moves);
    EXPECT_TRUE(validateSolution(after.instance, after.result.solution).valid());
    EXPECT_NEAR(after.trajectory.secondsOf(SegmentKind::Travel), after.result.cost, 1e-6 * after.result.cost);
    EXPECT_LT(after.trajectory.duration(), before.trajectory.duration());
    EXPECT_NEAR(after.trajectory.secondsOf(SegmentKind::Nail), before.trajectory.secondsOf(SegmentKind::Nail), 1e-9);
    EXPECT_GT(after.moves->count(MoveShape::Direct), 0);
}

TEST(MotionPlans, EveryShippedScenarioRevalidatesWithTheRealGeometry) {
    int scenarios = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "environments/scenarios")) {
        if (entry.path().extension() != ".json") continue;
        ++scenarios;
        const Workcell w = readWorkcellFile(entry.path());
        const std::string name = entry.path().filename().string();
        const auto map = buildOccupancyMap(w);
        // The oracle takes primitives only: maps and meshes get RRT*.
        const PathCostMatrix m = w.octomapFile || !w.meshes.empty() ? RrtStarCostBuilder().build(w, {}) : OracleCostBuilder().build(w, {});
        const std::vector<std::vector<StitchStop>> tours = test::toursInTaskOrder(w);
        MotionSettings motion;
        motion.threeD = true, motion.objective = Objective::Time, motion.blendTolerance = 0.01;
        const StitchSettings stitch;
        const auto table = buildMoveTable(w, map, m, motion, stitch, CostMapOptions{});
        const Trajectory plane = stitchTrajectory(w, tours, m.paths(), stitch);
        const Trajectory moves = stitchMoves(w, tours, table->moves(), stitch, motion.blendTolerance);
        EXPECT_LT(moves.duration(), plane.duration()) << name;
        // The map the plans were made on, and the real primitives (plus what was sensed).
        Workcell real = w;
        real.geometry = ObstacleGeometry::Exact;
        const ToolCollisionChecker voxels(map, w, 0.0), exact(buildOccupancyMap(real), real, 0.0);
        for (const ToolCollisionChecker* checker : {&voxels, &exact})
            for (const Trajectory* t : {&plane, &moves}) {
                const TrajectoryCheck check = validateTrajectory(*t, *checker, stitch.limits, 0.25 * w.resolution);
                EXPECT_TRUE(check.valid) << name << (checker == &exact ? " (exact)" : " (voxels)")
                                         << (t == &moves ? " 3d moves: " : " plane: ") << check.problem;
            }
    }
    EXPECT_GE(scenarios, 12);
}

TEST(MotionPlans, AMotionPlanReadsBackAndIsContinuedMidMove) {
    const Workcell w = twoRows(BoxObstacle{{0.3, 1.9, 0.0}, {3.7, 2.1, 0.8}, "rail"});
    PlanSettings settings = test::oraclePlanSettings("ls");
    settings.timeLimitSeconds = 0.5;
    settings.motion.threeD = true, settings.motion.objective = Objective::Time, settings.motion.blendTolerance = 0.02;
    const Plan plan = planWorkcell(w, settings);
    ASSERT_TRUE(plan.moves);
    EXPECT_GT(plan.moves->count(MoveShape::Lift), 0);
    const auto folder = test::freshTempDir("motion-replan");
    writePlanFiles(plan, folder / "plan", {});
    const Plan back = readPlanFile(folder / "plan" / "plan.json");
    EXPECT_EQ(back.id, plan.id);
    ASSERT_TRUE(back.moves);
    EXPECT_NEAR(back.trajectory.duration(), plan.trajectory.duration(), 1e-9);
    EXPECT_EQ(back.trajectory.segments().size(), plan.trajectory.segments().size());
    // States in the middle of moves (blend pieces among them): the tool moving between waypoints.
    int blendPieces = 0;
    for (const double share : {0.21, 0.47, 0.73}) {
        const double t = share * plan.trajectory.duration();
        const TrajectorySegment* at = nullptr;
        for (const TrajectorySegment& seg : plan.trajectory.segments())
            if (seg.startTime <= t) at = &seg;
        blendPieces += at && at->profile == SegmentProfile::ConstantAcceleration;
        const ExecutionState state = executionStateAt(back, t);
        WorldChange change;
        if (share > 0.5) change.addBoxes.push_back({{0.4, 2.4, 0.0}, {0.6, 2.6, 1.5}, "new post"});
        const Plan next = replanFromState(back, state, change);
        ASSERT_TRUE(next.moves) << share;
        EXPECT_TRUE(next.check.valid) << share << ": " << next.check.problem;
        EXPECT_EQ(next.settings.motion.objective, Objective::Time);
        EXPECT_LT(euclideanDistance(next.trajectory.stateAt(0).position, state.tool.position), 1e-9) << share;
        int owed = 0, shots = 0;
        for (const TaskProgress& task : state.tasks) owed += task.owedNails;
        for (const TrajectorySegment& seg : next.trajectory.segments()) shots += seg.kind == SegmentKind::Nail;
        EXPECT_EQ(shots, owed) << share;
        EXPECT_NEAR(next.trajectory.secondsOf(SegmentKind::Travel), next.result.cost, 1e-6 * next.result.cost) << share;
        // The continuation reads back as itself (its start moves made again from the file).
        const auto out = folder / ("next-" + std::to_string(static_cast<int>(100 * share)));
        writePlanFiles(next, out, {});
        const Plan again = readPlanFile(out / "plan.json");
        EXPECT_EQ(again.id, next.id) << share;
        EXPECT_NEAR(again.trajectory.duration(), next.trajectory.duration(), 1e-9) << share;
    }
    EXPECT_GT(blendPieces, 0);
}

TEST(MotionPlans, AToolStoppedOverTheRailItLiftsOverContinuesAlongTheLiftAndAgainFromThatContinuation) {
    // Regression (`simulate --family all --jobs 20 --disruptions 600 --moves 3d --objective time
    // --blend-tolerance 0.01 --seed 22`): a count while the tool lifted over a hold-down arm was
    // refused, because the continuation started at the travel height below the tool, in the arm.
    const Workcell w = twoRows(BoxObstacle{{0.15, 1.9, 0.0}, {3.85, 2.1, 0.8}, "rail"});  // round its ends is a long way
    PlanSettings settings = test::oraclePlanSettings("ls");
    settings.timeLimitSeconds = 0.5;
    settings.motion.threeD = true, settings.motion.objective = Objective::Distance, settings.motion.blendTolerance = 0.01;
    const Plan plan = planWorkcell(w, settings);
    const ToolCollisionChecker realTool(buildOccupancyMap(w), w, 0.0);
    // Moments the tool is over the rail, where going straight down to the travel height meets it.
    std::vector<double> overTheRail;
    for (double t = 0; t < plan.trajectory.duration() && overTheRail.size() < 3; t += 0.05) {
        const Point3 p = plan.trajectory.stateAt(t).position;
        if (p.z > 0.8 && std::abs(p.y - 2.0) < 0.1 && !realTool.isSegmentFree(p, {p.x, p.y, w.travelHeight}, 0.005)) {
            overTheRail.push_back(t);
            t += 5;  // another lift
        }
    }
    ASSERT_FALSE(overTheRail.empty()) << plan.moves->shapeSummary();
    const auto folder = test::freshTempDir("motion-over-rail");
    for (const double t : overTheRail) {
        ExecutionState state = executionStateAt(plan, t);
        state.magazineNails = std::max(0, state.magazineNails - 1);  // a count: one nail fewer than planned
        const Plan next = replanFromState(plan, state, {});
        EXPECT_TRUE(next.check.valid) << t << ": " << next.check.problem;
        EXPECT_LT(euclideanDistance(next.trajectory.stateAt(0).position, state.tool.position), 1e-9) << t;
        // Continued again from inside its halt and from its first move, after reading it back.
        writePlanFiles(next, folder / "next", {});
        const Plan back = readPlanFile(folder / "next" / "plan.json");
        EXPECT_EQ(back.id, next.id) << t;
        for (const double share : {0.3, 0.9}) {
            const double tau = share * next.trajectory.segments().front().duration;
            const Plan again = replanFromState(back, executionStateAt(back, tau), {});
            EXPECT_TRUE(again.check.valid) << t << " " << tau << ": " << again.check.problem;
        }
    }
}

TEST(MoveTable, DetoursAtALowerHeightPassWhatTheTravelHeightPathWouldLead) {
    // A tall post between task 2 (2.0, 1.2) and task 5 (2.0, 2.8), and a low crate right where the
    // travel-height path round the post passes (it is passed over up there): following that path
    // at the standoff height meets the crate, the roadmap at the standoff height goes round both.
    Workcell w = twoRows(BoxObstacle{{1.9, 1.9, 0.0}, {2.1, 2.1, 1.6}, "post"});
    MotionSettings settings;
    settings.threeD = true, settings.objective = Objective::Distance;
    const Table plain = tableFor(w, settings);
    const std::vector<Point3>& high = plain.matrix.path(2, 5);
    ASSERT_GT(high.size(), 2u);
    const Point3 corner = high[1];
    w.boxes.push_back({{corner.x - 0.05, corner.y - 0.05, 0.0}, {corner.x + 0.05, corner.y + 0.05, 0.45}, "crate"});
    w.validate();
    const Table t = tableFor(w, settings);
    ASSERT_EQ(t.matrix.path(2, 5).size(), high.size());  // the crate is below the travel band
    const auto candidates = t.shaper->candidates(2, 5, t.matrix.path(2, 5), true);
    double around = 0, lowest = 1e300;
    const ShapedMove* low = nullptr;
    for (const ShapedMove& c : candidates) {
        if (c.shape == MoveShape::Around) around = pathLength(c.waypoints);
        if (c.shape != MoveShape::Skirt) continue;
        for (const Point3& p : c.waypoints) EXPECT_LT(p.z, w.travelHeight);
        EXPECT_TRUE(t.shaper->checker().isPathFree(c.waypoints, 0.005));
        if (pathLength(c.waypoints) < lowest) lowest = pathLength(c.waypoints), low = &c;
    }
    ASSERT_NE(low, nullptr) << "no detour below the travel height";
    EXPECT_LT(lowest, around - 0.5);  // no climb of 2 x 0.3 m
    EXPECT_NEAR(t.table->cost(2, 5), lowest, 1e-9);
}
