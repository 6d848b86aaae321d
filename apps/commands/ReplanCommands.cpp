// `gantryplan state` (a plan's execution state at a time) and `gantryplan replan` (continue a plan
// from a state after a change): pipeline/Replan.h, printed and written.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/PlanFiles.h"
#include "gantryplan/pipeline/Replan.h"

namespace gantryplan::cli {

namespace {
void printState(const ExecutionState& s) {
    int done = 0, partly = 0, owedTasks = 0;
    for (const TaskProgress& t : s.tasks) {
        done += t.status == TaskStatus::Done;
        partly += t.status == TaskStatus::Partial;
        owedTasks += t.owedNails > 0;
    }
    const Point3& p = s.tool.position;
    const double speed = std::sqrt(s.tool.velocity.x * s.tool.velocity.x + s.tool.velocity.y * s.tool.velocity.y +
                                   s.tool.velocity.z * s.tool.velocity.z);
    std::cout << std::fixed << std::setprecision(3) << "tool at (" << p.x << ", " << p.y << ", " << p.z << ")";
    if (speed > 0) std::cout << " moving at " << speed << " m/s";
    std::cout << "; magazine " << s.magazineNails << " nails; " << s.owedNails() << " nails owed at " << owedTasks << " tasks (" << done
              << " done, " << partly << " partly done)\n";
}
}  // namespace

void addStateCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string plan, out;
        double time = -1;
        int event = -1;
        std::string element, machine, phase, cache = ".gantryplan-cache";
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("state", "a plan's execution state at a time or event, as a replan reads it (docs/replanning.md)");
    cmd->add_option("--plan", a->plan, "plan.json of the plan that runs (required but with --element)");
    cmd->add_option("--element", a->element,
                    "a real element's plan instead (WUP, planned as plan --element plans it; --machine, --cache): where it stands "
                    "--time s into --phase (docs/lines.md)");
    cmd->add_option("--machine", a->machine, "with --element: the machine file (default: the shipped default machine)");
    cmd->add_option("--cache", a->cache, "with --element: cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--phase", a->phase, "with --element: the phase (frame, PLI1, ...)");
    auto* time = cmd->add_option("--time", a->time, "seconds into the plan's trajectory (with --element: into the phase's)")->check(numberIn(0, 1e9));
    auto* event = cmd->add_option("--event", a->event, "the plan's event (trajectory.json events[k]): the state as it starts")->check(integerIn(0, 100000000));
    time->excludes(event);
    cmd->add_option("--out", a->out, "state file to write")->required();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            if (!a->element.empty()) {
                if (!a->plan.empty() || a->event >= 0) throw InputError("--plan and --event do not apply to --element (docs/lines.md)");
                if (a->phase.empty() || a->time < 0) throw InputError("--element needs --phase and --time");
                PlanSettings settings;
                settings.cache = a->cache;
                const Machine machine = a->machine.empty() ? defaultMachine() : readMachineFile(a->machine);
                const ElementPlan plan = planElementFile(a->element, machine, settings);
                const size_t phase = phaseNamed(plan, a->phase);
                const ElementStop stop = elementStopAt(plan, phase, a->time);
                writeFileAtomically(a->out, elementStopJsonText(plan, stop));
                std::cout << std::fixed << std::setprecision(3) << plan.elementName << " phase " << a->phase << " at " << a->time << " s: tool at ("
                          << stop.tool.x << ", " << stop.tool.y << ", " << stop.tool.z << "), magazine " << stop.magazineNails << " nails; "
                          << stop.nailsSet() << " of " << plan.phases[phase].instance->totalNails() << " nails set\n";
                std::cout << "wrote " << a->out << "\n";
                return 0;
            }
            if (a->plan.empty()) throw InputError("--plan is required (or --element)");
            if (a->time < 0 && a->event < 0) throw InputError("state: give --time or --event");
            const Plan plan = readPlanFile(a->plan);
            const ExecutionState state = a->event >= 0 ? executionStateAtEvent(plan, a->event) : executionStateAt(plan, a->time);
            writeExecutionStateFile(a->out, state);
            std::cout << "plan " << plan.id << " at " << std::fixed << std::setprecision(3) << *state.tool.planTime << " s of "
                      << plan.trajectory.duration() << " s: ";
            printState(state);
            std::cout << "wrote " << a->out << "\n";
            return 0;
        });
    });
}

namespace {
// replan --element: the element planned as plan --element plans it, stopped and continued.
template <typename Args>
int continueElement(const Args& a, const CLI::App& cmd) {
    for (const char* other : {"--plan", "--state", "--workcell", "--map", "--model", "--iterations", "--sample-seconds"})
        if (cmd.count(other)) throw InputError(std::string(other) + " does not apply to --element (docs/lines.md)");
    if (a.phase.empty()) throw InputError("--element needs --phase: the phase it stopped in");
    PlanSettings settings;
    settings.cache = a.cache;
    settings.seed = a.settings.seed;
    settings.threads = a.settings.threads;
    settings.solver = a.settings.solver;
    if (a.settings.timeLimitSeconds > 0) settings.timeLimitSeconds = a.settings.timeLimitSeconds;
    // What the disruption says is read before the element is planned: a bad option fails at once.
    ElementDisruption d;
    d.time = a.time;
    for (const std::string& f : a.failedNails) {
        const size_t colon = f.find(':');
        const std::vector<int> v = colon == std::string::npos ? std::vector<int>{} : parseIntList(f.substr(0, colon) + "," + f.substr(colon + 1), "--failed-nail");
        if (v.size() != 2) throw InputError("--failed-nail takes TASK:NAIL, e.g. 12:3; got '" + f + "'");
        d.failedNails.push_back({v[0], v[1]});
    }
    d.cancelledTasks = a.cancelledTasks;
    WorldChange change;
    for (const std::string& o : a.obstacles) parseObstacle(o, "--add-obstacle", change);
    if (!change.addCylinders.empty()) throw InputError("--add-obstacle with --element takes boxes (box:x0,y0,z0,x1,y1,z1)");
    d.addedBoxes = change.addBoxes;
    std::vector<std::vector<double>> lines;
    for (const std::string& l : a.addedLines) {
        std::vector<double> v;
        for (const std::string& item : splitCommaList(l, "--add-line")) {
            size_t used = 0;
            double x = 0;
            try {
                x = std::stod(item, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != item.size() || !std::isfinite(x)) throw InputError("--add-line takes X0,Y0,X1,Y1,SPACING in m; got '" + l + "'");
            v.push_back(x);
        }
        if (v.size() != 5 || !(v[4] > 0)) throw InputError("--add-line takes X0,Y0,X1,Y1,SPACING (SPACING > 0) in m; got '" + l + "'");
        if (nailCount(std::hypot(v[2] - v[0], v[3] - v[1]), v[4], NailSpacingRule::AtMost) > 10000)
            throw InputError("--add-line asks for more than 10000 nails: '" + l + "'");
        lines.push_back(v);
    }
    const Machine machine = a.machine.empty() ? defaultMachine() : readMachineFile(a.machine);
    PlanCallbacks callbacks;
    callbacks.pathPairs = progressPrinter("path-cost pairs");
    callbacks.warn = printWarning;
    const ElementPlan plan = planElementFile(a.element, machine, settings, callbacks);
    d.phase = phaseNamed(plan, a.phase);
    const double z = plan.phases[d.phase].workcell.tasks.front().position.z;  // the phase's work height on the table
    for (const std::vector<double>& v : lines) {
        ElementTask t;
        t.what = "added line";
        for (const Point3& p : nailPositions({v[0], v[1], z}, {v[2], v[3], z}, v[4], machine.nailSpacing)) t.nails.push_back(p);
        d.addedTasks.push_back(std::move(t));
    }
    const ElementPlan next = continueElementPlan(plan, d, callbacks);
    writeElementPlanFiles(next, a.out);
    std::cout << elementPlanSummary(next);
    std::cout << "wrote " << a.out << "/{plan.json, plan.svg, and per phase <phase>.gcode, <phase>.csv, <phase>.html}\n";
    return 0;
}
}  // namespace

void addReplanCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string plan, state, workcell, map, out = "replan-out";
        std::vector<std::string> obstacles;
        std::string element, machine, phase, cache = ".gantryplan-cache";
        double time = 0;
        std::vector<std::string> failedNails;
        std::vector<int> cancelledTasks;
        std::vector<std::string> addedLines;
        ReplanSettings settings;
        PlanFileOptions files;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "replan", "continue a plan from an execution state after a change: the plan's files for the rest of the work (docs/replanning.md)");
    cmd->add_option("--plan", a->plan, "plan.json of the plan that runs (required but with --element)");
    cmd->add_option("--state", a->state, "execution state file (gantryplan state writes one; required but with --element)");
    cmd->add_option("--element", a->element,
                    "continue a real element's plan instead (docs/lines.md \"Continuing a plan\"): the element (WUP) planned as "
                    "plan --element plans it (--machine, --cache, --seed), stopped at --time s into --phase");
    cmd->add_option("--machine", a->machine, "with --element: the machine file (default: the shipped default machine)");
    cmd->add_option("--cache", a->cache, "with --element: cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--phase", a->phase, "with --element: the phase it stopped in (frame, PLI1, ...)");
    cmd->add_option("--time", a->time, "with --element: seconds into that phase")->check(numberIn(0, 1e7));
    cmd->add_option("--failed-nail", a->failedNails, "with --element: TASK:NAIL, a nail shot that did not hold (1-based task, 0-based nail; repeat)");
    cmd->add_option("--cancel-task", a->cancelledTasks, "with --element: a task of the phase not to be nailed (1-based; repeat)");
    cmd->add_option("--add-line", a->addedLines,
                    "with --element: X0,Y0,X1,Y1,SPACING, a nail line to nail too (the table's frame, m; at the phase's work height; repeat)");
    cmd->add_option("--workcell", a->workcell, "a workcell whose obstacles and map replace the plan's");
    cmd->add_option("--add-obstacle", a->obstacles, "box:x0,y0,z0,x1,y1,z1 or cylinder:x,y,radius,z0,z1 [:label] (repeat for more)");
    cmd->add_option("--map", a->map, "an OctoMap (.bt/.ot) that replaces the plan's");
    cmd->add_option("--solver", a->settings.solver, "sequencing solver (every solver continues from a state)")->capture_default_str();
    cmd->add_option("--time-limit", a->settings.timeLimitSeconds,
                    "solver time limit, s (0: 0.15 s up to 20 tasks owed, 0.6 s beyond; < 0: iteration budgets only)")
        ->capture_default_str()
        ->check(numberIn(-1, 1e6));
    cmd->add_option("--iterations", a->settings.iterations, "iteration budget of iterative solvers (default: the solver's)")->check(integerIn(-1, 1000000000));
    cmd->add_option("--seed", a->settings.seed, "planner and solver seed")->capture_default_str()->check(seedValue());
    cmd->add_option("--threads", a->settings.threads, "path-planning threads")->capture_default_str()->check(threadCount());
    cmd->add_option("--model", a->settings.model, "policy file (default: the plan's)");
    cmd->add_option("--sample-seconds", a->files.sampleSeconds, "sample interval of trajectory.csv / trajectory.json, s")->capture_default_str()->check(numberIn(1e-3, 3600));
    cmd->add_option("--out", a->out, "output folder")->capture_default_str();
    cmd->callback([a, cmd, &exitCode] {
        exitCode = runGuarded([&] {
            Stopwatch clock;
            if (!a->element.empty()) return continueElement(*a, *cmd);
            if (a->plan.empty()) throw InputError("--plan is required (or --element)");
            if (a->state.empty()) throw InputError("--state is required (or --element)");
            a->files.validate();
            WorldChange change;
            if (!a->workcell.empty()) change.workcell = readWorkcellFile(a->workcell), change.workcellSource = a->workcell;
            for (const std::string& o : a->obstacles) parseObstacle(o, "--add-obstacle", change);
            if (!a->map.empty()) change.map = a->map;
            const Plan plan = readPlanFile(a->plan);
            const ExecutionState state = readExecutionStateFile(a->state);
            const double readSeconds = clock.seconds();
            PlanCallbacks callbacks;
            callbacks.warn = printWarning;
            const Plan next = replanFromState(plan, state, change, a->settings, callbacks);
            Stopwatch exportClock;
            writePlanFiles(next, a->out, a->files);
            const double exportSeconds = exportClock.seconds();

            const ReplanRecord& r = *next.replan;
            std::cout << std::fixed << std::setprecision(2);
            std::cout << "continues plan " << r.fromPlan << " from " << a->state << ": ";
            printState(next.origin.state);
            for (const std::string& line : r.changes) std::cout << "  change: " << line << "\n";
            std::cout << "tool: " << r.halt << "\n";
            std::cout << "path costs: " << r.paths.keptPairs << " kept, " << r.paths.replannedPairs << " replanned ("
                      << 100 * r.paths.replannedShare() << " % of the cached pairs; " << r.paths.repairedAround << " around the change), "
                      << r.paths.newPairs << " new, " << r.paths.startPaths << " from the tool\n";
            Solution byJobId = next.result.solution;  // printed with the job's task ids, as the state names them
            for (Tour& tour : byJobId.tours)
                for (Visit& v : tour.visits) v.task = next.origin.taskIds.at(static_cast<size_t>(v.task));
            std::cout << "sequence (" << next.solverLabel << ", " << toString(next.result.stats.status) << "; the job's task ids):\n"
                      << formatSolution(byJobId, true);
            const CostWording cost = costWording(next);
            if (r.restOfPlanCost) std::cout << "the rest of the plan: " << cost.noun << " " << *r.restOfPlanCost << " " << cost.unit << "\n";
            std::cout << cost.noun << " " << next.result.cost << " " << cost.unit << " in " << next.result.solution.tours.size() << " tours; execution "
                      << next.trajectory.duration() << " s (" << next.trajectory.segments().size() << " segments), re-validated: "
                      << next.check.poses << " tool poses collision-free\n";
            std::cout << std::setprecision(3) << "stages: read " << readSeconds << " s, path costs " << r.seconds.paths << " s, solve "
                      << r.seconds.solve << " s, stitch " << r.seconds.stitch << " s, validate " << r.seconds.validate << " s; replan "
                      << r.seconds.total << " s, export " << exportSeconds << " s; total " << clock.seconds() << " s\n";
            std::cout << "wrote " << a->out << "/{plan.json, workcell.json, trajectory.csv, trajectory.json, program.gcode, plan.svg, plan.html}\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
