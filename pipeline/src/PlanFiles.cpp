#include "gantryplan/pipeline/PlanFiles.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Fingerprint.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/lowlevel/TrajectoryExport.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/PlanPicture.h"
#include "gantryplan/pipeline/PlanViewer.h"

namespace gantryplan {

namespace {
// workcell.json as a plan writes it beside plan.json.
std::string workcellFileText(const Workcell& w) { return workcellToJsonText(w) + "\n"; }
}  // namespace

namespace {
nlohmann::json pathJson(const std::vector<Point3>& path) {
    nlohmann::json out = nlohmann::json::array();
    for (const Point3& p : path) out.push_back(point3Json(p));
    return out;
}
std::vector<Point3> readPath(const JsonView& v) {
    std::vector<Point3> path;
    for (size_t k = 0; k < v.size(); ++k) path.push_back(v.at(k).point3());
    return path;
}

// The matrix's paths: each pair once (from < to), and a continued plan's start row.
nlohmann::json matrixPathsJson(const PathCostMatrix& m) {
    nlohmann::json paths = nlohmann::json::array();
    for (int a = 0; a < m.nodes(); ++a)
        for (int b = a + 1; b < m.nodes(); ++b) paths.push_back({{"from", a}, {"to", b}, {"waypoints_m", pathJson(m.path(a, b))}});
    return paths;
}

nlohmann::json replanJson(const Plan& plan) {
    const ReplanRecord& r = *plan.replan;
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& [a, b] : r.paths.replanned) pairs.push_back({a, b});
    nlohmann::json j = {{"from_plan", r.fromPlan},
                        {"state_file", r.stateSource},
                        {"changes", r.changes},
                        {"halt", r.halt},
                        {"paths",
                         {{"kept", r.paths.keptPairs},
                          {"replanned", r.paths.replannedPairs},
                          {"replanned_share", r.paths.replannedShare()},
                          {"new", r.paths.newPairs},
                          {"found_around_the_change", r.paths.repairedAround},
                          {"from_the_tool", r.paths.startPaths},
                          {"replanned_pairs", pairs},
                          {"seconds", r.paths.seconds}}},
                        {"rest_of_plan_m", r.restOfPlanCost ? nlohmann::json(*r.restOfPlanCost) : nlohmann::json()},
                        {"rest_of_plan_kept", r.restOfPlanKept},
                        {"stages_s",
                         {{"paths", r.seconds.paths}, {"solve", r.seconds.solve}, {"stitch", r.seconds.stitch},
                          {"validate", r.seconds.validate}, {"total", r.seconds.total}}}};
    // The lead-in, so that a reader stitches the same trajectory again.
    const Trajectory& t = plan.trajectory;
    nlohmann::json lead = {{"tool_m", point3Json(t.startPosition())}};
    if (!t.segments().empty() && t.segments().front().kind == SegmentKind::Halt) {
        const TrajectorySegment& h = t.segments().front();
        lead["halt"] = {{"node", h.node},
                        {"to_m", point3Json(h.to)},
                        {"entry_speed_m_s", h.entrySpeed},
                        {"peak_speed_m_s", h.peakSpeed},
                        {"acceleration_m_s2", h.acceleration}};
    }
    j["lead_in"] = lead;
    return j;
}

// The trajectory files would hold duration / dt rows: refuse intervals that would make them huge.
constexpr double kMaxSamples = 5e6;
}  // namespace

void PlanFileOptions::validate() const {
    if (!(sampleSeconds > 0) || !std::isfinite(sampleSeconds)) throw InputError("sample interval must be a positive number of seconds");
}

nlohmann::json planToJson(const Plan& plan, const PlanFileOptions& options) {
    const PlanSettings& s = plan.settings;
    nlohmann::json j;
    j["schema"] = kPlanSchema;
    j["version"] = kPlanSchemaVersion;
    j["gantryplan_version"] = gantryplanVersion();
    j["scenario"] = {{"name", plan.workcell.name}, {"file", options.scenarioFile.string()}, {"family", plan.workcell.family}};
    j["settings"] = {{"costs", s.costs},
                     {"solver", s.solver},
                     {"model", plan.model.string()},
                     {"polish_s", s.polishSeconds},
                     {"seed", s.seed},
                     {"max_velocity_m_s", point3Json(s.stitch.limits.maxVelocity)},
                     {"max_acceleration_m_s2", point3Json(s.stitch.limits.maxAcceleration)},
                     {"approach_speed_m_s", s.stitch.approachSpeed},
                     {"approach_standoff_m", s.stitch.approachStandoff},
                     {"nail_s", s.stitch.nailSeconds},
                     {"refill_s", s.stitch.refillSeconds},
                     {"validation_step_m", s.validationStep},
                     {"clearance_m", s.clearance},
                     {"objective", toString(s.motion.objective)},
                     {"moves", movesName(s.motion.threeD)},
                     {"blend_tolerance_m", s.motion.blendTolerance}};
    if (plan.moves)
        j["moves"] = {{"direct", plan.moves->count(MoveShape::Direct)}, {"hop", plan.moves->count(MoveShape::Hop)},
                      {"lift", plan.moves->count(MoveShape::Lift)},     {"skirt", plan.moves->count(MoveShape::Skirt)},
                      {"around", plan.moves->count(MoveShape::Around)},
                      {"chained", plan.moves->chained()},               {"blended_corners", plan.moves->blendedCorners},
                      {"stopped_corners", plan.moves->stoppedCorners},  {"seconds", plan.moves->seconds}};
    j["plan_id"] = plan.id;
    j["workcell_file"] = kPlanWorkcellFile;
    // The workcell file's bytes as written beside it: a plan read with another cell's file is refused.
    j["workcell_fingerprint"] = fingerprintHex(fnv1a(workcellFileText(plan.workcell)));
    j["solver_label"] = plan.solverLabel;
    j["instance"] = instanceToJson(plan.instance);
    j["solution"] = solutionToJson(plan.instance, plan.result);
    j["cost_matrix"] = {{"builder", plan.matrix.builder()},
                        {"from_cache", plan.matrix.fromCache},
                        {"detour_pairs", plan.matrix.detourPairs()},
                        {"straight_pairs", plan.matrix.straightPairs()},
                        {"paths", matrixPathsJson(plan.matrix)}};
    if (plan.matrix.hasStart()) {
        nlohmann::json start = nlohmann::json::array();
        for (int b = 0; b < plan.matrix.nodes(); ++b) start.push_back(pathJson(plan.matrix.startPath(b)));
        j["cost_matrix"]["start"] = {{"point_m", point3Json(plan.matrix.startPoint())}, {"paths", start}};
    }
    j["origin"] = {{"task_ids", plan.origin.taskIds}, {"state", executionStateToJson(plan.origin.state)}};
    if (plan.replan) j["replan"] = replanJson(plan);
    const Trajectory& t = plan.trajectory;
    j["trajectory"] = {{"duration_s", t.duration()},
                       {"travel_m", t.travelLength()},
                       {"path_m", t.pathLength()},
                       {"segments", t.segments().size()},
                       {"seconds_by_segment",
                        {{"nail", t.secondsOf(SegmentKind::Nail)},
                         {"approach", t.secondsOf(SegmentKind::Approach)},
                         {"travel", t.secondsOf(SegmentKind::Travel)},
                         {"retract", t.secondsOf(SegmentKind::Retract)},
                         {"refill", t.secondsOf(SegmentKind::Refill)},
                         {"halt", t.secondsOf(SegmentKind::Halt)}}},
                       {"validation",
                        {{"valid", plan.check.valid},
                         {"poses_checked", plan.check.poses},
                         {"max_velocity_ratio", plan.check.maxVelocityRatio},
                         {"max_acceleration_ratio", plan.check.maxAccelerationRatio}}}};
    const PlanStageSeconds& st = plan.seconds;
    j["stages_s"] = {{"map", st.map},         {"cost_matrix", st.costMatrix}, {"solve", st.solve},
                     {"stitch", st.stitch},   {"validate", st.validate},      {"total", st.total}};
    return j;
}

namespace {
PlanProgressView planProgressView(const Plan& plan) {
    PlanProgressView view;
    for (size_t k = 1; k < plan.origin.taskIds.size(); ++k) view.taskLabels.push_back(plan.origin.taskIds[k]);
    for (const TaskProgress& t : plan.origin.state.tasks) {
        if (t.status == TaskStatus::Cancelled) view.cancelledTasks.push_back({t.task, t.position});
        else if (t.owedNails == 0) view.doneTasks.push_back({t.task, t.position});
    }
    view.tool = plan.origin.state.tool.position;
    view.addedBoxes = plan.replan->addedBoxes;
    view.addedCylinders = plan.replan->addedCylinders;
    return view;
}
}  // namespace

std::vector<NamedFile> renderPlanFiles(const Plan& plan, const PlanFileOptions& options) {
    options.validate();
    if (plan.trajectory.duration() / options.sampleSeconds > kMaxSamples)
        throw InputError("sample interval " + std::to_string(options.sampleSeconds) + " s would write more than " +
                         std::to_string(static_cast<long long>(kMaxSamples)) + " trajectory samples");
    const Workcell& w = plan.workcell;
    std::ostringstream distance, time;
    const CostWording cost = costWording(plan);
    distance << std::fixed << std::setprecision(2) << cost.noun << " " << plan.result.cost << " " << cost.unit;
    time << std::fixed << std::setprecision(1) << "execution " << plan.trajectory.duration() << " s";
    std::vector<std::string> legend{distance.str(), time.str()};
    std::optional<PlanProgressView> progress;
    if (plan.replan) {
        progress = planProgressView(plan);
        std::ostringstream owed, paths;
        owed << plan.origin.state.owedNails() << " nails owed, " << progress->doneTasks.size() << " tasks done before";
        paths << "paths: " << plan.replan->paths.replannedPairs << " of " << plan.replan->paths.keptPairs + plan.replan->paths.replannedPairs
              << " replanned";
        legend.insert(legend.begin(), {"continues plan " + plan.replan->fromPlan, owed.str(), paths.str()});
    }
    const PlanProgressView* view = progress ? &*progress : nullptr;
    const std::string costs = plan.moves ? plan.instance.costSource() + " (" + plan.settings.motion.describe() + ")" : plan.matrix.builder();
    const PlanPanel panel{w.name + " — " + plan.solverLabel + " on " + costs + " costs",
                          plan.moves ? tourPaths(*plan.moves, plan.result.solution) : tourPaths(plan.matrix, plan.result.solution), legend};
    // The exports name tasks by their ids in the job (the same as the plan's own for a first plan).
    const Trajectory exported = plan.trajectory.withNodeIds(plan.origin.taskIds);
    const std::string html = planHtml(
        planViewScene(w, *plan.map, panel.tourPaths, plan.result.solution, exported, panel.title, panel.legend, {}, view));
    return {{"plan.json", planToJson(plan, options).dump(1) + "\n"},
            {kPlanWorkcellFile, workcellFileText(w)},
            {"trajectory.csv", trajectoryToCsv(exported, options.sampleSeconds)},
            {"trajectory.json", trajectoryToJointTrajectoryJson(exported, options.sampleSeconds, "workcell").dump(1) + "\n"},
            {"program.gcode", trajectoryToGcode(exported, w.name + ", " + plan.solverLabel, plan.replan.has_value())},
            {"plan.svg", planSvg(w, {panel}, view)},
            {"plan.html", html}};
}

void writePlanFiles(const Plan& plan, const std::filesystem::path& folder, const PlanFileOptions& options) {
    writeFileSetAtomically(folder, renderPlanFiles(plan, options), "plan.json");
}

}  // namespace gantryplan

namespace gantryplan {

Plan readPlanFile(const std::filesystem::path& file) {
    const std::string name = file.string();
    const nlohmann::json doc = parseJsonText(readTextFile(file), name);
    const JsonView root(doc, name);
    root.requireSchema(kPlanSchema, kPlanSchemaVersion);
    const std::string id = root.string("plan_id");
    const std::filesystem::path workcellFile = file.parent_path() / root.string("workcell_file");
    const std::string workcellText = readTextFile(workcellFile);
    if (root.has("workcell_fingerprint") && root.string("workcell_fingerprint") != fingerprintHex(fnv1a(workcellText)))
        root.at("workcell_fingerprint")
            .fail("does not match " + workcellFile.string() + ": that file is not the workcell this plan was made for (another scenario's, or edited)");
    const Workcell workcell = workcellFromJson(parseJsonText(workcellText, workcellFile.string()), workcellFile);

    const JsonView set = root.at("settings");
    PlanSettings settings;
    settings.costs = set.string("costs");
    settings.solver = set.string("solver");
    const std::filesystem::path model = set.string("model");
    settings.polishSeconds = set.number("polish_s");
    settings.seed = static_cast<std::uint64_t>(set.integer("seed"));
    settings.stitch.limits.maxVelocity = set.at("max_velocity_m_s").point3();
    settings.stitch.limits.maxAcceleration = set.at("max_acceleration_m_s2").point3();
    settings.stitch.approachSpeed = set.number("approach_speed_m_s");
    settings.stitch.approachStandoff = set.number("approach_standoff_m");
    settings.stitch.nailSeconds = set.number("nail_s");
    settings.stitch.refillSeconds = set.number("refill_s");
    settings.validationStep = set.number("validation_step_m");
    // Plans made before the clearance existed kept none.
    settings.clearance = set.has("clearance_m") ? set.number("clearance_m") : 0.0;
    if (!(settings.clearance >= 0 && settings.clearance <= PlanSettings::kMaxClearance))
        set.at("clearance_m").fail("must be a number of metres in [0, 0.5]");
    // Plans made before these settings existed moved in the travel plane, by distance, with stops.
    settings.motion = MotionSettings{};
    if (set.has("objective")) {
        try {
            settings.motion.objective = parseObjective(set.string("objective"));
        } catch (const InputError& e) {
            set.at("objective").fail(e.what());
        }
    }
    if (set.has("moves")) {
        try {
            settings.motion.threeD = parseMoves(set.string("moves"));
        } catch (const InputError& e) {
            set.at("moves").fail(e.what());
        }
    }
    if (set.has("blend_tolerance_m")) settings.motion.blendTolerance = set.number("blend_tolerance_m");
    try {
        settings.stitch.validate();
    } catch (const InputError& e) {
        set.fail(e.what());
    }

    const Instance instance = instanceFromJson(root.at("instance").raw(), name + " (instance)");
    SolveResult result;
    const JsonView sol = root.at("solution");
    result.solution = solutionFromJson(sol.raw(), name + " (solution)");
    result.cost = sol.number("distance_m");
    result.stats.solver = sol.string("solver");
    const std::string status = sol.string("status");
    result.stats.status = status == "optimal" ? SolveStatus::Optimal : status == "feasible" ? SolveStatus::Feasible : SolveStatus::NoSolution;
    result.stats.seconds = sol.number("time_s");
    if (sol.optionalNumber("lower_bound_m")) result.stats.lowerBound = sol.number("lower_bound_m");
    if (const ValidationReport report = validateSolution(instance, result.solution); !report.valid())
        sol.at("tours").fail("is not a solution of the plan's instance: " + report.summary());

    // The matrix from its own paths, held to every matrix's guarantees, and pricing the instance.
    const JsonView cm = root.at("cost_matrix");
    PathCostMatrix matrix(cm.string("builder"), workcell);
    const JsonView paths = cm.at("paths");
    const long long n = matrix.nodes();
    if (static_cast<long long>(paths.size()) != n * (n - 1) / 2)
        paths.fail("has " + std::to_string(paths.size()) + " moves, the workcell has " + std::to_string(n * (n - 1) / 2) + " pairs");
    for (size_t k = 0; k < paths.size(); ++k) {
        const JsonView e = paths.at(k);
        const long long a = e.integer("from"), b = e.integer("to");
        if (a < 0 || b <= a || b >= n) e.fail("names nodes outside 0.." + std::to_string(n - 1));
        matrix.setPath(static_cast<int>(a), static_cast<int>(b), readPath(e.at("waypoints_m")));
    }
    if (cm.has("start")) {
        const JsonView start = cm.at("start");
        matrix.setStart(start.at("point_m").point3());
        const JsonView row = start.at("paths");
        if (static_cast<long long>(row.size()) != n) row.fail("must hold one path to every node");
        for (size_t k = 0; k < row.size(); ++k) matrix.setStartPath(static_cast<int>(k), readPath(row.at(k)));
    }
    try {
        matrix.finish(workcell);
    } catch (const Error& e) {
        paths.fail(std::string("do not make a path-cost matrix: ") + e.what());
    }
    const JsonView origin = root.at("origin");
    PlanOrigin planOrigin;
    planOrigin.state = executionStateFromJson(origin.at("state").raw(), name + " (origin.state)");
    planOrigin.state.source.clear();
    const JsonView ids = origin.at("task_ids");
    for (size_t k = 0; k < ids.size(); ++k) planOrigin.taskIds.push_back(static_cast<int>(ids.at(k).integer()));
    if (static_cast<long long>(planOrigin.taskIds.size()) != n) ids.fail("must name the job's task of every node");
    for (int taskId : planOrigin.taskIds)
        if (taskId < 0 || taskId > static_cast<int>(planOrigin.state.tasks.size())) ids.fail("names a task the job does not have");

    // The trajectory, stitched again from the sequence (and a continued plan's lead-in).
    std::optional<ReplanRecord> replan;
    std::optional<StitchOrigin> stitchOrigin;
    if (root.has("replan")) {
        const JsonView r = root.at("replan");
        replan.emplace();
        replan->fromPlan = r.string("from_plan");
        replan->stateSource = r.string("state_file");
        const JsonView changes = r.at("changes");
        for (size_t k = 0; k < changes.size(); ++k) replan->changes.push_back(changes.at(k).string());
        replan->halt = r.string("halt");
        const JsonView p = r.at("paths");
        replan->paths.keptPairs = static_cast<int>(p.integer("kept"));
        replan->paths.replannedPairs = static_cast<int>(p.integer("replanned"));
        replan->paths.newPairs = static_cast<int>(p.integer("new"));
        replan->paths.repairedAround = static_cast<int>(p.integer("found_around_the_change"));
        replan->paths.startPaths = static_cast<int>(p.integer("from_the_tool"));
        replan->restOfPlanCost = r.optionalNumber("rest_of_plan_m");
        replan->restOfPlanKept = r.at("rest_of_plan_kept").boolean();
        const JsonView lead = r.at("lead_in");
        Trajectory leadIn(lead.at("tool_m").point3());
        if (lead.has("halt")) {
            const JsonView h = lead.at("halt");
            try {
                leadIn.appendHalt(static_cast<int>(h.integer("node")), 0, h.at("to_m").point3(), h.number("entry_speed_m_s"),
                                  h.number("peak_speed_m_s"), h.number("acceleration_m_s2"));
            } catch (const Error& e) {
                h.fail(e.what());
            }
        }
        stitchOrigin = StitchOrigin{leadIn, matrix.startPaths(), {}};
    }
    // A plan that moved in 3D or by time sequenced on the move table its settings make of the
    // matrix (deterministic: made again here; a continued plan's with its start moves).
    const auto map = buildOccupancyMap(workcell);
    std::shared_ptr<const MoveTable> moves;
    if (settings.motion.usesMoveTable()) {
        try {
            settings.motion.validate();
            const std::optional<Point3> rest = stitchOrigin ? std::optional<Point3>(stitchOrigin->leadIn.endPosition()) : std::nullopt;
            moves = buildMoveTable(workcell, map, matrix, settings.motion, settings.stitch, costMapOptions(settings), rest);
        } catch (const InputError& e) {
            set.fail(e.what());
        }
    }
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            const double priced = moves ? (a == b ? 0.0 : moves->cost(std::min(a, b), std::max(a, b))) : matrix.cost(a, b);
            if (std::abs(priced - instance.cost(a, b)) > 1e-6 * (1 + instance.cost(a, b)))
                paths.fail(std::string(moves ? "and the plan's moves" : "") + " do not price the plan's instance (" + std::to_string(a) +
                           " -> " + std::to_string(b) + ")");
        }
    if (instance.hasStart() != matrix.hasStart()) cm.fail("and the instance disagree on the plan's start");

    if (replan.has_value() != instance.hasStart()) root.fail("has a start state exactly when it continues a plan ('replan')");
    if (moves && stitchOrigin) stitchOrigin->movesFromStart = moves->startMoves();
    const StitchOrigin* from = stitchOrigin ? &*stitchOrigin : nullptr;
    Trajectory trajectory = moves ? stitchMoves(workcell, stitchStops(result.solution), moves->moves(), settings.stitch,
                                                settings.motion.blendTolerance, from)
                                  : stitchTrajectory(workcell, stitchStops(result.solution), matrix.paths(), settings.stitch, from);
    const JsonView t = root.at("trajectory");
    auto same = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); };
    if (!same(trajectory.duration(), t.number("duration_s")) || !same(trajectory.travelLength(), t.number("travel_m")) ||
        static_cast<long long>(trajectory.segments().size()) != t.integer("segments"))
        t.fail("is not the trajectory of the plan's own sequence (was plan.json edited?)");
    TrajectoryCheck check;
    const JsonView v = t.at("validation");
    check.valid = v.at("valid").boolean();
    check.poses = v.integer("poses_checked");
    check.maxVelocityRatio = v.number("max_velocity_ratio");
    check.maxAccelerationRatio = v.number("max_acceleration_ratio");
    PlanStageSeconds seconds;
    const JsonView st = root.at("stages_s");
    seconds = {st.number("map"), st.number("cost_matrix"), st.number("solve"), st.number("stitch"), st.number("validate"), st.number("total")};
    Plan plan{workcell,
              map,
              settings,
              model,
              std::move(matrix),
              instance,
              std::move(result),
              root.string("solver_label"),
              std::move(trajectory),
              check,
              seconds,
              std::move(planOrigin),
              std::move(replan),
              id,
              std::move(moves)};
    return plan;
}

}  // namespace gantryplan
