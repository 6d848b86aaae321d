// `gantryplan plan`: the main job, end to end. Workcell -> path-cost matrix (cached) -> SDVRP
// sequence -> stitched, time-parameterised trajectory -> independent re-validation -> exports.
#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "PlanPicture.h"
#include "PlanViewer.h"
#include "costmap/CostMatrixCache.h"
#include "environments/WorkcellMap.h"
#include "highlevel/AtomicFile.h"
#include "highlevel/InputError.h"
#include "highlevel/InstanceJson.h"
#include "highlevel/SolutionJson.h"
#include "highlevel/Stopwatch.h"
#include "lowlevel/ToolCollisionChecker.h"
#include "lowlevel/TrajectoryExport.h"
#include "lowlevel/TrajectoryStitcher.h"
#include "lowlevel/TrajectoryValidator.h"

namespace gantryplan::cli {

namespace {
inline constexpr const char* kPlanSchema = "gantryplan.plan";
inline constexpr int kPlanSchemaVersion = 1;

Point3 vectorOption(const std::vector<double>& v, const char* name) {
    if (v.size() != 3) throw InputError(std::string(name) + " takes three values: x y z");
    return {v[0], v[1], v[2]};
}

std::vector<std::vector<StitchStop>> stopsOf(const Solution& solution) {
    std::vector<std::vector<StitchStop>> tours;
    for (const Tour& t : solution.tours) {
        tours.emplace_back();
        for (const Visit& v : t.visits) tours.back().push_back({v.task, v.passThrough ? 0 : v.nails});
    }
    return tours;
}

nlohmann::json pointJson(const Point3& p) { return {p.x, p.y, p.z}; }
}  // namespace

void addPlanCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string scenario, costs = "rrtstar", cache = ".gantryplan-cache", solver = "policy-multistart", model, out = "plan-out";
        double timeLimit = 60.0, polishSeconds = 0;
        std::uint64_t seed = 1;
        StitchSettings stitch;
        std::vector<double> maxVelocity{1.0, 1.0, 0.5}, maxAcceleration{2.0, 2.0, 1.0};
        double sampleSeconds = 0.05, validationStep = 0;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "plan", "plan a workcell end to end: path costs, sequence, stitched trajectory, exports (default: a shipped scenario)");
    cmd->add_option("--scenario", a->scenario, "workcell file (default: environments/scenarios/beams-s123-000.json)");
    cmd->add_option("--costs", a->costs, "travel costs: rrtstar | oracle | euclidean")->capture_default_str();
    cmd->add_option("--cache", a->cache, "cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--solver", a->solver, "sequencing solver: policy | policy-sample | exact | ls | ga | nn | ...")
        ->capture_default_str();
    cmd->add_option("--model", a->model, "policy file for the policy solvers (default: models/path-aware.pt)");
    cmd->add_option("--polish", a->polishSeconds, "then improve the sequence with the local search for this many seconds")
        ->capture_default_str();
    cmd->add_option("--time-limit", a->timeLimit, "solver time limit, seconds")->capture_default_str();
    cmd->add_option("--seed", a->seed, "planner and solver seed")->capture_default_str();
    cmd->add_option("--max-velocity", a->maxVelocity, "per-axis velocity limits x y z, m/s")->expected(3)->capture_default_str();
    cmd->add_option("--max-acceleration", a->maxAcceleration, "per-axis acceleration limits x y z, m/s^2")
        ->expected(3)
        ->capture_default_str();
    cmd->add_option("--approach-speed", a->stitch.approachSpeed, "feed speed of the last part of the descent to the work, m/s")
        ->capture_default_str();
    cmd->add_option("--approach-standoff", a->stitch.approachStandoff, "height above the work where the feed starts, m")
        ->capture_default_str();
    cmd->add_option("--nail-seconds", a->stitch.nailSeconds, "dwell per nail shot, s")->capture_default_str();
    cmd->add_option("--refill-seconds", a->stitch.refillSeconds, "refill dwell at the storage, s")->capture_default_str();
    cmd->add_option("--sample-seconds", a->sampleSeconds, "sample interval of trajectory.csv / trajectory.json, s")
        ->capture_default_str();
    cmd->add_option("--validation-step", a->validationStep, "re-validation spacing, m (default: a quarter voxel)");
    cmd->add_option("--out", a->out, "output folder")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            Stopwatch total;
            a->stitch.limits.maxVelocity = vectorOption(a->maxVelocity, "--max-velocity");
            a->stitch.limits.maxAcceleration = vectorOption(a->maxAcceleration, "--max-acceleration");
            a->stitch.validate();
            if (!(a->sampleSeconds > 0)) throw InputError("--sample-seconds must be positive");
            if (a->polishSeconds < 0) throw InputError("--polish must not be negative");
            const std::filesystem::path model = a->model.empty() ? defaultPathAwarePolicyFile() : std::filesystem::path(a->model);
            const SolverRegistry registry = solverRegistryWithPolicy(model);
            const auto solver = registry.create(a->solver);
            const std::filesystem::path scenario = a->scenario.empty() ? defaultScenarioFile() : std::filesystem::path(a->scenario);

            Stopwatch stage;
            const Workcell w = readWorkcellFile(scenario);
            const auto map = buildOccupancyMap(w);
            const double loadSeconds = stage.seconds();

            stage = Stopwatch();
            CostMapOptions costOptions;
            costOptions.seed = a->seed;
            costOptions.progress = [](int done, int total) { printProgress("path-cost pairs", done, total); };
            const PathCostMatrix matrix = buildCached(*makeCostMatrixBuilder(a->costs), w, costOptions, a->cache);
            const double costSeconds = stage.seconds();
            const Instance inst = matrix.instance(w);

            stage = Stopwatch();
            SolveOptions solveOptions;
            solveOptions.timeLimitSeconds = a->timeLimit;
            solveOptions.seed = a->seed;
            SolveResult result = solveValidated(*solver, inst, solveOptions);
            if (a->polishSeconds > 0) {
                SolveOptions polish = solveOptions;
                polish.timeLimitSeconds = a->polishSeconds;
                polish.warmStart = result.solution;
                const SolveResult better = solveValidated(*registry.create("ls"), inst, polish);
                if (better.cost < result.cost - 1e-9) result.solution = better.solution, result.cost = better.cost;
                result.stats.solver += "+ls";
            }
            const double solveSeconds = stage.seconds();

            stage = Stopwatch();
            const Trajectory trajectory = stitchTrajectory(w, stopsOf(result.solution), matrix.paths, a->stitch);
            const double stitchSeconds = stage.seconds();

            stage = Stopwatch();
            const ToolCollisionChecker realTool(map, w, 0.0);
            const double step = a->validationStep > 0 ? a->validationStep : 0.25 * realTool.mapResolution();
            const TrajectoryCheck check = validateTrajectory(trajectory, realTool, a->stitch.limits, step);
            const double validateSeconds = stage.seconds();
            if (!check.valid) throw std::runtime_error("the stitched trajectory failed re-validation: " + check.problem);
            if (std::abs(trajectory.travelLength() - result.cost) > 1e-6 * std::max(1.0, result.cost))
                throw std::runtime_error("the stitched travel length differs from the sequence's cost");

            stage = Stopwatch();
            const std::filesystem::path out(a->out);
            nlohmann::json plan;
            plan["schema"] = kPlanSchema;
            plan["version"] = kPlanSchemaVersion;
            plan["gantryplan_version"] = GANTRYPLAN_VERSION;
            plan["scenario"] = {{"name", w.name}, {"file", scenario.string()}, {"family", w.family}};
            plan["settings"] = {{"costs", a->costs},
                                {"solver", a->solver},
                                {"model", solver->name().rfind("policy", 0) == 0 ? model.string() : ""},
                                {"polish_s", a->polishSeconds},
                                {"seed", a->seed},
                                {"max_velocity_m_s", pointJson(a->stitch.limits.maxVelocity)},
                                {"max_acceleration_m_s2", pointJson(a->stitch.limits.maxAcceleration)},
                                {"approach_speed_m_s", a->stitch.approachSpeed},
                                {"approach_standoff_m", a->stitch.approachStandoff},
                                {"nail_s", a->stitch.nailSeconds},
                                {"refill_s", a->stitch.refillSeconds},
                                {"validation_step_m", step}};
            plan["instance"] = instanceToJson(inst);
            plan["solution"] = solutionToJson(inst, result);
            plan["cost_matrix"] = {{"builder", matrix.builder}, {"from_cache", matrix.fromCache},
                                   {"detour_pairs", matrix.detourPairs}, {"straight_pairs", matrix.straightPairs}};
            plan["trajectory"] = {{"duration_s", trajectory.duration()},
                                  {"travel_m", trajectory.travelLength()},
                                  {"path_m", trajectory.pathLength()},
                                  {"segments", trajectory.segments().size()},
                                  {"validation",
                                   {{"valid", check.valid},
                                    {"poses_checked", check.poses},
                                    {"max_velocity_ratio", check.maxVelocityRatio},
                                    {"max_acceleration_ratio", check.maxAccelerationRatio}}}};
            const std::string csv = trajectoryToCsv(trajectory, a->sampleSeconds);
            const std::string joint = trajectoryToJointTrajectoryJson(trajectory, a->sampleSeconds, "workcell").dump(1) + "\n";
            const std::string gcode = trajectoryToGcode(trajectory, w.name + ", " + solver->name());
            std::ostringstream distance, time;
            distance << std::fixed << std::setprecision(2) << "travel " << result.cost << " m";
            time << std::fixed << std::setprecision(1) << "execution " << trajectory.duration() << " s";
            const PlanPanel panel{w.name + " — " + result.stats.solver + " on " + matrix.builder + " costs",
                                  tourPaths(matrix, result.solution), {distance.str(), time.str()}};
            const std::string svg = planSvg(w, {panel});
            const std::string html = planHtml(planViewScene(w, *map, matrix, result.solution, trajectory, panel.title, panel.legend));
            const double exportSeconds = stage.seconds();
            plan["stages_s"] = {{"load", loadSeconds},       {"cost_matrix", costSeconds}, {"solve", solveSeconds},
                                {"stitch", stitchSeconds},   {"validate", validateSeconds}, {"export", exportSeconds},
                                {"total", total.seconds()}};
            writeFileAtomically(out / "trajectory.csv", csv);
            writeFileAtomically(out / "trajectory.json", joint);
            writeFileAtomically(out / "program.gcode", gcode);
            writeFileAtomically(out / "plan.svg", svg);
            writeFileAtomically(out / "plan.html", html);
            writeFileAtomically(out / "plan.json", plan.dump(1) + "\n");  // last: its presence means a complete plan

            std::cout << std::fixed << std::setprecision(2);
            std::cout << "scenario " << w.name << ": " << inst.numTasks() << " tasks, " << inst.totalDemand() << " nails, magazine "
                      << inst.capacity() << " nails\n";
            std::cout << "path costs (" << matrix.builder << (matrix.fromCache ? ", cached" : "") << "): " << matrix.detourPairs
                      << " of " << matrix.nodes() * (matrix.nodes() - 1) / 2 << " moves detour around obstacles\n";
            std::cout << "sequence (" << result.stats.solver << ", " << toString(result.stats.status) << "):\n"
                      << formatSolution(result.solution);
            std::cout << "travel " << result.cost << " m in " << result.solution.tours.size() << " tours; execution "
                      << trajectory.duration() << " s (" << trajectory.segments().size() << " segments)\n";
            std::cout << "re-validated: " << check.poses << " tool poses collision-free, peak axis velocity "
                      << 100 * check.maxVelocityRatio << " %, acceleration " << 100 * check.maxAccelerationRatio << " % of limits\n";
            std::cout << std::setprecision(3) << "stages: load " << loadSeconds << " s, path costs " << costSeconds << " s, solve "
                      << solveSeconds << " s, stitch " << stitchSeconds << " s, validate " << validateSeconds << " s, export "
                      << exportSeconds << " s; total " << total.seconds() << " s\n";
            std::cout << "wrote " << out.string() << "/{plan.json, trajectory.csv, trajectory.json, program.gcode, plan.svg, plan.html}\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
