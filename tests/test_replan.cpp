// Replanning during execution (docs/replanning.md): halts, incremental path costs, execution
// states, continuations, plans read back and the simulator, in-process.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <set>

#include "PlanFixture.h"
#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/IncrementalCosts.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/PrimitiveMargin.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/lowlevel/TrajectoryValidator.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/PlanFiles.h"
#include "gantryplan/pipeline/Replan.h"
#include "gantryplan/pipeline/Simulator.h"

using namespace gantryplan;
namespace fs = std::filesystem;

namespace {

bool samePath(const std::vector<Point3>& a, const std::vector<Point3>& b) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k)
        if (a[k].x != b[k].x || a[k].y != b[k].y || a[k].z != b[k].z) return false;
    return true;
}
double dist(const Point3& a, const Point3& b) { return euclideanDistance(a, b); }

Workcell beams() { return readWorkcellFile(shippedScenario("beams-s123-000.json")); }

// The paper's model (plane moves, distance, exact stops): what these tests check is that a
// continuation's cost is the travel it leaves, metre for metre (3D continuations: test_motion.cpp).
PlanSettings oracle(const std::string& solver) {
    PlanSettings s = test::oraclePlanSettings(solver);
    s.motion = MotionSettings{};
    return s;
}

// The shipped default scenario planned once with a proven-optimal sequence (shared by the tests).
const Plan& optimalBeamsPlan() {
    static const Plan plan = planWorkcell(beams(), oracle("exact"));
    return plan;
}

// A time in the middle of a travel segment at least `length` long, and that segment.
std::pair<double, const TrajectorySegment*> midTravel(const Plan& plan, double length, int skip = 0) {
    for (const TrajectorySegment& s : plan.trajectory.segments())
        if (s.kind == SegmentKind::Travel && s.length() >= length && skip-- <= 0) return {s.startTime + 0.4 * s.duration, &s};
    return {-1, nullptr};
}

// The job's nail shots and refills from `time` on: (task id, or 0 for a refill).
std::vector<int> eventsFrom(const Plan& plan, double time) {
    std::vector<int> out;
    for (const TrajectorySegment& s : plan.trajectory.segments()) {
        if (s.startTime < time - 1e-9) continue;
        if (s.kind == SegmentKind::Nail) out.push_back(plan.origin.taskIds.at(static_cast<size_t>(s.node)));
        if (s.kind == SegmentKind::Refill) out.push_back(0);
    }
    return out;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return std::string(toString(e.category())) + ": " + e.what();
    }
    return "no error";
}
}  // namespace

TEST(Halt, FinishingTheMoveUnderWayKeepsItsProfile) {
    AxisLimits limits;
    for (double length : {2.0, 0.3}) {  // a trapezoid and a triangle
        Trajectory move(Point3{0, 0, 0.6});
        move.appendMove(SegmentKind::Travel, 3, 0, Point3{length * 0.6, length * 0.8, 0.6}, limits, 0);
        const TrajectorySegment& seg = move.segments().front();
        for (double share : {0.1, 0.5, 0.9}) {
            const double t = share * seg.duration;
            const TrajectoryState at = move.stateAt(t);
            const double speed = std::hypot(at.velocity.x, at.velocity.y);
            Trajectory halt(at.position);
            halt.appendHalt(3, 0, seg.to, speed, seg.peakSpeed, seg.acceleration);
            EXPECT_NEAR(halt.duration(), seg.duration - t, 1e-9) << length << " " << share;
            for (double tau = 0; tau <= halt.duration(); tau += halt.duration() / 17) {
                EXPECT_LT(dist(halt.stateAt(tau).position, move.stateAt(t + tau).position), 1e-9);
                EXPECT_LT(dist(halt.stateAt(tau).velocity, move.stateAt(t + tau).velocity), 1e-9);
            }
            EXPECT_LT(dist(halt.startVelocity(), at.velocity), 1e-12);
        }
    }
}

TEST(Halt, BrakingStopsWithinTheLimitsAndTheValidatorChecksTheEntryVelocity) {
    const Workcell w = beams();
    const auto map = buildOccupancyMap(w);
    const ToolCollisionChecker tool(map, w, 0.0);
    AxisLimits limits;
    const Point3 from{1.0, 2.6, 0.6}, velocity{0.6, 0.8, 0};  // 1 m/s
    const double a = std::min(limits.maxAcceleration.x / 0.6, limits.maxAcceleration.y / 0.8), braking = 1.0 / (2 * a);
    Trajectory halt(from);
    halt.appendHalt(0, 0, Point3{from.x + 0.6 * braking, from.y + 0.8 * braking, 0.6}, 1.0, 1.0, a);
    EXPECT_NEAR(halt.duration(), 1.0 / a, 1e-12);
    EXPECT_LT(dist(halt.stateAt(halt.duration()).velocity, {}), 1e-12);
    const TrajectoryCheck ok = validateTrajectory(halt, tool, limits, 0.01, velocity);
    EXPECT_TRUE(ok.valid) << ok.problem;
    EXPECT_NEAR(ok.maxAccelerationRatio, 1.0, 1e-9);
    // The validator holds the first segment to the tool's velocity, and later ones to rest.
    EXPECT_FALSE(validateTrajectory(halt, tool, limits, 0.01, Point3{}).valid);
    EXPECT_FALSE(validateTrajectory(halt, tool, limits, 0.01, Point3{0.8, 0.6, 0}).valid);
    // Braking harder than the limits allow is caught.
    Trajectory hard(from);
    hard.appendHalt(0, 0, Point3{from.x + 0.3 * braking, from.y + 0.4 * braking, 0.6}, 1.0, 1.0, 2 * a);
    EXPECT_FALSE(validateTrajectory(hard, tool, limits, 0.01, velocity).valid);
    EXPECT_THROW(Trajectory(from).appendHalt(0, 0, Point3{from.x + 0.01, from.y, 0.6}, 1.0, 1.0, a), InternalError);  // too short to stop
}

TEST(Halt, ABrakeOfAFractionOfAMicrometreAtTheLimitsIsValidAndTwiceTheLimitsIsNot) {
    // Regression (`simulate --family all --jobs 2 --moves 3d --objective time --blend-tolerance 0.01
    // --seed 10`): a jam while the tool was almost stopped; braking at the limits over 87 nm, whose
    // direction rounding put 3e-9 over them, failed re-validation.
    const Workcell w = beams();
    const ToolCollisionChecker tool(buildOccupancyMap(w), w, 0.0);
    const AxisLimits limits;
    const Point3 from{2.8511881857303427, 2.5413340898443391, 0.6};
    const Point3 u{0.66661508254825774, 0.74540212752525714, 0};
    const double speed = 0.00068439885408628424;
    for (const double overLimits : {1.0, 2.0}) {
        const double a = overLimits * std::min(limits.maxAcceleration.x / u.x, limits.maxAcceleration.y / u.y);
        const double braking = speed * speed / (2 * a);
        Trajectory halt(from);
        halt.appendHalt(0, 0, Point3{from.x + u.x * braking, from.y + u.y * braking, from.z}, speed, speed, a);
        const TrajectoryCheck check = validateTrajectory(halt, tool, limits, 0.01, Point3{speed * u.x, speed * u.y, 0});
        EXPECT_EQ(check.valid, overLimits == 1.0) << check.problem;
        EXPECT_NEAR(check.maxAccelerationRatio, overLimits, 1e-6);
    }
}

TEST(IncrementalCosts, AnObstacleOnACachedPathForcesExactlyTheAffectedPairs) {
    const Workcell before = beams();
    const PathCostMatrix old = OracleCostBuilder().build(before, {});
    std::vector<int> identity;
    for (int k = 0; k < old.nodes(); ++k) identity.push_back(k);
    IncrementalCostReport report;
    // Nothing changed: every path kept, the same matrix.
    const PathCostMatrix same = updatePathCosts(PreviousMatrix{old, before, nullptr, identity}, before, {}, std::nullopt, report);
    EXPECT_EQ(report.replannedPairs, 0);
    EXPECT_EQ(report.keptPairs, old.nodes() * (old.nodes() - 1) / 2);
    EXPECT_EQ(same.costs(), old.costs());
    // A stack set down on the path between task 1 and task 18.
    const std::vector<Point3>& crossing = old.path(1, 18);
    const Point3 mid{0.5 * (crossing.front().x + crossing[1].x), 0.5 * (crossing.front().y + crossing[1].y), 0};
    Workcell after = before;
    after.boxes.push_back({{mid.x - 0.1, mid.y - 0.1, 0.0}, {mid.x + 0.1, mid.y + 0.1, 1.2}, "stack"});
    const PathCostMatrix updated = updatePathCosts(PreviousMatrix{old, before, nullptr, identity}, after, {}, std::nullopt, report);
    // The affected pairs, found independently: the cached paths the new world blocks.
    CostMapOptions options;
    const auto map = buildOccupancyMap(after);
    const auto checker = ToolCollisionChecker(map, after, plannerPointMargin(after, options, map->getResolution()), exactPrimitiveMargin(options))
                             .withTravelPlane(after.travelHeight);
    const double step = options.planner.resolvedStep(map->getResolution());
    std::set<std::pair<int, int>> blocked;
    for (int i = 0; i < old.nodes(); ++i)
        for (int j = i + 1; j < old.nodes(); ++j)
            if (!checker->isPathFree(old.path(i, j), step)) blocked.insert({i, j});
    ASSERT_FALSE(blocked.empty());
    EXPECT_TRUE(blocked.count({1, 18}));
    const std::set<std::pair<int, int>> replanned(report.replanned.begin(), report.replanned.end());
    EXPECT_EQ(replanned, blocked);
    EXPECT_EQ(report.replannedPairs + report.keptPairs, old.nodes() * (old.nodes() - 1) / 2);
    EXPECT_GT(report.repairedAround, 0);
    EXPECT_NEAR(report.replannedShare(), static_cast<double>(blocked.size()) / (report.keptPairs + report.replannedPairs), 1e-12);
    for (int i = 0; i < old.nodes(); ++i)
        for (int j = i + 1; j < old.nodes(); ++j) {
            if (blocked.count({i, j})) {
                EXPECT_TRUE(checker->isPathFree(updated.path(i, j), step)) << i << "-" << j;
                EXPECT_GE(updated.cost(i, j), old.cost(i, j) - 1e-9);  // a new obstacle never shortens a move
            } else {
                EXPECT_TRUE(samePath(updated.path(i, j), old.path(i, j))) << i << "-" << j;
            }
        }
}

TEST(IncrementalCosts, TheStartRowRunsFromTheToolAndReachesTheStorage) {
    const Workcell w = beams();
    const PathCostMatrix old = OracleCostBuilder().build(w, {});
    std::vector<int> identity;
    for (int k = 0; k < old.nodes(); ++k) identity.push_back(k);
    IncrementalCostReport report;
    const std::vector<Point3>& path = old.path(0, 5);
    const Point3 s{0.5 * (path[0].x + path[1].x), 0.5 * (path[0].y + path[1].y), w.travelHeight};
    MatrixStart start{s, {{5, std::vector<Point3>{s, path[1]}}}, {}};
    if (path.size() > 2) start.candidates.clear();  // the candidate must end at the node's point
    const PathCostMatrix m = updatePathCosts(PreviousMatrix{old, w, nullptr, identity}, w, {}, start, report);
    ASSERT_TRUE(m.hasStart());
    EXPECT_GT(report.startPaths, 0);
    for (int j = 0; j < m.nodes(); ++j) {
        ASSERT_TRUE(std::isfinite(m.startCost(j))) << j;
        EXPECT_LT(dist(m.startPath(j).front(), s), 1e-9);
        EXPECT_LT(dist(m.startPath(j).back(), w.travelPoint(j)), 1e-9);
        EXPECT_GE(m.startCost(j), std::hypot(s.x - w.travelPoint(j).x, s.y - w.travelPoint(j).y) - 1e-9);
        for (int k = 0; k < m.nodes(); ++k) EXPECT_LE(m.startCost(j), m.startCost(k) + m.cost(k, j) + 1e-9);  // closed
    }
    EXPECT_LE(m.startCost(0) + m.startCost(5), old.cost(0, 5) + 1e-9);  // on the way between them
}

TEST(ExecutionState, FollowsThePlanAndReadsBackAsWritten) {
    const Plan& plan = optimalBeamsPlan();
    const ExecutionState begin = executionStateAt(plan, 0);
    EXPECT_EQ(begin.magazineNails, plan.workcell.capacityNails);
    EXPECT_EQ(begin.owedNails(), plan.instance.totalDemand());
    const ExecutionState end = executionStateAt(plan, plan.trajectory.duration());
    EXPECT_EQ(end.owedNails(), 0);
    for (const TaskProgress& t : end.tasks) EXPECT_EQ(t.status, TaskStatus::Done);
    const std::vector<double> events = planEventTimes(plan);
    ASSERT_EQ(static_cast<int>(events.size()), plan.instance.totalDemand() + static_cast<int>(plan.result.solution.tours.size()) - 1);
    // At the start of event k, exactly the shots before it have been counted.
    const ExecutionState at = executionStateAtEvent(plan, 7);
    int shotsBefore = 0;
    for (const TrajectorySegment& s : plan.trajectory.segments()) shotsBefore += s.kind == SegmentKind::Nail && s.startTime < events[7];
    EXPECT_EQ(plan.instance.totalDemand() - at.owedNails(), shotsBefore);
    EXPECT_EQ(*at.tool.planEvent, 7);
    const fs::path file = test::freshTempDir("state") / "state.json";
    writeExecutionStateFile(file, at);
    const ExecutionState back = readExecutionStateFile(file);
    EXPECT_EQ(executionStateToJson(back), executionStateToJson(at));
    EXPECT_EQ(back.source, file.string());
    EXPECT_THROW(executionStateAt(plan, plan.trajectory.duration() + 1), InputError);
    EXPECT_THROW(executionStateAt(plan, plan.trajectory.duration() + 0.006), InputError);
    // The duration as `plan` prints it (0.01 s), rounded up, is the plan's end.
    const double printed = std::ceil(plan.trajectory.duration() * 100) / 100;
    EXPECT_EQ(executionStateToJson(executionStateAt(plan, printed)).dump(),
              executionStateToJson(executionStateAt(plan, plan.trajectory.duration())).dump());
    EXPECT_THROW(executionStateAtEvent(plan, static_cast<int>(events.size())), InputError);
}

TEST(Replan, NothingChangedAtATaskContinuesWithTheRestOfThePlan) {
    const Plan& plan = optimalBeamsPlan();
    ASSERT_EQ(plan.result.stats.status, SolveStatus::Optimal);
    const std::vector<double> events = planEventTimes(plan);
    for (int k : {5, static_cast<int>(events.size()) / 2}) {
        const double t = events[static_cast<size_t>(k)];
        const ExecutionState state = executionStateAtEvent(plan, k);
        const Plan next = replanFromState(plan, state, {});
        ASSERT_TRUE(next.replan.has_value());
        EXPECT_TRUE(next.replan->restOfPlanKept) << next.solverLabel;
        EXPECT_EQ(next.replan->paths.replannedPairs, 0);
        EXPECT_EQ(next.replan->halt, "at rest");
        EXPECT_EQ(eventsFrom(next, 0), eventsFrom(plan, t)) << "event " << k;
        EXPECT_NEAR(next.result.cost, plan.trajectory.travelLength() - [&] {
            double travelled = 0;
            for (const TrajectorySegment& s : plan.trajectory.segments())
                if (s.kind == SegmentKind::Travel && s.startTime < t) travelled += s.length();
            return travelled;
        }(), 1e-6);
        EXPECT_NEAR(next.trajectory.duration(), plan.trajectory.duration() - t, 1e-6);
        for (double tau = 0; tau < next.trajectory.duration(); tau += 1.7)
            EXPECT_LT(dist(next.trajectory.stateAt(tau).position, plan.trajectory.stateAt(t + tau).position), 1e-6) << tau;
        EXPECT_TRUE(next.check.valid) << next.check.problem;
    }
}

TEST(Replan, NothingChangedAtATaskContinuesWithTheRestOfAShortestCyclePlan) {
    // The default motion: 3D moves, time, blends. Stopped at a task, the tool works on where it
    // rests (it does not rise to the standoff point and come down again): the continuation runs
    // the rest of the plan, second for second and pose for pose.
    const Plan plan = planWorkcell(beams(), test::oraclePlanSettings("exact"));
    ASSERT_TRUE(plan.moves);
    const std::vector<double> events = planEventTimes(plan);
    for (int k : {5, static_cast<int>(events.size()) / 2}) {
        const double t = events[static_cast<size_t>(k)];
        const Plan next = replanFromState(plan, executionStateAtEvent(plan, k), {});
        EXPECT_TRUE(next.replan->restOfPlanKept) << next.solverLabel;
        EXPECT_EQ(eventsFrom(next, 0), eventsFrom(plan, t)) << "event " << k;
        EXPECT_NEAR(next.trajectory.duration(), plan.trajectory.duration() - t, 1e-6) << "event " << k;
        for (double tau = 0; tau < next.trajectory.duration(); tau += 1.7)
            EXPECT_LT(dist(next.trajectory.stateAt(tau).position, plan.trajectory.stateAt(t + tau).position), 1e-6) << tau;
        EXPECT_TRUE(next.check.valid) << next.check.problem;
    }
}

TEST(Replan, AStateAtThePlansEndContinuesWithNothingToDoForEverySolver) {
    const Plan& plan = optimalBeamsPlan();
    const ExecutionState end = executionStateAt(plan, plan.trajectory.duration());
    for (const std::string solver : {"auto", "exact", "ls", "ga", "nn", "policy"}) {
        ReplanSettings settings;
        settings.solver = solver;
        const Plan next = replanFromState(plan, end, {}, settings);
        EXPECT_EQ(next.result.cost, 0) << solver;
        EXPECT_TRUE(next.check.valid) << solver << ": " << next.check.problem;
        EXPECT_LT(next.trajectory.duration(), 1e-3) << solver;
        // Its files are written like any plan's (the viewer page once failed on no segments).
        const std::filesystem::path dir = test::freshTempDir("replan-end");
        writePlanFiles(next, dir / solver, {});
        EXPECT_TRUE(std::filesystem::exists(dir / solver / "plan.html")) << solver;
    }
}

TEST(Replan, NothingChangedMidMoveFinishesTheMoveAndNeverTravelsMoreThanTheRest) {
    const Plan& plan = optimalBeamsPlan();
    const auto [t, seg] = midTravel(plan, 0.8);
    ASSERT_NE(seg, nullptr);
    const Plan next = replanFromState(plan, executionStateAt(plan, t), {});
    EXPECT_EQ(next.replan->halt, "finishes the move under way");
    ASSERT_TRUE(next.replan->restOfPlanCost.has_value());
    EXPECT_LE(next.result.cost, *next.replan->restOfPlanCost + 1e-9);
    EXPECT_EQ(next.trajectory.segments().front().kind, SegmentKind::Halt);
    EXPECT_LT(dist(next.trajectory.segments().front().to, seg->to), 1e-12);
    EXPECT_LT(dist(next.trajectory.startVelocity(), plan.trajectory.stateAt(t).velocity), 1e-9);
    EXPECT_TRUE(next.check.valid) << next.check.problem;
    int owed = 0;
    for (const Tour& tour : next.result.solution.tours) owed += tour.nailsLoaded();
    EXPECT_EQ(owed, executionStateAt(plan, t).owedNails());
}

TEST(Replan, AnObstacleAheadOfTheMovingToolIsAvoidedAfterBraking) {
    const Plan& plan = optimalBeamsPlan();
    bool tested = false;
    for (int skip = 0; skip < 40 && !tested; ++skip) {
        const auto [t, seg] = midTravel(plan, 1.2, skip);
        if (!seg) break;
        const TrajectoryState at = plan.trajectory.stateAt(t);
        const double speed = std::hypot(at.velocity.x, at.velocity.y);
        const Point3 u{(seg->to.x - seg->from.x) / seg->length(), (seg->to.y - seg->from.y) / seg->length(), 0};
        const double ahead = speed * speed / (2 * seg->acceleration) + 0.35;  // beyond the braking distance
        if (dist(at.position, seg->to) < ahead + 0.15) continue;
        const Point3 c{at.position.x + u.x * ahead, at.position.y + u.y * ahead, at.position.z};  // at the tool's height
        bool clear = dist(Point3{c.x, c.y, 0}, Point3{plan.workcell.storage.x, plan.workcell.storage.y, 0}) > 0.3;
        for (const WorkcellTask& task : plan.workcell.tasks) clear = clear && std::hypot(c.x - task.position.x, c.y - task.position.y) > 0.3;
        if (!clear) continue;
        WorldChange change;
        parseObstacle("box:" + std::to_string(c.x - 0.1) + "," + std::to_string(c.y - 0.1) + ",0," + std::to_string(c.x + 0.1) + "," +
                          std::to_string(c.y + 0.1) + ",1.2:stack",
                      "--add-obstacle", change);
        const Plan next = replanFromState(plan, executionStateAt(plan, t), change);
        EXPECT_EQ(next.replan->halt, "brakes");
        // (The stack lies on the leg under way, from a task already done: no cached pair of the
        // remaining nodes need cross it, so the replanned count may be 0; the start row avoids it.)
        ASSERT_EQ(next.replan->addedBoxes.size(), 1u);
        EXPECT_EQ(next.replan->addedBoxes[0].label, "stack");
        const TrajectorySegment& halt = next.trajectory.segments().front();
        EXPECT_EQ(halt.kind, SegmentKind::Halt);
        EXPECT_LT(dist(halt.from, at.position), 1e-12);
        EXPECT_LT(dist(halt.to, c), ahead);  // stopped short of it
        EXPECT_TRUE(next.check.valid) << next.check.problem;
        // Independently: the whole continuation is free of the new stack and within the limits.
        const auto map = buildOccupancyMap(next.workcell);
        const TrajectoryCheck check =
            validateTrajectory(next.trajectory, ToolCollisionChecker(map, next.workcell, 0.0), next.settings.stitch.limits, 0.01, at.velocity);
        EXPECT_TRUE(check.valid) << check.problem;
        EXPECT_TRUE(validateSolution(next.instance, next.result.solution).valid());
        tested = true;
    }
    EXPECT_TRUE(tested) << "no travel segment long enough to drop an obstacle ahead of the tool";
}

TEST(Replan, CancelledTasksDisappearFailedOnesAreOwedAgainAddedOnesAreNailed) {
    const Plan& plan = optimalBeamsPlan();
    const std::vector<double> events = planEventTimes(plan);
    ExecutionState state = executionStateAtEvent(plan, static_cast<int>(events.size()) / 2);
    int cancelled = -1, failed = -1;
    for (const TaskProgress& t : state.tasks) {
        if (cancelled < 0 && t.status == TaskStatus::Pending) cancelled = t.task;
        if (failed < 0 && t.status == TaskStatus::Done) failed = t.task;
    }
    ASSERT_GT(cancelled, 0);
    ASSERT_GT(failed, 0);
    TaskProgress& c = state.tasks[static_cast<size_t>(cancelled - 1)];
    c.status = TaskStatus::Cancelled, c.owedNails = 0;
    TaskProgress& f = state.tasks[static_cast<size_t>(failed - 1)];
    f.status = TaskStatus::Failed, f.owedNails = f.demandNails;
    TaskProgress added;
    added.task = static_cast<int>(state.tasks.size()) + 1;
    added.status = TaskStatus::Added;
    added.demandNails = added.owedNails = 6;
    added.position = Point3{3.0, 1.0, 0.2};
    state.tasks.push_back(added);
    state.magazineNails = std::max(0, state.magazineNails - 3);  // the count read back is lower
    const Plan next = replanFromState(plan, state, {});
    std::map<int, int> nails;
    for (const Tour& tour : next.result.solution.tours)
        for (const Visit& v : tour.visits) nails[next.origin.taskIds.at(static_cast<size_t>(v.task))] += v.nails;
    EXPECT_EQ(nails.count(cancelled), 0u);
    EXPECT_EQ(nails[failed], state.task(failed).demandNails);  // (c and f dangle after the push_back)
    EXPECT_EQ(nails[added.task], 6);
    for (const TaskProgress& t : state.tasks)
        if (t.owedNails > 0) {
            EXPECT_EQ(nails[t.task], t.owedNails) << "task " << t.task;
        }
    EXPECT_EQ(next.instance.firstTourCapacity(), state.magazineNails);
    EXPECT_FALSE(next.replan->restOfPlanKept);  // the rest of the plan misses the added task
    EXPECT_TRUE(next.check.valid) << next.check.problem;
    bool mentioned = false;
    for (const std::string& line : next.replan->changes) mentioned |= line.find("task " + std::to_string(cancelled) + " cancelled") != std::string::npos;
    EXPECT_TRUE(mentioned);
    // The next state of the continuation speaks of the same job: every task, the added one too.
    const ExecutionState later = executionStateAt(next, next.trajectory.duration());
    ASSERT_EQ(later.tasks.size(), state.tasks.size());
    EXPECT_EQ(later.owedNails(), 0);
    EXPECT_EQ(later.task(cancelled).status, TaskStatus::Cancelled);
    EXPECT_EQ(later.task(added.task).doneNails, 6);
}

TEST(Replan, BadStatesAreRefusedWithOneLineNamingTheFileAndField) {
    const Plan& plan = optimalBeamsPlan();
    const fs::path dir = test::freshTempDir("badstate");
    const nlohmann::json good = executionStateToJson(executionStateAt(plan, 40.0));
    auto refusal = [&](const std::function<void(nlohmann::json&)>& edit, const WorldChange& change = {}) {
        nlohmann::json doc = good;
        edit(doc);
        const fs::path file = dir / "state.json";
        writeFileAtomically(file, doc.dump(1));
        return errorOf([&] { replanFromState(plan, readExecutionStateFile(file), change); });
    };
    auto expect = [&](const std::string& error, const std::string& field) {
        EXPECT_EQ(error.rfind("input: " + (dir / "state.json").string() + ": field '" + field + "'", 0), 0u) << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    };
    expect(refusal([](nlohmann::json& d) { d["plan_id"] = "0123456789abcdef"; }), "plan_id");
    expect(refusal([](nlohmann::json& d) { d["tasks"][3]["done_nails"] = d["tasks"][3]["demand_nails"].get<int>() + 2; }), "tasks[3].done_nails");
    expect(refusal([](nlohmann::json& d) { d["tasks"][2]["owed_nails"] = 1; d["tasks"][2]["status"] = "pending"; }), "tasks[2].status");
    expect(refusal([](nlohmann::json& d) { d["magazine_nails"] = 1000; }), "magazine_nails");
    expect(refusal([](nlohmann::json& d) { d["tasks"].erase(d["tasks"].size() - 1); }), "tasks");
    expect(refusal([](nlohmann::json& d) { d["tool"]["time_s"] = 1e6; }), "tool.time_s");
    expect(refusal([](nlohmann::json& d) {
               d["tasks"].push_back({{"task", d["tasks"].size() + 1}, {"status", "added"}, {"demand_nails", 5}, {"owed_nails", 5}});
           }),
           "tasks[18]");
    // The tool inside an obstacle: a pose in the hold-down arm.
    const BoxObstacle& arm = plan.workcell.boxes.front();
    expect(refusal([&](nlohmann::json& d) {
               d["tool"].erase("time_s");
               d["tool"]["position_m"] = {0.5 * (arm.min.x + arm.max.x), 0.5 * (arm.min.y + arm.max.y), 0.5 * (arm.min.z + arm.max.z)};
               d["tool"]["velocity_m_s"] = {0, 0, 0};
           }),
           "tool.position_m");
    // A box dropped on the tool: the message names the box, not only the pose.
    {
        WorldChange dropped;
        const Point3 at = plan.trajectory.stateAt(40.0).position;
        parseObstacle("box:" + std::to_string(at.x - 0.2) + "," + std::to_string(at.y - 0.2) + "," + std::to_string(at.z - 0.1) + "," +
                          std::to_string(at.x + 0.2) + "," + std::to_string(at.y + 0.2) + "," + std::to_string(at.z + 0.3) + ":fallen crate",
                      "--add-obstacle", dropped);
        const std::string error = refusal([](nlohmann::json&) {}, dropped);
        expect(error, "tool.position_m");
        EXPECT_NE(error.find("meets box 'fallen crate' of the updated workcell"), std::string::npos) << error;
    }
    // A tool faster than the plan's axes (1e9 m/s, or 5 m/s on a 1 m/s axis): said as that.
    for (const double speed : {1e9, 5.0}) {
        const std::string error = refusal([&](nlohmann::json& d) {
            d["tool"].erase("time_s");
            d["tool"]["position_m"] = {plan.workcell.storage.x, plan.workcell.storage.y, plan.workcell.travelHeight};
            d["tool"]["velocity_m_s"] = {speed, 0, 0};
        });
        expect(error, "tool.velocity_m_s");
        EXPECT_NE(error.find(speed > 340 ? "faster than any gantry" : "above the plan's axis limit of 1.000000 m/s"), std::string::npos) << error;
    }
    // More tasks than any instance may have: refused by the state's own field, before any work.
    const auto start = std::chrono::steady_clock::now();
    expect(refusal([](nlohmann::json& d) {
               for (int k = static_cast<int>(d["tasks"].size()); k < 5100; ++k)
                   d["tasks"].push_back({{"task", k + 1}, {"status", "added"}, {"demand_nails", 1}, {"owed_nails", 1}, {"position_m", {1, 1, 0}}});
           }),
           "tasks");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 60.0);
    // An added obstacle beyond every workcell's bound is the option's fault.
    WorldChange far;
    EXPECT_NE(errorOf([&] { parseObstacle("box:1e5,0,0,1e5,1,1", "--add-obstacle", far); }).find("--add-obstacle: 1e5 in"), std::string::npos);
    // A good state is taken.
    EXPECT_EQ(refusal([](nlohmann::json&) {}), "no error");
}

TEST(PlanFiles, APlanReadWithAnotherScenariosWorkcellIsRefused) {
    const Plan& plan = optimalBeamsPlan();
    const fs::path dir = test::freshTempDir("other-workcell");
    writePlanFiles(plan, dir, {});
    EXPECT_NO_THROW(readPlanFile(dir / "plan.json"));
    writeFileAtomically(dir / "workcell.json", readTextFile(shippedScenario("mixed-s123-000.json")));
    try {
        readPlanFile(dir / "plan.json");
        FAIL() << "a plan was read with another scenario's workcell";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("field 'workcell_fingerprint' does not match"), std::string::npos) << e.what();
    }
}

TEST(PlanFiles, APlanAndItsContinuationReadBackAsTheyWereWritten) {
    const Plan& plan = optimalBeamsPlan();
    const fs::path dir = test::freshTempDir("readback");
    writePlanFiles(plan, dir / "plan", {});
    EXPECT_TRUE(fs::exists(dir / "plan" / "workcell.json"));
    const Plan back = readPlanFile(dir / "plan" / "plan.json");
    EXPECT_EQ(back.id, plan.id);
    EXPECT_EQ(back.result.solution, plan.result.solution);
    EXPECT_EQ(back.matrix.costs(), plan.matrix.costs());
    EXPECT_NEAR(back.trajectory.duration(), plan.trajectory.duration(), 1e-12);
    EXPECT_EQ(executionStateToJson(executionStateAt(back, 55.5)), executionStateToJson(executionStateAt(plan, 55.5)));
    // A continuation after an obstacle, written and read back; then continued again.
    WorldChange change;
    parseObstacle("cylinder:5.5,1.2,0.08,0,1.5:post", "--add-obstacle", change);
    const Plan next = replanFromState(back, executionStateAt(back, 55.5), change);
    writePlanFiles(next, dir / "next", {});
    const Plan nextBack = readPlanFile(dir / "next" / "plan.json");
    EXPECT_EQ(nextBack.id, next.id);
    EXPECT_EQ(nextBack.origin.taskIds, next.origin.taskIds);
    EXPECT_NEAR(nextBack.trajectory.duration(), next.trajectory.duration(), 1e-12);
    ASSERT_TRUE(nextBack.replan.has_value());
    EXPECT_EQ(nextBack.replan->fromPlan, plan.id);
    const Plan third = replanFromState(nextBack, executionStateAt(nextBack, 0.5 * nextBack.trajectory.duration()), {});
    EXPECT_TRUE(third.check.valid) << third.check.problem;
    EXPECT_EQ(executionStateAt(third, third.trajectory.duration()).owedNails(), 0);
    const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "next" / "plan.json"));
    EXPECT_EQ(j.at("replan").at("from_plan"), plan.id);
    EXPECT_EQ(j.at("solution").at("tours").at(0).at("from_start"), true);
    EXPECT_NE(readTextFile(dir / "next" / "program.gcode").find("continues from where the tool is"), std::string::npos);
    EXPECT_NE(readTextFile(dir / "next" / "plan.svg").find("new: post"), std::string::npos);
    EXPECT_NE(readTextFile(dir / "next" / "plan.html").find("\"added\":true"), std::string::npos);
    // An edited plan.json is refused, naming the field.
    nlohmann::json edited = nlohmann::json::parse(readTextFile(dir / "plan" / "plan.json"));
    edited["trajectory"]["duration_s"] = 1.0;
    writeFileAtomically(dir / "plan" / "plan.json", edited.dump(1));
    const std::string error = errorOf([&] { readPlanFile(dir / "plan" / "plan.json"); });
    EXPECT_NE(error.find("field 'trajectory'"), std::string::npos) << error;
}

TEST(Simulator, AShortSeededRunPassesEveryCheckAndRepeats) {
    SimulationSettings s;
    s.costs = "oracle";
    s.cache = "";
    s.disruptions = 30;
    s.seed = 5;
    const SimulationReport a = simulate(s);
    for (const std::string& p : a.problems) ADD_FAILURE() << p;
    EXPECT_TRUE(a.passed());
    EXPECT_EQ(a.disruptions, 30);
    EXPECT_GT(a.replans, 20);
    EXPECT_EQ(a.nailsLost + a.nailsDoubled, 0);
    EXPECT_EQ(a.invalidContinuations, 0);
    std::set<std::string> kinds;
    for (const SimulationEvent& e : a.events) kinds.insert(e.kind);
    EXPECT_GE(kinds.size(), 4u);
    const SimulationReport b = simulate(s);
    ASSERT_EQ(b.events.size(), a.events.size());
    for (size_t k = 0; k < a.events.size(); ++k) {
        EXPECT_EQ(b.events[k].what, a.events[k].what) << k;
        EXPECT_EQ(b.events[k].time, a.events[k].time) << k;
        EXPECT_EQ(b.events[k].refused, a.events[k].refused) << k;
    }
    EXPECT_EQ(b.nailsSet, a.nailsSet);
}
