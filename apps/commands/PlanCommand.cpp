// `gantryplan plan`: the main job, end to end (pipeline/Plan.h), printed and written to a folder.
#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/Machine.h"
#include "gantryplan/pipeline/PlanFiles.h"

namespace gantryplan::cli {

namespace {
std::vector<double> xyz(const Point3& p) { return {p.x, p.y, p.z}; }
Point3 vectorOption(const std::vector<double>& v, const char* name) {
    if (v.size() != 3) throw InputError(std::string(name) + " takes three values: x y z");
    return {v[0], v[1], v[2]};
}
}  // namespace

void addPlanCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string scenario, element, cache = ".gantryplan-cache", model, out = "plan-out", machine;
        PlanSettings settings;
        PlanFileOptions files;
        std::vector<double> maxVelocity = xyz(AxisLimits{}.maxVelocity), maxAcceleration = xyz(AxisLimits{}.maxAcceleration);
        // The plan's defaults (PlanSettings::motion), as names.
        std::string objective = toString(MotionSettings::shortestCycle().objective),
                    moves = movesName(MotionSettings::shortestCycle().threeD);
    };
    auto a = std::make_shared<Args>();
    PlanSettings& s = a->settings;
    CLI::App* cmd = app.add_subcommand(
        "plan", "plan a workcell end to end: path costs, sequence, stitched trajectory, exports (default: a shipped scenario)");
    cmd->add_option("--scenario", a->scenario, "workcell file (default: the shipped beams-s123-000.json)");
    cmd->add_option("--element", a->element,
                    "a real element (WUP file): its frame and board layers, phase by phase, nail lines and all, on the machine "
                    "(--machine, default: the shipped default machine); writes plan.json, plan.svg and per phase <phase>.gcode, "
                    "<phase>.csv, <phase>.html (docs/lines.md)");
    cmd->add_option("--costs", s.costs, "travel costs: rrtstar | oracle | euclidean")->capture_default_str();
    cmd->add_option("--cache", a->cache, "cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--solver", s.solver, "sequencing solver: policy | policy-sample | exact | ls | ga | nn | ...")
        ->capture_default_str();
    cmd->add_option("--model", a->model, "policy file for the policy solvers (default: the shipped path-aware.pt)");
    cmd->add_option("--polish", s.polishSeconds, "then improve the sequence with the local search for this many seconds")
        ->capture_default_str()
        ->check(numberIn(0, PlanSettings::kMaxSeconds));
    cmd->add_option("--time-limit", s.timeLimitSeconds, "solver time limit, seconds")->capture_default_str()->check(secondsLimit());
    cmd->add_option("--seed", s.seed, "planner and solver seed")->capture_default_str()->check(seedValue());
    cmd->add_option("--threads", s.threads, "path-planning threads")->capture_default_str()->check(threadCount());
    cmd->add_option("--max-velocity", a->maxVelocity, "per-axis velocity limits x y z, m/s")
        ->expected(3)
        ->capture_default_str()
        ->check(numberIn(1e-3, 100));
    cmd->add_option("--max-acceleration", a->maxAcceleration, "per-axis acceleration limits x y z, m/s^2")
        ->expected(3)
        ->capture_default_str()
        ->check(numberIn(1e-3, 1000));
    cmd->add_option("--approach-speed", s.stitch.approachSpeed, "feed speed of the last part of the descent to the work, m/s")
        ->capture_default_str()
        ->check(numberIn(1e-3, 100));
    cmd->add_option("--approach-standoff", s.stitch.approachStandoff, "height above the work where the feed starts, m")
        ->capture_default_str()
        ->check(numberIn(0, 10));
    cmd->add_option("--nail-seconds", s.stitch.nailSeconds, "dwell per nail shot, s")->capture_default_str()->check(numberIn(0, 3600));
    cmd->add_option("--refill-seconds", s.stitch.refillSeconds, "refill dwell at the storage, s")->capture_default_str()->check(numberIn(0, 86400));
    cmd->add_option("--sample-seconds", a->files.sampleSeconds, "sample interval of trajectory.csv / trajectory.json, s")
        ->capture_default_str()
        ->check(numberIn(1e-3, 3600));
    cmd->add_option("--validation-step", s.validationStep, "re-validation spacing, m (default: a quarter voxel)")
        ->check(numberIn(PlanSettings::kMinValidationStep, 1.0));
    cmd->add_option("--clearance", s.clearance,
                    "what the tool keeps from every obstacle in every move, m (also the machine file's clearance_m)")
        ->capture_default_str()
        ->check(numberIn(0, PlanSettings::kMaxClearance));
    addMotionOptions(*cmd, a->objective, a->moves, s.motion.blendTolerance);
    cmd->add_option("--machine", a->machine,
                    "machine file: its first unit's tool and magazine, travel height, axes, approach, shot and refill times "
                    "replace the workcell's and the defaults (options given here still win)");
    cmd->add_option("--out", a->out, "output folder")->capture_default_str();
    cmd->callback([a, cmd, &exitCode] {
        exitCode = runGuarded([&] {
            Stopwatch clock;
            PlanSettings settings = a->settings;
            settings.stitch.limits.maxVelocity = vectorOption(a->maxVelocity, "--max-velocity");
            settings.stitch.limits.maxAcceleration = vectorOption(a->maxAcceleration, "--max-acceleration");
            settings.cache = a->cache;
            settings.model = a->model;
            settings.motion = MotionSettings::fromNames(a->objective, a->moves, settings.motion.blendTolerance);
            if (!a->element.empty()) {
                if (!a->scenario.empty()) throw InputError("--element and --scenario name two things to plan; give one");
                for (const char* workcellOnly : {"--polish", "--model", "--objective", "--moves", "--blend-tolerance", "--sample-seconds"})
                    if (cmd->count(workcellOnly)) throw InputError(std::string(workcellOnly) + " does not apply to --element (docs/lines.md)");
                // The machine gives the motion; an option given on the command line still wins.
                Machine machine = a->machine.empty() ? defaultMachine() : readMachineFile(a->machine);
                const StitchSettings& st = settings.stitch;
                if (cmd->count("--max-velocity")) machine.maxVelocity = st.limits.maxVelocity;
                if (cmd->count("--max-acceleration")) machine.maxAcceleration = st.limits.maxAcceleration;
                if (cmd->count("--approach-speed")) machine.approachSpeed = st.approachSpeed;
                if (cmd->count("--approach-standoff")) machine.approachStandoff = st.approachStandoff;
                if (cmd->count("--refill-seconds")) machine.refillSeconds = st.refillSeconds;
                if (cmd->count("--nail-seconds"))
                    for (NailingUnit& u : machine.units) u.shotSeconds = st.nailSeconds;
                if (cmd->count("--clearance")) machine.clearance = settings.clearance;
                if (a->out.empty()) throw InputError("--out must name a folder");
                PlanCallbacks callbacks;
                callbacks.pathPairs = progressPrinter("path-cost pairs");
                callbacks.warn = printWarning;
                const ElementPlan plan = planElementFile(a->element, machine, settings, callbacks);
                writeElementPlanFiles(plan, a->out);
                std::cout << elementPlanSummary(plan);
                std::cout << "wrote " << a->out << "/{plan.json, plan.svg, and per phase <phase>.gcode, <phase>.csv, <phase>.html}\n";
                return 0;
            }
            a->files.validate();
            a->files.scenarioFile = a->scenario.empty() ? defaultScenarioFile() : std::filesystem::path(a->scenario);
            Workcell w = readWorkcellFile(a->files.scenarioFile);
            if (!a->machine.empty()) {
                // The machine replaces the defaults; an option given on the command line still wins.
                PlanSettings fromMachine = settings;
                applyMachine(readMachineFile(a->machine), w, fromMachine);
                StitchSettings& st = settings.stitch;
                const StitchSettings& m = fromMachine.stitch;
                if (!cmd->count("--max-velocity")) st.limits.maxVelocity = m.limits.maxVelocity;
                if (!cmd->count("--max-acceleration")) st.limits.maxAcceleration = m.limits.maxAcceleration;
                if (!cmd->count("--approach-speed")) st.approachSpeed = m.approachSpeed;
                if (!cmd->count("--approach-standoff")) st.approachStandoff = m.approachStandoff;
                if (!cmd->count("--nail-seconds")) st.nailSeconds = m.nailSeconds;
                if (!cmd->count("--refill-seconds")) st.refillSeconds = m.refillSeconds;
                if (!cmd->count("--clearance")) settings.clearance = fromMachine.clearance;
            }
            PlanCallbacks callbacks;
            callbacks.pathPairs = progressPrinter("path-cost pairs");
            callbacks.warn = printWarning;
            const Plan plan = planWorkcell(w, settings, callbacks);
            Stopwatch exportClock;
            writePlanFiles(plan, a->out, a->files);
            const double exportSeconds = exportClock.seconds();

            const PlanStageSeconds& st = plan.seconds;
            std::cout << std::fixed << std::setprecision(2);
            std::cout << "scenario " << w.name << ": " << plan.instance.numTasks() << " tasks, " << plan.instance.totalDemand()
                      << " nails, magazine " << plan.instance.capacity() << " nails\n";
            std::cout << "path costs (" << plan.matrix.builder() << (plan.matrix.fromCache ? ", cached" : "")
                      << "): " << plan.matrix.detourPairs() << " of " << plan.matrix.nodes() * (plan.matrix.nodes() - 1) / 2
                      << " moves detour around obstacles\n";
            std::cout << "sequence (" << plan.solverLabel << ", " << toString(plan.result.stats.status) << "):\n"
                      << formatSolution(plan.result.solution);
            if (plan.moves)
                std::cout << "moves (" << plan.settings.motion.describe() << "): " << plan.moves->shapeSummary() << "; "
                          << plan.moves->stoppedCorners << " corners stop to stay clear\n";
            std::cout << costWording(plan).noun << " " << plan.result.cost << " " << costWording(plan).unit << " in "
                      << plan.result.solution.tours.size() << " tours; execution " << plan.trajectory.duration() << " s ("
                      << plan.trajectory.segments().size() << " segments)\n";
            std::cout << "execution by segment:";
            for (const SegmentKind kind : {SegmentKind::Nail, SegmentKind::Approach, SegmentKind::Travel, SegmentKind::Retract,
                                           SegmentKind::Refill})
                std::cout << " " << toString(kind) << " " << plan.trajectory.secondsOf(kind) << " s";
            std::cout << "\n";
            std::cout << "re-validated: " << plan.check.poses << " tool poses collision-free, peak axis velocity "
                      << 100 * plan.check.maxVelocityRatio << " %, acceleration " << 100 * plan.check.maxAccelerationRatio
                      << " % of limits\n";
            std::cout << std::setprecision(3) << "stages: map " << st.map << " s, path costs " << st.costMatrix << " s, solve "
                      << st.solve << " s, stitch " << st.stitch << " s, validate " << st.validate << " s, export "
                      << exportSeconds << " s; total " << clock.seconds() << " s\n";
            std::cout << "wrote " << a->out << "/{plan.json, workcell.json, trajectory.csv, trajectory.json, program.gcode, plan.svg, plan.html}\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
