// `gantryplan compare`: what Euclidean sequencing costs in cluttered workcells (pipeline/Compare.h).
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/pipeline/Compare.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/Plan.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan::cli {

void addCompareCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        FrameOptions frame;
        std::string suite = "beams", costs = "oracle", solvers = "exact,ls,policy", out = "compare-out",
                    cache = ".gantryplan-cache", model, machine;
        std::vector<std::string> scenarios;
        std::string element;
        int count = 20;
        std::string objective = "distance", moves = "plane", geometry = "exact";
        double blendTolerance = 0;
        StitchSettings stitch;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "sequence each workcell with Euclidean and with path costs; evaluate both on the path costs");
    a->generator.addTo(*cmd);
    a->frame.addTo(*cmd);
    cmd->add_option("--suite", a->suite, "workcell family: " + workcellFamilyNames(" | "))->capture_default_str();
    cmd->add_option("--count", a->count, "workcells of the suite")->capture_default_str()->check(integerIn(1, 100000));
    cmd->add_option("--scenario", a->scenarios, "compare these workcell files instead of a generated suite (repeatable)");
    cmd->add_option("--element", a->element,
                    "a real element (WUP file) instead: each phase sequenced by auto on straight moves and on the path costs "
                    "(--costs, --machine, --cache), both run on the path costs (docs/lines.md)");
    cmd->add_option("--costs", a->costs, "path-cost builder: oracle | rrtstar")->capture_default_str();
    cmd->add_option("--solvers", a->solvers, "comma-separated solvers")->capture_default_str();
    cmd->add_option("--model", a->model, "policy file for the policy solvers (default: the shipped path-aware.pt)");
    cmd->add_option("--cache", a->cache, "cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--machine", a->machine, "machine file: its tool, magazine, travel height, axes and times replace each workcell's");
    cmd->add_option("--out", a->out, "folder for compare.md, compare.csv and compare.svg")->capture_default_str();
    addMotionOptions(*cmd, a->objective, a->moves, a->blendTolerance);
    addGeometryOption(*cmd, a->geometry);
    cmd->footer("--objective time adds Euclidean, distance-optimal and time-optimal sequences, each priced in metres and in\n"
                "seconds of execution with --moves / --blend-tolerance (compare.md, compare-objectives.csv).");
    cmd->callback([a, cmd, &exitCode] {
        exitCode = runGuarded([&] {
            if (!a->element.empty()) {
                for (const char* other : {"--scenario", "--suite", "--count", "--solvers", "--model", "--objective", "--moves", "--blend-tolerance", "--geometry"})
                    if (cmd->count(other)) throw InputError(std::string(other) + " does not apply to --element (docs/lines.md)");
                PlanSettings settings;
                settings.costs = a->costs;
                settings.cache = a->cache;
                const Machine machine = a->machine.empty() ? defaultMachine() : readMachineFile(a->machine);
                PlanCallbacks callbacks;
                callbacks.pathPairs = progressPrinter("path-cost pairs");
                callbacks.warn = printWarning;
                const ElementPlan plan = planElementFile(a->element, machine, settings, callbacks);
                const std::string md = straightMovesMarkdown(plan, compareStraightMoves(plan));
                writeFileSetAtomically(a->out, {{"compare.md", md}}, "compare.md");
                std::cout << md << "wrote " << a->out << "/compare.md\n";
                return 0;
            }
            if (a->count <= 0) throw InputError("--count must be positive");
            const SolverRegistry registry =
                shippedSolvers(a->model.empty() ? defaultPathAwarePolicyFile() : std::filesystem::path(a->model));
            const std::vector<BenchEntry> entries = benchEntries(splitCommaList(a->solvers, "--solvers"), registry);
            if (entries.empty()) throw InputError("--solvers names no solver");
            const auto builder = makeCostMatrixBuilder(a->costs);
            std::vector<Workcell> cells;
            if (!a->scenarios.empty()) {
                for (const std::string& f : a->scenarios) cells.push_back(readWorkcellFile(f));
            } else {
                WorkcellRules rules;
                rules.frame = a->frame.rules(a->generator).rules;
                rules.geometry = geometryOption(a->geometry);
                const WorkcellGenerator generator(rules);
                const WorkcellFamily family = parseWorkcellFamily(a->suite);
                for (int i = 0; i < a->count; ++i) cells.push_back(generator.generate(family, a->generator.seed, i));
            }
            StitchSettings stitch = a->stitch;
            if (!a->machine.empty()) {
                const Machine machine = readMachineFile(a->machine);
                for (Workcell& cell : cells) {
                    PlanSettings settings;
                    applyMachine(machine, cell, settings);
                    stitch = settings.stitch;
                }
            }
            std::vector<PathCostMatrix> matrices;
            CostMapOptions options;
            options.warn = printWarning;
            for (size_t i = 0; i < cells.size(); ++i) {
                matrices.push_back(buildCached(*builder, cells[i], options, a->cache));
                printProgress("path costs", static_cast<int>(i + 1), static_cast<int>(cells.size()));
            }
            const Comparison comparison = compareSequencing(cells, matrices, entries, progressPrinter("solves"));
            const std::string description =
                (a->scenarios.empty() ? "Suite " + a->suite + ", seed " + std::to_string(a->generator.seed) : "Given scenarios") +
                ", " + a->costs + " path costs";
            auto files = renderComparisonFiles(comparison, cells, matrices, description);
            const MotionSettings motion = MotionSettings::fromNames(a->objective, a->moves, a->blendTolerance);
            if (motion.objective == Objective::Time) {
                const ObjectiveComparison objectives = compareObjectives(cells, matrices, entries, motion, stitch, progressPrinter("cycle times"));
                files.front().second += "\n## Distance vs cycle time\n\n" + objectiveComparisonMarkdown(objectives);
                files.push_back({"compare-objectives.csv", objectiveComparisonCsv(objectives)});
            }
            writeFileSetAtomically(a->out, files, "compare.md");
            std::cout << files.front().second << "wrote " << a->out << "/{compare.md, compare.csv, compare.svg"
                      << (motion.objective == Objective::Time ? ", compare-objectives.csv" : "") << "}\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
