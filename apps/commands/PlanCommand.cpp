#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "costmap/CostMatrixCache.h"
#include "highlevel/InputError.h"
#include "highlevel/Stopwatch.h"
#include "highlevel/InstanceJson.h"
#include "highlevel/SolutionJson.h"

namespace gantryplan::cli {

// The main job. Until trajectory stitching lands it sequences: by default the paper's first
// seed-123 instance; with --scenario a workcell, on its path-cost matrix (--costs, cached).
void addPlanCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        int index = 0;
        std::string instance, scenario, costs = "rrtstar", cache = ".gantryplan-cache";
        std::string solver = "ls";
        std::string out = "plan-out";
        double timeLimit = 60.0;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("plan", "plan the task sequence for a scenario (default: paper instance 1, seed 123)");
    args->generator.addTo(*cmd);
    cmd->add_option("--index", args->index, "which instance of the seeded batch (0-based)")->capture_default_str();
    cmd->add_option("--instance", args->instance, "plan this instance file instead of a generated one");
    cmd->add_option("--scenario", args->scenario, "plan this workcell (e.g. environments/scenarios/mixed-s123-000.json)");
    cmd->add_option("--costs", args->costs, "with --scenario: rrtstar | oracle | euclidean")->capture_default_str();
    cmd->add_option("--cache", args->cache, "with --scenario: cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--solver", args->solver, "solver name (see `gantryplan solve --help`)")->capture_default_str();
    cmd->add_option("--out", args->out, "output folder for instance.json and plan.json")->capture_default_str();
    cmd->add_option("--time-limit", args->timeLimit, "solver time limit, seconds")->capture_default_str();
    cmd->callback([args, &exitCode] {
        exitCode = runGuarded([&] {
            const auto solver = solverRegistry().create(args->solver);
            if (!args->instance.empty() && !args->scenario.empty()) throw InputError("give --instance or --scenario, not both");
            Instance inst = args->instance.empty()
                                ? FloorFrameGenerator(args->generator.rules()).instance(args->generator.seed, args->index)
                                : readInstanceFile(args->instance);
            if (!args->scenario.empty()) {
                const Workcell w = readWorkcellFile(args->scenario);
                CostMapOptions o;
                o.progress = [](int done, int total) { printProgress("path-cost pairs", done, total); };
                const PathCostMatrix m = buildCached(*makeCostMatrixBuilder(args->costs), w, o, args->cache);
                std::cout << "path-cost matrix (" << m.builder << "): " << m.detourPairs << " of "
                          << m.nodes() * (m.nodes() - 1) / 2 << " moves detour around obstacles, " << std::fixed
                          << std::setprecision(2) << m.seconds << " s" << (m.fromCache ? " (cached)" : "") << "\n";
                inst = m.instance(w);
            }
            SolveOptions options;
            options.timeLimitSeconds = args->timeLimit;
            const SolveResult result = solveValidated(*solver, inst, options);
            std::cout << "scenario " << inst.name() << ": " << inst.numTasks() << " tasks, " << inst.totalDemand()
                      << " nails, magazine " << inst.capacity() << " nails\n";
            std::cout << "solver " << solver->name() << " (" << toString(result.stats.status) << ", " << std::fixed
                      << std::setprecision(3) << result.stats.seconds << " s)\n";
            std::cout << formatSolution(result.solution);
            std::cout << std::setprecision(4) << "total travel " << result.cost << " m in " << result.solution.tours.size()
                      << " tours\n";
            const std::filesystem::path out(args->out);
            writeInstanceFile(out / "instance.json", inst);
            writeSolutionFile(out / "plan.json", inst, result);
            std::cout << "wrote " << (out / "instance.json").string() << " and " << (out / "plan.json").string() << "\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
