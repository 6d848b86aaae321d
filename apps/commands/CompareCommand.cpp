// `gantryplan compare`: what Euclidean sequencing costs in cluttered workcells. Each workcell is
// sequenced on its Euclidean matrix and on its path-cost matrix by the same solver; both
// sequences are priced on the path costs (what the robot really travels).
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "BenchBatch.h"
#include "CliSupport.h"
#include "PlanPicture.h"
#include "costmap/CostMatrixCache.h"
#include "environments/WorkcellGenerator.h"
#include "highlevel/AtomicFile.h"
#include "highlevel/CostEvaluator.h"
#include "highlevel/InputError.h"

namespace gantryplan::cli {

void addCompareCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        std::string suite = "beams", costs = "oracle", solvers = "exact,ls,policy", out = "compare-out",
                    cache = ".gantryplan-cache", model;
        std::vector<std::string> scenarios;
        int count = 20;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "sequence each workcell with Euclidean and with path costs; evaluate both on the path costs");
    a->generator.addTo(*cmd);
    cmd->add_option("--suite", a->suite, "workcell family: " + workcellFamilyNames(" | "))
        ->capture_default_str();
    cmd->add_option("--count", a->count, "workcells of the suite")->capture_default_str();
    cmd->add_option("--scenario", a->scenarios, "compare these workcell files instead of a generated suite (repeatable)");
    cmd->add_option("--costs", a->costs, "path-cost builder: oracle | rrtstar")->capture_default_str();
    cmd->add_option("--solvers", a->solvers, "comma-separated solvers")->capture_default_str();
    cmd->add_option("--model", a->model, "policy file for the policy solvers (default: models/path-aware.pt)");
    cmd->add_option("--cache", a->cache, "cost-matrix cache folder ('' = none)")->capture_default_str();
    cmd->add_option("--out", a->out, "folder for compare.md, compare.csv and compare.svg")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            if (a->count <= 0) throw InputError("--count must be positive");
            const SolverRegistry registry =
                solverRegistryWithPolicy(a->model.empty() ? defaultPathAwarePolicyFile() : std::filesystem::path(a->model));
            const std::vector<std::string> solvers = splitCommaList(a->solvers);
            if (solvers.empty()) throw InputError("--solvers names no solver");
            const std::vector<BenchEntry> entries = benchEntries(solvers, registry);  // fails fast on a bad name
            const auto builder = makeCostMatrixBuilder(a->costs);
            std::vector<Workcell> cells;
            if (!a->scenarios.empty()) {
                for (const std::string& f : a->scenarios) cells.push_back(readWorkcellFile(f));
            } else {
                WorkcellRules rules;
                rules.frame = a->generator.rules();
                const WorkcellGenerator generator(rules);
                const WorkcellFamily family = parseWorkcellFamily(a->suite);
                for (int i = 0; i < a->count; ++i) cells.push_back(generator.generate(family, a->generator.seed, i));
            }
            const int n = static_cast<int>(cells.size());
            std::vector<PathCostMatrix> matrices;
            for (int i = 0; i < n; ++i) {
                matrices.push_back(buildCached(*builder, cells[i], {}, a->cache));
                printProgress("path costs", i + 1, n);
            }
            std::ostringstream md, csv;
            csv << "workcell,solver,euclidean_sequence_on_path_costs_m,path_sequence_m,extra,order_differs\n";
            md << "| solver | workcells | mean extra travel of Euclidean sequencing | max extra | order differs |\n"
               << "| --- | --- | --- | --- | --- |\n";
            // The picture: the workcell where the first solver's Euclidean sequence loses most.
            int worst = 0;
            double worstExtra = -1e18;
            Solution worstEuclid, worstPath;
            for (size_t s = 0; s < solvers.size(); ++s) {
                const Solver& solver = *entries[s].solver;
                double sumExtra = 0, maxExtra = -1e18;
                int differs = 0;
                for (int i = 0; i < n; ++i) {
                    const Instance pathInstance = matrices[i].instance(cells[i]);
                    const SolveResult byEuclid = solveValidated(solver, cells[i].euclideanInstance(), {});
                    const SolveResult byPath = solveValidated(solver, pathInstance, {});
                    const double euclidOnPath = solutionCost(pathInstance, byEuclid.solution);
                    const double extra = euclidOnPath / byPath.cost - 1.0;
                    const bool diff = !(byEuclid.solution == byPath.solution);
                    sumExtra += extra;
                    maxExtra = std::max(maxExtra, extra);
                    differs += diff;
                    csv << cells[i].name << "," << solvers[s] << "," << std::setprecision(8) << euclidOnPath << "," << byPath.cost
                        << "," << extra << "," << diff << "\n";
                    if (s == 0 && extra > worstExtra)
                        worstExtra = extra, worst = i, worstEuclid = byEuclid.solution, worstPath = byPath.solution;
                }
                md << std::fixed << std::setprecision(2) << "| " << solvers[s] << " | " << n << " | " << 100 * sumExtra / n
                   << " % | " << 100 * maxExtra << " % | " << differs << "/" << n << " |\n";
                printProgress("solvers", static_cast<int>(s) + 1, static_cast<int>(solvers.size()));
            }
            md << "\n" << (a->scenarios.empty() ? "Suite " + a->suite + ", seed " + std::to_string(a->generator.seed) : "Given scenarios")
               << ", " << a->costs << " path costs; negative extra means the heuristic happened to do better on the "
               << "Euclidean matrix.\n";
            const Instance worstInstance = matrices[worst].instance(cells[worst]);
            auto legend = [&](const Solution& s) {
                std::ostringstream l;
                l << std::fixed << std::setprecision(2) << "travel " << solutionCost(worstInstance, s) << " m (path costs)";
                return std::vector<std::string>{l.str()};
            };
            const std::string svg = planSvg(
                cells[worst], {PlanPanel{cells[worst].name + ": " + solvers[0] + " on Euclidean costs",
                                         tourPaths(matrices[worst], worstEuclid), legend(worstEuclid)},
                               PlanPanel{cells[worst].name + ": " + solvers[0] + " on path costs",
                                         tourPaths(matrices[worst], worstPath), legend(worstPath)}});
            const std::filesystem::path out(a->out);
            writeFileAtomically(out / "compare.csv", csv.str());
            writeFileAtomically(out / "compare.svg", svg);
            writeFileAtomically(out / "compare.md", md.str());
            std::cout << md.str() << "wrote " << out.string() << "/{compare.md, compare.csv, compare.svg}\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
