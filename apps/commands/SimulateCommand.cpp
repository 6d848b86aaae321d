// `gantryplan simulate`: the replanning simulator (pipeline/Simulator.h), summarised; exits 4 when
// a check of the history fails.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/pipeline/ElementSimulation.h"
#include "gantryplan/pipeline/Simulator.h"

namespace gantryplan::cli {

void addSimulateCommand(CLI::App& app, int& exitCode) {
    struct Args {
        SimulationSettings settings;
        std::vector<std::string> scenarios;
        std::string cache = ".gantryplan-cache", machine;
        // The plan's defaults (PlanSettings::motion), as names.
        std::string objective = toString(MotionSettings::shortestCycle().objective),
                    moves = movesName(MotionSettings::shortestCycle().threeD);
        bool verbose = false;
        std::string element;
    };
    auto a = std::make_shared<Args>();
    SimulationSettings& s = a->settings;
    CLI::App* cmd = app.add_subcommand(
        "simulate", "run plans, disrupt them at random (obstacles, jams, magazine counts, tasks cancelled or added), replan, check the history");
    cmd->add_option("--seed", s.seed, "seed of the disruptions (and the plans)")->capture_default_str()->check(seedValue());
    cmd->add_option("--disruptions", s.disruptions, "disruptions in all")->capture_default_str()->check(integerIn(0, 1000000));
    cmd->add_option("--jobs", s.jobs, "plans made from scratch, the disruptions shared among them")->capture_default_str()->check(integerIn(1, 100000));
    cmd->add_option("--scenario", a->scenarios, "workcell files, used in turn (default: the shipped default scenario)");
    cmd->add_option("--family", s.family, "generated workcells instead, by (seed, job): a family, or 'all' (the cluttered ones in turn)");
    cmd->add_option("--tasks", s.tasks, "generated workcells: frames of about this many tasks")->capture_default_str()->check(integerIn(0, 1000));
    cmd->add_option("--costs", s.costs, "the first plans' path costs: rrtstar | oracle | euclidean")->capture_default_str();
    cmd->add_option("--cache", a->cache, "cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--machine", a->machine, "machine file: its tool, magazine, travel height, axes and times replace each workcell's");
    cmd->add_option("--solver", s.replan.solver, "continuations' solver")->capture_default_str();
    cmd->add_option("--iterations", s.replan.iterations, "continuations' iteration budget")->capture_default_str()->check(integerIn(-1, 1000000000));
    cmd->add_option("--time-limit", s.replan.timeLimitSeconds, "continuations' time limit, s (< 0: none, deterministic)")->capture_default_str()->check(numberIn(-1, 1e6));
    cmd->add_option("--threads", s.replan.threads, "path-planning threads")->capture_default_str()->check(threadCount());
    addMotionOptions(*cmd, a->objective, a->moves, s.motion.blendTolerance);
    cmd->add_flag("--verbose", a->verbose, "one line per disruption");
    cmd->add_option("--element", a->element,
                    "disrupt a real element's plan instead (WUP; --machine, --cache, --seed, --disruptions): each stops it at a random "
                    "time of a random phase, fails a shot nail or cancels a line not begun, continues it and recounts the nails "
                    "(docs/lines.md)");
    cmd->callback([a, cmd, &exitCode] {
        exitCode = runGuarded([&] {
            Stopwatch clock;
            if (!a->element.empty()) {
                for (const char* other : {"--jobs", "--scenario", "--family", "--tasks", "--costs", "--solver", "--iterations", "--time-limit",
                                          "--objective", "--moves", "--blend-tolerance", "--verbose"})
                    if (cmd->count(other)) throw InputError(std::string(other) + " does not apply to --element (docs/lines.md)");
                PlanSettings plan;
                plan.cache = a->cache;
                plan.seed = a->settings.seed;
                plan.threads = a->settings.replan.threads;
                const Machine machine = a->machine.empty() ? defaultMachine() : readMachineFile(a->machine);
                const ElementPlan planned = planElementFile(a->element, machine, plan);
                const ElementSimulationReport r = simulateElement(planned, a->settings.seed, a->settings.disruptions);
                std::cout << std::fixed << std::setprecision(3) << "simulated " << r.disruptions << " disruptions of " << planned.elementName << " ("
                          << planned.phases.size() << " phases), " << r.refused << " refused (nothing left to nail)\n";
                std::cout << "nails: " << r.nailsOwed << " owed, " << r.nailsSet << " set; " << r.nailsLost << " lost, " << r.nailsDoubled << " doubled\n";
                std::cout << "continuations: " << r.invalidContinuations << " invalid; " << r.meanSeconds << " s mean, " << r.maxSeconds << " s max\n";
                for (const std::string& p : r.problems) std::cout << "FAILED: " << p << "\n";
                std::cout << (r.passed() ? "all checks passed" : "checks failed") << " in " << clock.seconds() << " s\n";
                return r.passed() ? 0 : kExitInternal;
            }
            SimulationSettings settings = a->settings;
            for (const std::string& f : a->scenarios) settings.scenarios.push_back(f);
            settings.cache = a->cache;
            if (!a->machine.empty()) settings.machine = readMachineFile(a->machine);
            settings.motion = MotionSettings::fromNames(a->objective, a->moves, settings.motion.blendTolerance);
            int seen = 0;
            const SimulationReport r = simulate(settings, [&](const SimulationEvent& e) {
                ++seen;
                if (a->verbose) {
                    std::cout << std::fixed << std::setprecision(2) << "job " << e.job << " t " << e.time << " s: " << e.kind << ": " << e.what;
                    if (e.refused) std::cout << " -> refused: " << e.why;
                    else std::cout << std::setprecision(3) << " -> replanned in " << e.replanSeconds << " s, " << 100 * e.replannedShare << " % of the pairs";
                    std::cout << "\n";
                } else if (seen % 50 == 0) {
                    printProgress("disruptions", seen, settings.disruptions);
                }
            });
            std::map<std::string, int> kinds;
            for (const SimulationEvent& e : r.events) ++kinds[e.kind];
            std::cout << std::fixed << std::setprecision(3);
            std::cout << "simulated " << r.jobs << " jobs, " << r.disruptions << " disruptions (";
            bool first = true;
            for (const auto& [kind, count] : kinds) std::cout << (first ? "" : ", ") << count << " " << kind, first = false;
            std::cout << "), " << r.replans << " replans, " << r.refused << " refused (taken back)\n";
            std::cout << "nails: " << r.nailsOwed << " owed, " << r.nailsSet << " set; " << r.nailsLost << " lost, " << r.nailsDoubled
                      << " doubled; " << r.emptyMagazineShots << " shots from an empty magazine\n";
            std::cout << "continuations: " << r.invalidContinuations << " invalid (" << r.collisions << " collisions, " << r.limitViolations
                      << " over the limits); replan " << r.meanReplanSeconds << " s mean, " << r.maxReplanSeconds << " s max, "
                      << 100 * r.meanReplannedShare << " % of the cached pairs replanned on average\n";
            for (const std::string& p : r.problems) std::cout << "FAILED: " << p << "\n";
            std::cout << (r.passed() ? "all checks passed" : "checks failed") << " in " << clock.seconds() << " s\n";
            return r.passed() ? 0 : kExitInternal;
        });
    });
}

}  // namespace gantryplan::cli
