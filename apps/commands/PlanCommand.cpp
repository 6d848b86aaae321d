#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "highlevel/InstanceJson.h"
#include "highlevel/SolutionJson.h"

namespace gantryplan::cli {

// The main job. Until the workcell pipeline lands it generates the paper's first seed-123
// instance (or --instance FILE) and sequences it with the best available solver.
void addPlanCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        int index = 0;
        std::string instance;
        std::string solver = "ls";
        std::string out = "plan-out";
        double timeLimit = 60.0;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("plan", "plan the task sequence for a scenario (default: paper instance 1, seed 123)");
    args->generator.addTo(*cmd);
    cmd->add_option("--index", args->index, "which instance of the seeded batch (0-based)")->capture_default_str();
    cmd->add_option("--instance", args->instance, "plan this instance file instead of a generated one");
    cmd->add_option("--solver", args->solver, "solver name (see `gantryplan solve --help`)")->capture_default_str();
    cmd->add_option("--out", args->out, "output folder for instance.json and plan.json")->capture_default_str();
    cmd->add_option("--time-limit", args->timeLimit, "solver time limit, seconds")->capture_default_str();
    cmd->callback([args, &exitCode] {
        exitCode = runGuarded([&] {
            const auto solver = solverRegistry().create(args->solver);
            const Instance inst = args->instance.empty()
                                      ? FloorFrameGenerator(args->generator.rules()).instance(args->generator.seed, args->index)
                                      : readInstanceFile(args->instance);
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
