#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan::cli {

void addSolveCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string solver = "auto";
        std::string instance;
        std::string out;
        std::string warmStart;
        double timeLimit = 60.0;
        std::uint64_t seed = 1;
        bool quiet = false;
        bool verbose = false;
        bool explain = false;
        bool strict = false;
        long long iterations = -1;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("solve", "solve SDVRP instance files (JSON, DIMACS .sd, TSPLIB .vrp)");
    std::string solverHelp = "solver:";
    for (const auto& name : solverRegistry().names()) solverHelp += "\n  " + name + ": " + solverRegistry().description(name);
    cmd->add_option("--solver", args->solver, solverHelp)->capture_default_str();
    cmd->add_option("--instance", args->instance, "instance file, or a folder of them")->required();
    cmd->add_option("--out", args->out, "solution JSON file (a folder when --instance is a folder)");
    cmd->add_option("--warm-start", args->warmStart, "solution JSON to start from (single instance only)");
    cmd->add_option("--time-limit", args->timeLimit, "seconds per instance")->capture_default_str()->check(secondsLimit());
    cmd->add_option("--seed", args->seed, "solver seed")->capture_default_str()->check(seedValue());
    cmd->add_option("--iterations", args->iterations, "iteration budget of iterative solvers (default: the solver's)")
        ->check(integerIn(1, 1000000000000LL));
    cmd->add_flag("--quiet", args->quiet, "print only the summary line per instance");
    cmd->add_flag("--verbose", args->verbose, "print solver progress on stderr");
    cmd->add_flag("--explain", args->explain,
                  "print what the solver would do on each instance (a policy's decode plan, auto's steps) and solve nothing");
    cmd->add_flag("--no-pass-through", args->strict,
                  "strict: every visit delivers at least one nail (no pass-through visits along shortest paths)");
    cmd->callback([args, &exitCode] {
        exitCode = runGuarded([&] {
            const auto solver = solverRegistry().create(args->solver);
            const std::filesystem::path input(args->instance);
            const auto files = instanceFiles(input);
            const bool many = std::filesystem::is_directory(input);
            if (many && !args->warmStart.empty()) throw InputError("--warm-start needs a single --instance file");
            // Read everything first: a bad file fails the run before any output is written.
            std::vector<Instance> instances;
            for (const auto& f : files) instances.push_back(readInstanceFile(f));
            SolveOptions options;
            options.timeLimitSeconds = args->timeLimit;
            options.seed = args->seed;
            options.iterationLimit = args->iterations;
            options.passThrough = !args->strict;
            if (args->verbose) options.log = [](const std::string& line) { std::cerr << line << std::endl; };
            if (!args->warmStart.empty()) options.warmStart = readWarmStartFile(args->warmStart, instances.front());
            if (args->explain) {
                for (const Instance& inst : instances) std::cout << solver->explain(inst, options);
                return 0;
            }
            // A batching solver (the policy's) decodes a folder as one batch, the same tours as one
            // at a time; the others solve one at a time, each printed as it is done.
            std::vector<SolveResult> batched;
            if (solver->solvesInBatches()) batched = solveValidatedBatch(*solver, instances, options);
            double sumCost = 0, sumTime = 0;
            for (size_t i = 0; i < instances.size(); ++i) {
                const Instance& inst = instances[i];
                const SolveResult result = batched.empty() ? solveValidated(*solver, inst, options) : std::move(batched[i]);
                if (result.stats.status == SolveStatus::NoSolution)
                    throw InfeasibleError(inst.name() + ": solver '" + args->solver + "' found no solution within the limits");
                sumCost += result.cost;
                sumTime += result.stats.seconds;
                std::cout << std::fixed << std::setprecision(4) << inst.name() << ": distance " << result.cost
                          << " m, " << result.solution.tours.size() << " tours, " << std::setprecision(3)
                          << result.stats.seconds << " s, " << toString(result.stats.status);
                if (result.stats.solver != args->solver) std::cout << " (" << result.stats.solver << ")";
                if (result.stats.lowerBound) std::cout << ", bound " << std::setprecision(4) << *result.stats.lowerBound;
                if (result.stats.iterations > 0) std::cout << ", " << result.stats.iterations << " iterations";
                std::cout << "\n";
                if (!args->quiet) std::cout << formatSolution(result.solution);
                if (!args->out.empty()) {
                    const std::filesystem::path out =
                        many ? std::filesystem::path(args->out) / (inst.name() + ".solution.json")
                             : std::filesystem::path(args->out);
                    writeSolutionFile(out, inst, result);
                }
            }
            if (many)
                std::cout << std::fixed << std::setprecision(4) << "mean over " << instances.size()
                          << " instances: distance " << sumCost / instances.size() << " m, time "
                          << std::setprecision(5) << sumTime / instances.size() << " s"
                          << (batched.empty() ? "" : " (decoded as one batch: each instance's time is its share)") << "\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
