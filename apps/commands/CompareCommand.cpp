// `gantryplan compare`: what Euclidean sequencing costs in cluttered workcells.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "costmap/CostMatrixCache.h"
#include "environments/WorkcellGenerator.h"
#include "highlevel/AtomicFile.h"
#include "highlevel/CostEvaluator.h"
#include "highlevel/InputError.h"

namespace gantryplan::cli {

void addCompareCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        std::string suite = "mixed", costs = "oracle", solvers = "ls", out = "compare-out", cache = ".gantryplan-cache";
        int count = 20;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "sequence each workcell with Euclidean and with path costs; evaluate both on the path costs");
    a->generator.addTo(*cmd);
    cmd->add_option("--suite", a->suite, "workcell family: open | columns | stacks | clamps | mixed")->capture_default_str();
    cmd->add_option("--count", a->count, "workcells")->capture_default_str();
    cmd->add_option("--costs", a->costs, "path-cost builder: oracle | rrtstar")->capture_default_str();
    cmd->add_option("--solvers", a->solvers, "comma-separated solvers (e.g. exact,ls,policy)")->capture_default_str();
    cmd->add_option("--cache", a->cache, "cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--out", a->out, "folder for compare.md and compare.csv")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            if (a->count <= 0) throw InputError("--count must be positive");
            const std::vector<std::string> solvers = splitCommaList(a->solvers);
            for (const auto& s : solvers) solverRegistry().create(s);  // fail fast on a bad name
            WorkcellRules rules;
            rules.frame = a->generator.rules();
            const WorkcellGenerator generator(rules);
            const WorkcellFamily family = parseWorkcellFamily(a->suite);
            const auto builder = makeCostMatrixBuilder(a->costs);
            std::ostringstream md, csv;
            csv << "workcell,solver,euclidean_sequence_on_path_costs_m,path_sequence_m,extra,order_differs\n";
            md << "| solver | workcells | mean extra travel of Euclidean sequencing | max extra | order differs |\n"
               << "| --- | --- | --- | --- | --- |\n";
            std::vector<Workcell> cells;
            std::vector<Instance> pathInstances;
            for (int i = 0; i < a->count; ++i) {
                cells.push_back(generator.generate(family, a->generator.seed, i));
                pathInstances.push_back(buildCached(*builder, cells.back(), {}, a->cache).instance(cells.back()));
                printProgress("path costs", i + 1, a->count);
            }
            for (const std::string& name : solvers) {
                const auto solver = solverRegistry().create(name);
                double sumExtra = 0, maxExtra = 0;
                int differs = 0;
                for (int i = 0; i < a->count; ++i) {
                    SolveOptions o;
                    const SolveResult byEuclid = solveValidated(*solver, cells[i].euclideanInstance(), o);
                    const SolveResult byPath = solveValidated(*solver, pathInstances[i], o);
                    const double euclidOnPath = solutionCost(pathInstances[i], byEuclid.solution);
                    const double extra = euclidOnPath / byPath.cost - 1.0;
                    const bool diff = !(byEuclid.solution == byPath.solution);
                    sumExtra += extra;
                    maxExtra = std::max(maxExtra, extra);
                    differs += diff;
                    csv << cells[i].name << "," << name << "," << std::setprecision(8) << euclidOnPath << "," << byPath.cost << ","
                        << extra << "," << diff << "\n";
                }
                md << std::fixed << std::setprecision(2) << "| " << name << " | " << a->count << " | " << 100 * sumExtra / a->count
                   << " % | " << 100 * maxExtra << " % | " << differs << "/" << a->count << " |\n";
            }
            md << "\nSuite " << a->suite << ", seed " << a->generator.seed << ", " << a->costs << " path costs; negative extra means the "
               << "heuristic happened to do better on the Euclidean matrix.\n";
            const std::filesystem::path out(a->out);
            writeFileAtomically(out / "compare.md", md.str());
            writeFileAtomically(out / "compare.csv", csv.str());
            std::cout << md.str();
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
