#include "gantryplan/pipeline/Plan.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Fingerprint.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan {

void PlanSettings::validate() const {
    stitch.validate();
    motion.validate();
    if (!(timeLimitSeconds > 0 && timeLimitSeconds <= kMaxSeconds))
        throw InputError("time limit must be a number of seconds in (0, 1e6]");
    if (!(polishSeconds >= 0 && polishSeconds <= kMaxSeconds)) throw InputError("polish time must be a number of seconds in [0, 1e6]");
    if (threads < 1 || threads > kMaxThreads) throw InputError("threads must be 1.." + std::to_string(kMaxThreads));
    if (!(validationStep == 0 || (validationStep >= kMinValidationStep && validationStep <= 1.0)))
        throw InputError("validation step must be 0 (a quarter voxel) or in [0.0001, 1] m");
    if (!(clearance >= 0 && clearance <= kMaxClearance)) throw InputError("clearance must be a number of metres in [0, 0.5]");
    makeCostMatrixBuilder(costs);  // names the builder when it is unknown
}

CostMapOptions costMapOptions(const PlanSettings& settings, const PlanCallbacks& callbacks) {
    CostMapOptions o;
    o.seed = settings.seed;
    o.threads = settings.threads;
    o.clearance = settings.clearance;
    o.progress = callbacks.pathPairs;
    o.warn = callbacks.warn;
    return o;
}

ToolCollisionChecker clearanceChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& workcell,
                                      const PlanSettings& settings) {
    return ToolCollisionChecker(std::move(map), workcell, settings.clearance, settings.clearance);
}

std::filesystem::path PlanSettings::resolvedModel() const { return model.empty() ? defaultPathAwarePolicyFile() : model; }

std::vector<std::vector<StitchStop>> stitchStops(const Solution& solution) {
    std::vector<std::vector<StitchStop>> tours;
    for (const Tour& t : solution.tours) {
        tours.emplace_back();
        for (const Visit& v : t.visits) tours.back().push_back({v.task, v.passThrough ? 0 : v.nails});
    }
    return tours;
}

Planner::Planner(PlanSettings settings) : settings_(std::move(settings)) {
    settings_.validate();
    const std::filesystem::path model = settings_.resolvedModel();
    const SolverRegistry registry = shippedSolvers(model);
    solver_ = registry.create(settings_.solver);
    if (settings_.polishSeconds > 0) polisher_ = registry.create("ls");
    if (registry.traits(settings_.solver).readsPolicyModel) model_ = model;
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

Plan planWorkcell(const Workcell& w, const PlanSettings& settings, const PlanCallbacks& callbacks) {
    return Planner(settings).plan(w, callbacks);
}

Plan Planner::plan(const Workcell& w, const PlanCallbacks& callbacks) const {
    const PlanSettings& settings = settings_;
    w.validate();
    settings.stitch.validateFor(w);  // before the path costs: a setting the cell cannot honour is refused at once
    Stopwatch total;

    Stopwatch stage;
    const auto map = buildOccupancyMap(w);
    PlanStageSeconds seconds;
    seconds.map = stage.seconds();
    const ToolCollisionChecker realTool = clearanceChecker(map, w, settings);
    PlanSettings used = settings;
    if (used.validationStep <= 0) used.validationStep = 0.25 * realTool.mapResolution();
    // The descents re-validation will check, checked before any planning: a task under an
    // obstacle (or in one) is bad input, refused at once and by name.
    if (const std::vector<int> blocked = nodesWithBlockedVerticalMoves(w, realTool, used.validationStep); !blocked.empty()) {
        std::string names;
        for (size_t k = 0; k < blocked.size() && k < 5; ++k) {
            const int node = blocked[k];
            const Point3 p = node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position;
            std::ostringstream os;
            os << (k ? "; " : "") << (node == 0 ? std::string("the storage") : "task " + std::to_string(node)) << " at (" << p.x
               << ", " << p.y << ", " << p.z << ")";
            names += os.str();
        }
        if (blocked.size() > 5) names += " and " + std::to_string(blocked.size() - 5) + " more";
        throw InputError(w.describe() + ": the tool cannot descend from travel height to " + names +
                         " without meeting occupied map cells");
    }

    stage = Stopwatch();
    const CostMapOptions costOptions = costMapOptions(settings, callbacks);
    PathCostMatrix matrix = buildCached(*makeCostMatrixBuilder(settings.costs), w, costOptions, settings.cache);
    Instance instance = matrix.instance(w);
    std::shared_ptr<const MoveTable> moves;
    if (settings.motion.usesMoveTable()) {
        moves = buildMoveTable(w, map, matrix, settings.motion, settings.stitch, costOptions);
        instance = moves->instance(w);
    }
    seconds.costMatrix = stage.seconds();

    stage = Stopwatch();
    SolveOptions solveOptions;
    solveOptions.timeLimitSeconds = settings.timeLimitSeconds;
    solveOptions.seed = settings.seed;
    SolveResult result = solveValidated(*solver_, instance, solveOptions);
    if (result.stats.status == SolveStatus::NoSolution)
        throw InfeasibleError(w.describe() + ": solver '" + settings.solver + "' found no sequence within " +
                              std::to_string(settings.timeLimitSeconds) + " s");
    std::string label = result.stats.solver;
    if (settings.polishSeconds > 0) {
        SolveOptions polish = solveOptions;
        polish.timeLimitSeconds = settings.polishSeconds;
        polish.warmStart = result.solution;
        const SolveResult better = solveValidated(*polisher_, instance, polish);
        if (better.stats.status != SolveStatus::NoSolution && better.cost < result.cost - 1e-9)
            result.solution = better.solution, result.cost = better.cost;
        label += "+ls";
    }
    seconds.solve = stage.seconds();

    stage = Stopwatch();
    Trajectory trajectory = moves ? stitchMoves(w, stitchStops(result.solution), moves->moves(), settings.stitch,
                                                settings.motion.blendTolerance)
                                  : stitchTrajectory(w, stitchStops(result.solution), matrix.paths(), settings.stitch);
    seconds.stitch = stage.seconds();

    stage = Stopwatch();
    TrajectoryCheck check = validateTrajectory(trajectory, realTool, settings.stitch.limits, used.validationStep);
    seconds.validate = stage.seconds();
    if (!check.valid) throw InternalError(w.describe() + ": the stitched trajectory failed re-validation: " + check.problem);
    if (!executesItsCost(trajectory, settings.motion, moves != nullptr, result.cost))
        throw InternalError(w.describe() + ": the stitched moves differ from the sequence's cost");
    seconds.total = total.seconds();
    Plan plan{w,
              map,
              used,
              model_,
              std::move(matrix),
              std::move(instance),
              std::move(result),
              std::move(label),
              std::move(trajectory),
              std::move(check),
              seconds,
              firstPlanOrigin(w),
              std::nullopt,
              "",
              std::move(moves)};
    plan.id = planFingerprint(plan);
    return plan;
}

CostWording costWording(const Plan& plan) {
    const bool seconds = plan.moves && plan.settings.motion.objective == Objective::Time;
    return seconds ? CostWording{"moves", "s"} : CostWording{"travel", "m"};
}

bool executesItsCost(const Trajectory& trajectory, const MotionSettings& motion, bool onMoveTable, double cost) {
    // Its moves' length (blends only shorten it) or their time.
    const double priced = onMoveTable && motion.objective == Objective::Time ? trajectory.secondsOf(SegmentKind::Travel) : trajectory.travelLength();
    const double slack = 1e-6 * std::max(1.0, cost);
    const bool shortenedByBlends = onMoveTable && motion.objective == Objective::Distance && motion.blendTolerance > 0;
    return shortenedByBlends ? priced <= cost + slack : std::abs(priced - cost) <= slack;
}

PlanOrigin firstPlanOrigin(const Workcell& w) {
    PlanOrigin origin;
    origin.taskIds.push_back(0);
    origin.state.tool.position = w.storage;
    origin.state.magazineNails = w.capacityNails;
    for (size_t i = 0; i < w.tasks.size(); ++i) {
        const int id = static_cast<int>(i) + 1;
        origin.taskIds.push_back(id);
        origin.state.tasks.push_back({id, TaskStatus::Pending, w.tasks[i].demandNails, 0, w.tasks[i].demandNails, w.tasks[i].position});
    }
    return origin;
}

std::string planFingerprint(const Plan& plan) {
    // FNV-1a over what the plan does; two plans share it only when they would run the same.
    std::uint64_t h = kFingerprintSeed;
    auto mix = [&](const std::string& bytes) { h = fnv1a(bytes, h); };
    mix(workcellToJsonText(plan.workcell));
    mix(instanceToJson(plan.instance).dump());
    mix(formatSolution(plan.result.solution, plan.instance.hasStart()));
    char summary[128];
    std::snprintf(summary, sizeof summary, "%.9g %.9g %zu", plan.trajectory.duration(), plan.trajectory.travelLength(),
                  plan.trajectory.segments().size());
    mix(summary);
    mix(executionStateToJson(plan.origin.state).dump());
    if (plan.replan) mix(plan.replan->fromPlan);
    return fingerprintHex(h);
}

}  // namespace gantryplan
