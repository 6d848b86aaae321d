#include "gantryplan/pipeline/Replan.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/DeliveryFlow.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/lowlevel/MoveShaper.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan {

namespace {
bool finite(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
double norm(const Point3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
bool samePoint(const Point3& a, const Point3& b, double tolerance = 1e-9) { return euclideanDistance(a, b) <= tolerance; }

std::string describe(const Point3& p) {
    std::ostringstream s;
    s.precision(4);
    s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return s.str();
}

// The plan's segment at `time`: the last that starts at or before it.
const TrajectorySegment* segmentAt(const Trajectory& t, double time) {
    const auto& segments = t.segments();
    auto it = std::upper_bound(segments.begin(), segments.end(), time, [](double v, const TrajectorySegment& s) { return v < s.startTime; });
    return it == segments.begin() ? nullptr : &*std::prev(it);
}

// ---- the state against the plan ------------------------------------------------------------

// The state as the continuation starts from: checked against the plan, the tool read off the
// plan's trajectory when the state gives a time or an event, positions and statuses settled.
ExecutionState fitState(const Plan& plan, const ExecutionState& given) {
    ExecutionState s = given;
    if (given.planId != plan.id)
        given.fail("plan_id", "is '" + given.planId + "': a state of another plan (this plan is '" + plan.id + "')");
    const std::vector<TaskProgress>& known = plan.origin.state.tasks;
    if (given.tasks.size() < known.size())
        given.fail("tasks", "lists " + std::to_string(given.tasks.size()) + " tasks, the plan has " + std::to_string(known.size()) +
                                " (every task must be listed)");
    const Workcell& w = plan.workcell;
    for (size_t k = 0; k < s.tasks.size(); ++k) {
        TaskProgress& t = s.tasks[k];
        const std::string field = "tasks[" + std::to_string(k) + "]";
        if (k < known.size()) {
            const TaskProgress& planned = known[k];
            if (t.status == TaskStatus::Added)
                given.fail(field + ".status", "is 'added', but task " + std::to_string(t.task) + " is one of the plan's");
            if (t.demandNails != planned.demandNails)
                given.fail(field + ".demand_nails", "is " + std::to_string(t.demandNails) + ", the plan's task " + std::to_string(t.task) +
                                                        " needs " + std::to_string(planned.demandNails));
            if (finite(t.position) && !samePoint(t.position, planned.position, 1e-6))
                given.fail(field + ".position_m", "is " + describe(t.position) + ", the plan's task " + std::to_string(t.task) + " is at " +
                                                      describe(planned.position));
            t.position = planned.position;
        } else {
            if (t.status != TaskStatus::Added)
                given.fail(field + ".status", "is '" + toString(t.status) + "', but task " + std::to_string(t.task) +
                                                  " is not in the plan: a new task is 'added'");
            const Point3& p = t.position;
            if (p.x < w.workspaceMin.x || p.x > w.workspaceMax.x || p.y < w.workspaceMin.y || p.y > w.workspaceMax.y ||
                p.z < w.workspaceMin.z || p.z > w.travelHeight)
                given.fail(field + ".position_m", "is " + describe(p) + ", outside the workspace below the travel height");
            if (t.demandNails <= 0) given.fail(field + ".demand_nails", "must be at least 1 for an added task");
        }
        if (t.status == TaskStatus::Failed) t.doneNails = 0;  // what was set does not count
    }
    if (s.magazineNails > w.capacityNails)
        given.fail("magazine_nails", "is " + std::to_string(s.magazineNails) + ", more than the magazine's " + std::to_string(w.capacityNails));
    // Where the tool is: read off the plan when the state says when.
    if (given.tool.planEvent) {
        const std::vector<double> times = planEventTimes(plan);
        if (*given.tool.planEvent >= static_cast<int>(times.size()))
            given.fail("tool.event", "is " + std::to_string(*given.tool.planEvent) + ", the plan has events 0.." + std::to_string(times.size() - 1));
        const double t = times[static_cast<size_t>(*given.tool.planEvent)];
        if (given.tool.planTime && std::abs(*given.tool.planTime - t) > 1e-6)
            given.fail("tool.time_s", "is " + std::to_string(*given.tool.planTime) + " s, but event " + std::to_string(*given.tool.planEvent) +
                                          " is at " + std::to_string(t) + " s");
        s.tool.planTime = t;
    }
    if (s.tool.planTime) {
        const double t = *s.tool.planTime;
        if (t > plan.trajectory.duration() + 1e-9)
            given.fail("tool.time_s", "is " + std::to_string(t) + " s, after the plan's end at " + std::to_string(plan.trajectory.duration()) + " s");
        const TrajectoryState at = plan.trajectory.stateAt(t);
        if (finite(given.tool.position) && !samePoint(given.tool.position, at.position, 1e-3))
            given.fail("tool.position_m", "is " + describe(given.tool.position) + ", but the plan has the tool at " + describe(at.position) +
                                              " at " + std::to_string(t) + " s");
        if (norm(given.tool.velocity) > 0 && !samePoint(given.tool.velocity, at.velocity, 1e-3))
            given.fail("tool.velocity_m_s", "is " + describe(given.tool.velocity) + ", but the plan has " + describe(at.velocity) + " at " +
                                                std::to_string(t) + " s");
        s.tool.position = at.position;
        s.tool.velocity = at.velocity;
    } else if (!finite(s.tool.position)) {
        given.fail("tool", "needs position_m, time_s or event (where the tool is)");
    }
    return s;
}

// ---- the world after the change ------------------------------------------------------------

Workcell changedWorld(const Workcell& planned, const WorldChange& change) {
    Workcell w = planned;
    if (change.workcell) {
        const Workcell& u = *change.workcell;
        const std::string source = change.workcellSource.empty() ? "the updated workcell" : change.workcellSource;
        auto require = [&](bool same, const std::string& what) {
            if (!same) throw InputError(source + ": its " + what + " differs from the plan's (only obstacles and the map may change)");
        };
        require(samePoint(u.storage, planned.storage), "storage");
        require(samePoint(u.workspaceMin, planned.workspaceMin) && samePoint(u.workspaceMax, planned.workspaceMax), "workspace");
        require(u.travelHeight == planned.travelHeight, "travel height");
        require(u.tool.kind == planned.tool.kind && u.tool.sizeX == planned.tool.sizeX && u.tool.sizeY == planned.tool.sizeY &&
                    u.tool.radius == planned.tool.radius && u.tool.height == planned.tool.height,
                "tool");
        require(u.capacityNails == planned.capacityNails, "capacity");
        require(u.resolution == planned.resolution, "resolution");
        w.boxes = u.boxes;
        w.cylinders = u.cylinders;
        w.meshes = u.meshes;
        w.octomapFile = u.octomapFile;
    }
    if (change.map) w.octomapFile = std::filesystem::absolute(*change.map);
    for (const BoxObstacle& b : change.addBoxes) w.boxes.push_back(b);
    for (const CylinderObstacle& c : change.addCylinders) w.cylinders.push_back(c);
    return w;
}

bool sameBox(const BoxObstacle& a, const BoxObstacle& b) { return samePoint(a.min, b.min) && samePoint(a.max, b.max); }
bool sameCylinder(const CylinderObstacle& a, const CylinderObstacle& b) {
    return a.x == b.x && a.y == b.y && a.radius == b.radius && a.zMin == b.zMin && a.zMax == b.zMax;
}

// ---- bringing the tool to rest -------------------------------------------------------------

struct Halt {
    Trajectory leadIn;
    Point3 rest;
    std::string description;
    // The travel leg the tool is on, from where it rests: forward to the leg's end and back to
    // its beginning, each with the plan's node there (-1: none).
    std::vector<Point3> ahead, behind;
    int aheadNode = -1, behindNode = -1;
};

// The node whose column (from its work point up to the travel height) holds `point`: where a
// travel leg ends, at the travel point in the plane model, at the standoff point in 3D.
int planNodeAt(const Plan& plan, const Point3& point) {
    const Workcell& w = plan.workcell;
    for (int node = 0; node <= static_cast<int>(w.tasks.size()); ++node) {
        const Point3 work = node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position;
        if (std::abs(work.x - point.x) <= 1e-7 && std::abs(work.y - point.y) <= 1e-7 && point.z >= work.z - 1e-7 &&
            point.z <= w.travelHeight + 1e-7)
            return node;
    }
    return -1;
}

// `liveNodeOf[k]`: the continuation's node of the plan's node k (0 when it has none): the halt's
// segments are part of the continuation and name its nodes.
// `live`: the updated workcell `realTool` checks against.
Halt haltTool(const Plan& plan, const Workcell& live, const ExecutionState& state, const ToolCollisionChecker& realTool, double step,
              const AxisLimits& limits, const std::vector<int>& liveNodeOf) {
    Halt h{Trajectory(state.tool.position), state.tool.position, "at rest", {}, {}, -1, -1};
    const Point3 p = state.tool.position, v = state.tool.velocity;
    // No axis of the plan's machine moves faster than its limit: a state that says so is wrong.
    const double vi[3] = {v.x, v.y, v.z}, vmax[3] = {limits.maxVelocity.x, limits.maxVelocity.y, limits.maxVelocity.z};
    for (int i = 0; i < 3; ++i)
        if (std::abs(vi[i]) > vmax[i] * (1 + 1e-6) + 1e-9)
            state.fail("tool.velocity_m_s", "is " + describe(v) + ": " + std::to_string(std::abs(vi[i])) + " m/s on " + "xyz"[i] +
                                                " is above the plan's axis limit of " + std::to_string(vmax[i]) + " m/s");
    if (!realTool.isFree(p))
    {
        // Name what the tool meets: an obstacle dropped on it is the change's doing, not the pose's.
        const std::string obstacle = live.obstacleAt(p);
        state.fail("tool.position_m", "is " + describe(p) + ", where the tool " +
                                          (obstacle.empty() ? std::string("collides with the updated workcell or leaves its workspace")
                                                            : "meets " + obstacle + " of the updated workcell (move the tool or the obstacle)"));
    }
    const double speed = norm(v);
    const TrajectorySegment* seg = state.tool.planTime ? segmentAt(plan.trajectory, *state.tool.planTime) : nullptr;
    const int node = seg ? liveNodeOf.at(static_cast<size_t>(seg->node)) : 0;
    if (speed > 1e-9) {
        const Point3 u{v.x / speed, v.y / speed, v.z / speed};
        double a = 0;
        // A straight piece under way is finished; a blend piece (curved) brakes along its tangent.
        if (seg && !seg->isDwell() && seg->length() > 0 && seg->profile != SegmentProfile::ConstantAcceleration) {
            a = seg->acceleration;
            // The rest of the move was checked when planned; it still has to be free now, and long
            // enough to stop in (a piece of a blended move ends at a corner's speed, not at rest).
            const double left = euclideanDistance(p, seg->to);
            if (realTool.isSegmentFree(p, seg->to, step) && left > 1e-12 && speed * speed / (2 * a) <= left + 1e-12) {
                h.leadIn.appendHalt(node, 0, seg->to, speed, seg->peakSpeed, a);
                h.description = "finishes the move under way";
            }
        } else {
            a = std::numeric_limits<double>::infinity();
            const double amax[3] = {limits.maxAcceleration.x, limits.maxAcceleration.y, limits.maxAcceleration.z};
            const double ui[3] = {u.x, u.y, u.z};
            for (int i = 0; i < 3; ++i)
                if (std::abs(ui[i]) > 1e-15) a = std::min(a, amax[i] / std::abs(ui[i]));
        }
        if (h.leadIn.segments().empty()) {
            const double braking = speed * speed / (2 * a);
            const Point3 to{p.x + u.x * braking, p.y + u.y * braking, p.z + u.z * braking};
            if (braking > 1e-12) {
                if (!realTool.isSegmentFree(p, to, step))
                    throw InfeasibleError("the tool, moving at " + std::to_string(speed) + " m/s from " + describe(p) +
                                          ", cannot stop short of the change: braking takes " + std::to_string(braking) + " m");
                h.leadIn.appendHalt(node, 0, to, speed, speed, a);
                h.description = "brakes";
            }
        }
        h.rest = h.leadIn.endPosition();
    }
    // The travel leg the tool is on (consecutive travel segments serving one stop). A continued
    // plan's halt under way leads into its first move: that move is the leg ahead.
    const auto& segments = plan.trajectory.segments();
    const size_t at = seg ? static_cast<size_t>(seg - segments.data()) : 0;
    const bool haltIntoMove = seg && seg->kind == SegmentKind::Halt && at + 1 < segments.size() &&
                              segments[at + 1].kind == SegmentKind::Travel;
    if (seg && (seg->kind == SegmentKind::Travel || haltIntoMove)) {
        const TrajectorySegment& leg = haltIntoMove ? segments[at + 1] : *seg;
        auto sameLeg = [&](size_t k) {
            return segments[k].kind == SegmentKind::Travel && segments[k].tour == leg.tour && segments[k].stop == leg.stop;
        };
        size_t first = haltIntoMove ? at + 1 : at, last = first;
        while (first > 0 && sameLeg(first - 1)) --first;
        while (last + 1 < segments.size() && sameLeg(last + 1)) ++last;
        h.ahead.push_back(h.rest);
        if (!samePoint(h.rest, segments[at].to)) h.ahead.push_back(segments[at].to);
        for (size_t k = at + 1; k <= last; ++k) h.ahead.push_back(segments[k].to);
        h.aheadNode = planNodeAt(plan, segments[last].to);
        if (!haltIntoMove) {  // behind a halt is the plan before the one continued: not this plan's
            h.behind.push_back(h.rest);
            for (size_t k = at + 1; k-- > first;) h.behind.push_back(segments[k].from);
            h.behindNode = planNodeAt(plan, segments[first].from);
        }
        // The braked tool lies between the points; a finished move rests on the next one.
        if (h.behind.size() >= 2 && samePoint(h.behind[0], h.behind[1])) h.behind.erase(h.behind.begin() + 1);
    }
    return h;
}

// ---- the rest of the continued plan --------------------------------------------------------

// The continued plan's remaining sequence on the continuation's instance: the rest of the tour
// under way from the stop it serves (that stop less the shots it has had), then the later
// tours. Its own deliveries when they still fit the state; otherwise the same routes with the
// deliveries a max-flow finds (or with a refill first). None when nothing fits.
std::optional<Solution> restOfPlan(const Plan& plan, double time, const Instance& cont, const std::vector<int>& liveNodeOfJobTask) {
    const Solution& sol = plan.result.solution;
    if (sol.tours.empty()) return std::nullopt;
    const TrajectorySegment* seg = segmentAt(plan.trajectory, time);
    size_t tour = 0, from = 0;
    if (seg && time >= plan.trajectory.duration() - 1e-12) {
        tour = sol.tours.size();
    } else if (seg) {
        tour = static_cast<size_t>(seg->tour);
        const bool startOfTour = seg->kind == SegmentKind::Refill || seg->kind == SegmentKind::Halt ||
                                 (seg->kind == SegmentKind::Retract && seg->node == 0);
        from = seg->stop >= 0 ? static_cast<size_t>(seg->stop) : startOfTour ? 0 : sol.tours[tour].visits.size();
    }
    int shotsInVisit = 0;
    for (const TrajectorySegment& s : plan.trajectory.segments())
        if (s.kind == SegmentKind::Nail && s.tour == static_cast<int>(tour) && s.stop == static_cast<int>(from) &&
            s.startTime + s.duration <= time + 1e-12)
            ++shotsInVisit;
    auto live = [&](int planNode) { return liveNodeOfJobTask.at(static_cast<size_t>(plan.origin.taskIds.at(static_cast<size_t>(planNode)))); };
    std::vector<std::vector<Visit>> routes(1);
    for (size_t k = tour; k < sol.tours.size(); ++k) {
        if (k > tour) routes.emplace_back();
        const auto& visits = sol.tours[k].visits;
        for (size_t v = k == tour ? from : 0; v < visits.size(); ++v) {
            Visit visit = visits[v];
            if (k == tour && v == from) visit.nails -= shotsInVisit;
            const int node = live(visit.task);
            if (node <= 0 || visit.passThrough || visit.nails <= 0) continue;
            visit.task = node;
            routes.back().push_back(visit);
        }
    }
    Solution exact;
    for (const auto& r : routes) exact.tours.push_back(Tour{r});
    // Later tours that lost every visit disappear (the first stays: it is the way home).
    exact.tours.erase(std::remove_if(exact.tours.begin() + 1, exact.tours.end(), [](const Tour& t) { return t.visits.empty(); }),
                      exact.tours.end());
    if (validateSolution(cont, exact).valid()) return exact;
    // The same routes with deliveries that fit what is owed now.
    auto withFlow = [&](std::vector<std::vector<int>> nodes, std::vector<int> capacities) -> std::optional<Solution> {
        const auto nails = assignDeliveries(nodes, cont.demands(), capacities);
        if (!nails) return std::nullopt;
        Solution s;
        for (size_t r = 0; r < nodes.size(); ++r) {
            Tour t;
            for (size_t k = 0; k < nodes[r].size(); ++k)
                if ((*nails)[r][k] > 0) t.visits.push_back(Visit::delivery(nodes[r][k], (*nails)[r][k]));
            if (!t.visits.empty() || r == 0) s.tours.push_back(std::move(t));
        }
        if (!validateSolution(cont, s).valid()) return std::nullopt;
        return s;
    };
    std::vector<std::vector<int>> nodes;
    for (const Tour& t : exact.tours) {
        nodes.emplace_back();
        for (const Visit& v : t.visits) nodes.back().push_back(v.task);
    }
    std::vector<int> capacities(nodes.size(), cont.capacity());
    capacities[0] = cont.firstTourCapacity();
    if (auto s = withFlow(nodes, capacities)) return s;
    nodes.insert(nodes.begin(), std::vector<int>{});  // a refill first: every route then has a full magazine
    capacities.assign(nodes.size(), cont.capacity());
    capacities[0] = cont.firstTourCapacity();
    return withFlow(nodes, capacities);
}

// What the state changes against what the plan expected at that time.
void describeTaskChanges(const Plan& plan, const ExecutionState& state, std::vector<std::string>& changes) {
    std::optional<ExecutionState> expected;
    if (state.tool.planTime) expected = executionStateAt(plan, *state.tool.planTime);
    for (const TaskProgress& t : state.tasks) {
        const std::string id = "task " + std::to_string(t.task);
        const TaskProgress* planned = expected && t.task <= static_cast<int>(expected->tasks.size()) ? &expected->task(t.task) : nullptr;
        switch (t.status) {
            case TaskStatus::Added: changes.push_back(id + " added: " + std::to_string(t.owedNails) + " nails at " + describe(t.position)); break;
            case TaskStatus::Failed: changes.push_back(id + " failed: all " + std::to_string(t.owedNails) + " nails owed again"); break;
            case TaskStatus::Cancelled:
                if (!planned || planned->status != TaskStatus::Cancelled) changes.push_back(id + " cancelled");
                break;
            default:
                if (planned && planned->owedNails != t.owedNails)
                    changes.push_back(id + ": " + std::to_string(t.owedNails) + " nails owed, the plan expected " + std::to_string(planned->owedNails));
        }
    }
    if (expected && expected->magazineNails != state.magazineNails)
        changes.push_back("magazine: " + std::to_string(state.magazineNails) + " nails, the plan expected " +
                          std::to_string(expected->magazineNails));
}

double defaultTimeLimit(int owedTasks) { return owedTasks <= 20 ? 0.15 : 0.6; }
}  // namespace

void ReplanSettings::validate() const {
    if (!std::isfinite(timeLimitSeconds)) throw InputError("time limit must be a number of seconds (0: automatic, < 0: none)");
    if (threads < 1) throw InputError("threads must be at least 1");
}

Replanner::Replanner(ReplanSettings settings) : settings_(std::move(settings)) {
    settings_.validate();
    model_ = settings_.model.empty() ? defaultPathAwarePolicyFile() : settings_.model;
    const SolverRegistry registry = shippedSolvers(model_);
    solver_ = registry.create(settings_.solver);
    readsModel_ = registry.traits(settings_.solver).readsPolicyModel;
}

Replanner::~Replanner() = default;

Plan Replanner::continuePlan(const Plan& plan, const ExecutionState& given, const WorldChange& change, const PlanCallbacks& callbacks) const {
    Stopwatch total;
    const ExecutionState state = fitState(plan, given);
    ReplanRecord record;
    record.fromPlan = plan.id;
    record.stateSource = given.source;

    // The world after the change, holding what is still owed. With nothing owed the continuation
    // only brings the tool home: its workcell keeps one task of no demand at the storage.
    Workcell live = changedWorld(plan.workcell, change);
    live.tasks.clear();
    std::vector<int> taskIds{0};
    std::vector<int> liveNodeOf(state.tasks.size() + 1, -1);
    liveNodeOf[0] = 0;
    for (const TaskProgress& t : state.tasks)
        if (t.owedNails > 0 && t.status != TaskStatus::Cancelled) {
            live.tasks.push_back({t.position, t.owedNails});
            taskIds.push_back(t.task);
            liveNodeOf[static_cast<size_t>(t.task)] = static_cast<int>(taskIds.size()) - 1;
        }
    if (live.tasks.empty()) {
        live.tasks.push_back({live.storage, 0});
        taskIds.push_back(0);
    }
    live.validateValues();  // a task a new obstacle covers is infeasible (below), not bad input
    for (const BoxObstacle& b : live.boxes)
        if (std::none_of(plan.workcell.boxes.begin(), plan.workcell.boxes.end(), [&](const BoxObstacle& o) { return sameBox(o, b); }))
            record.addedBoxes.push_back(b), record.changes.push_back("obstacle '" + b.label + "' added: box " + describe(b.min) + " to " + describe(b.max));
    for (const CylinderObstacle& c : live.cylinders)
        if (std::none_of(plan.workcell.cylinders.begin(), plan.workcell.cylinders.end(), [&](const CylinderObstacle& o) { return sameCylinder(o, c); }))
            record.addedCylinders.push_back(c), record.changes.push_back("obstacle '" + c.label + "' added: cylinder at (" + std::to_string(c.x) +
                                                                         ", " + std::to_string(c.y) + "), radius " + std::to_string(c.radius));
    if (live.octomapFile != plan.workcell.octomapFile)
        record.changes.push_back("map: " + (live.octomapFile ? live.octomapFile->string() : std::string("none")));
    describeTaskChanges(plan, state, record.changes);

    Stopwatch stage;
    const auto map = buildOccupancyMap(live);
    PlanStageSeconds seconds;
    seconds.map = stage.seconds();
    const ToolCollisionChecker realTool = clearanceChecker(map, live, plan.settings);
    PlanSettings settings = plan.settings;
    settings.solver = settings_.solver;
    settings.seed = settings_.seed;
    settings.polishSeconds = 0;
    settings.threads = settings_.threads;
    const double step = settings.validationStep > 0 ? settings.validationStep : 0.25 * realTool.mapResolution();
    settings.validationStep = step;

    // Where the tool comes to rest, and whether every owed task can still be worked.
    std::vector<int> liveNodeOfPlanNode(plan.origin.taskIds.size(), 0);
    for (size_t k = 1; k < plan.origin.taskIds.size(); ++k)
        if (const int job = plan.origin.taskIds[k]; job > 0) liveNodeOfPlanNode[k] = std::max(0, liveNodeOf.at(static_cast<size_t>(job)));
    const Halt halt = haltTool(plan, live, state, realTool, step, settings.stitch.limits, liveNodeOfPlanNode);
    record.halt = halt.description;
    const Point3 above{halt.rest.x, halt.rest.y, live.travelHeight};
    // The continuation's node of a plan node (-1: none, e.g. a cancelled task's).
    auto liveNodeOfPlan = [&](int planNode) {
        if (planNode < 0) return -1;
        const int job = plan.origin.taskIds.at(static_cast<size_t>(planNode));
        return job == 0 && planNode == 0 ? 0 : job > 0 ? liveNodeOf.at(static_cast<size_t>(job)) : -1;
    };
    // How the tool reaches the travel height: straight up (or down) where that is free; a plan
    // moving in 3D may have stopped under an arm or above one it was lifting over, and then follows
    // the move it was on to its end, or back to its start, and up or down there.
    std::vector<Point3> exit;
    if (!samePoint(halt.rest, above, 1e-9) && !realTool.isSegmentFree(halt.rest, above, step)) {
        const std::string blocked = "the tool at rest at " + describe(halt.rest) + " cannot reach the travel height: something is " +
                                    (halt.rest.z < live.travelHeight ? "above" : "below") + " it";
        if (!plan.moves) throw InfeasibleError(blocked);  // plane moves rise and descend in free columns only
        const std::pair<const std::vector<Point3>*, int> legs[2] = {{&halt.ahead, halt.aheadNode}, {&halt.behind, halt.behindNode}};
        for (const auto& [leg, planNode] : legs) {
            const int node = liveNodeOfPlan(planNode);
            if (leg->size() < 2 || node < 0) continue;
            std::vector<Point3> way = *leg;
            appendDistinct(way, live.travelPoint(node));
            if (realTool.isPathFree(way, step)) {
                exit = std::move(way);
                break;
            }
        }
        if (exit.empty()) throw InfeasibleError(blocked + ", and the move it was on is blocked");
    }
    for (int node = 0; node <= static_cast<int>(live.tasks.size()); ++node) {
        const Point3 work = node == 0 ? live.storage : live.tasks[static_cast<size_t>(node - 1)].position;
        if (node > 0 && live.tasks[static_cast<size_t>(node - 1)].demandNails == 0) continue;
        if (!realTool.isSegmentFree(live.travelPoint(node), work, step))
            throw InfeasibleError(node == 0 ? "the storage is covered: the tool cannot descend to " + describe(work)
                                            : "task " + std::to_string(taskIds[static_cast<size_t>(node)]) + " (" +
                                                  std::to_string(live.tasks[static_cast<size_t>(node - 1)].demandNails) +
                                                  " nails owed) is covered: the tool cannot descend to " + describe(work));
    }

    // Path costs: the plan's, re-checked; the start row from where the tool rests.
    stage = Stopwatch();
    std::vector<int> previousNode(taskIds.size(), -1);
    std::vector<int> planNodeOfJobTask(liveNodeOf.size(), -1);
    for (size_t k = 0; k < plan.origin.taskIds.size(); ++k)
        if (k == 0 || plan.origin.taskIds[k] > 0) planNodeOfJobTask.at(static_cast<size_t>(plan.origin.taskIds[k])) = static_cast<int>(k);
    for (size_t k = 0; k < taskIds.size(); ++k)
        if (k == 0 || taskIds[k] > 0) previousNode[k] = planNodeOfJobTask.at(static_cast<size_t>(taskIds[k]));
    MatrixStart start{exit.empty() ? above : exit.back(), {}, exit};
    auto candidate = [&](const std::vector<Point3>& path, int planNode) {
        const int node = liveNodeOfPlan(planNode);
        if (node >= 0 && path.size() >= 2) start.candidates.push_back({node, path});
    };
    if (samePoint(halt.rest, above, 1e-9)) {
        candidate(halt.ahead, halt.aheadNode);
        candidate(halt.behind, halt.behindNode);
    }
    const CostMapOptions costOptions = costMapOptions(settings, callbacks);
    PathCostMatrix matrix = [&] {
        try {
            return updatePathCosts(PreviousMatrix{plan.matrix, plan.workcell, plan.map, previousNode}, live, costOptions, start, record.paths);
        } catch (const UnreachableTaskError& e) {
            std::string which;
            for (int node : e.nodes())
                which += (which.empty() ? "" : ", ") +
                         (node == 0 ? std::string("the storage from the tool's position") : "task " + std::to_string(taskIds.at(static_cast<size_t>(node))));
            throw InfeasibleError("no collision-free path reaches " + which + " any more (" + e.what() + ")");
        }
    }();
    seconds.costMatrix = stage.seconds();
    record.seconds.paths = seconds.costMatrix;

    // A plan that moved in 3D or by time continues on the move table of the updated world, its
    // first moves from where the tool rests (priced under the plan's objective).
    std::shared_ptr<const MoveTable> moves;
    if (plan.moves) moves = buildMoveTable(live, map, matrix, settings.motion, settings.stitch, costOptions, halt.rest);
    StartState startState;
    startState.magazineNails = state.magazineNails;
    startState.costToNodeMetres = moves ? moves->startCosts() : matrix.startCosts();
    startState.position = halt.rest;
    const Instance instance = (moves ? moves->instance(live) : matrix.instance(live)).withStart(startState);

    // The sequence from the state: the solver's, unless the rest of the plan is as cheap.
    stage = Stopwatch();
    const std::optional<Solution> rest = state.tool.planTime ? restOfPlan(plan, *state.tool.planTime, instance, liveNodeOf) : std::nullopt;
    SolveOptions options;
    int owedTasks = 0;
    for (int i = 1; i <= instance.numTasks(); ++i) owedTasks += instance.demand(i) > 0;
    options.timeLimitSeconds = settings_.timeLimitSeconds > 0    ? settings_.timeLimitSeconds
                               : settings_.timeLimitSeconds == 0 ? defaultTimeLimit(owedTasks)
                                                                 : 0.0;  // none: iteration budgets only
    options.seed = settings_.seed;
    options.iterationLimit = settings_.iterations;
    if (rest) options.warmStart = *rest;
    if (options.timeLimitSeconds > 0) settings.timeLimitSeconds = options.timeLimitSeconds;
    SolveResult result = solveValidated(*solver_, instance, options);
    std::string label = result.stats.solver;
    if (rest) {
        record.restOfPlanCost = solutionCost(instance, *rest);
        if (result.stats.status == SolveStatus::NoSolution || *record.restOfPlanCost <= result.cost + 1e-9) {
            record.restOfPlanKept = true;
            if (result.stats.status == SolveStatus::NoSolution) result.stats.status = SolveStatus::Feasible;
            result.solution = *rest;
            result.cost = *record.restOfPlanCost;
            label = "rest of the plan (" + label + " found nothing cheaper)";
        }
    }
    if (result.stats.status == SolveStatus::NoSolution)
        throw InfeasibleError("solver '" + settings_.solver + "' found no continuation within " + std::to_string(options.timeLimitSeconds) + " s");
    seconds.solve = stage.seconds();
    record.seconds.solve = seconds.solve;

    stage = Stopwatch();
    const StitchOrigin origin{halt.leadIn, matrix.startPaths(), moves ? moves->startMoves() : std::vector<NodeMove>{}};
    Trajectory trajectory = moves ? stitchMoves(live, stitchStops(result.solution), moves->moves(), settings.stitch,
                                                settings.motion.blendTolerance, &origin)
                                  : stitchTrajectory(live, stitchStops(result.solution), matrix.paths(), settings.stitch, &origin);
    seconds.stitch = stage.seconds();
    record.seconds.stitch = seconds.stitch;

    stage = Stopwatch();
    TrajectoryCheck check = validateTrajectory(trajectory, realTool, settings.stitch.limits, step, state.tool.velocity);
    seconds.validate = stage.seconds();
    record.seconds.validate = seconds.validate;
    if (!check.valid) throw InternalError(live.name + ": the continuation failed re-validation: " + check.problem);
    if (!executesItsCost(trajectory, settings.motion, moves != nullptr, result.cost))
        throw InternalError(live.name + ": the continuation's moves differ from its sequence's cost");
    seconds.total = total.seconds();
    record.seconds.total = seconds.total;

    Plan out{std::move(live),
             map,
             settings,
             readsModel_ ? model_ : std::filesystem::path(),
             std::move(matrix),
             instance,
             std::move(result),
             std::move(label),
             std::move(trajectory),
             std::move(check),
             seconds,
             PlanOrigin{state, std::move(taskIds)},
             std::move(record),
             "",
             std::move(moves)};
    out.id = planFingerprint(out);
    return out;
}

Plan replanFromState(const Plan& plan, const ExecutionState& state, const WorldChange& change, const ReplanSettings& settings,
                     const PlanCallbacks& callbacks) {
    ReplanSettings s = settings;
    if (s.model.empty() && !plan.model.empty()) s.model = plan.model;
    return Replanner(s).continuePlan(plan, state, change, callbacks);
}

void parseObstacle(const std::string& text, const std::string& option, WorldChange& change) {
    const size_t colon = text.find(':');
    const std::string kind = text.substr(0, colon);
    if (colon == std::string::npos || (kind != "box" && kind != "cylinder"))
        throw InputError(option + ": '" + text + "' is not box:x0,y0,z0,x1,y1,z1 or cylinder:x,y,radius,z0,z1");
    std::string numbers = text.substr(colon + 1), label;
    if (const size_t second = numbers.find(':'); second != std::string::npos) label = numbers.substr(second + 1), numbers.resize(second);
    std::vector<double> v;
    std::stringstream ss(numbers);
    for (std::string item; std::getline(ss, item, ',');) {
        char* end = nullptr;
        const double d = std::strtod(item.c_str(), &end);
        if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(d))
            throw InputError(option + ": '" + item + "' in '" + text + "' is not a number");
        if (std::abs(d) > WorkcellBounds::maxCoordinateMetres)
            throw InputError(option + ": " + item + " in '" + text + "' is beyond +-" + std::to_string(static_cast<long long>(WorkcellBounds::maxCoordinateMetres)) +
                             " m, the bound of every workcell coordinate");
        v.push_back(d);
    }
    const size_t expected = kind == "box" ? 6 : 5;
    if (v.size() != expected)
        throw InputError(option + ": '" + text + "' has " + std::to_string(v.size()) + " numbers, a " + kind + " takes " + std::to_string(expected));
    const int count = static_cast<int>(change.addBoxes.size() + change.addCylinders.size()) + 1;
    if (label.empty()) label = "added obstacle " + std::to_string(count);
    if (kind == "box") {
        const BoxObstacle b{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, label};
        if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z)) throw InputError(option + ": '" + text + "' needs x0 < x1, y0 < y1, z0 < z1");
        change.addBoxes.push_back(b);
    } else {
        const CylinderObstacle c{v[0], v[1], v[2], v[3], v[4], label};
        if (!(c.radius > 0 && c.zMin < c.zMax)) throw InputError(option + ": '" + text + "' needs radius > 0 and z0 < z1");
        change.addCylinders.push_back(c);
    }
}

}  // namespace gantryplan
