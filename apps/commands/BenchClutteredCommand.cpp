// `gantryplan bench cluttered`: solvers and policies on the exact path-cost matrices of a held-out
// suite of cluttered workcells, against the proven optimum. It measures whether a policy trained
// on path costs beats one trained on Euclidean frames where obstacles change the best order.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/pipeline/BenchBatch.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Plan.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan::cli {

void addBenchClutteredCommand(CLI::App& bench, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        int count = 100;
        std::string families = "columns,stacks,clamps,mixed,beams", solvers = "exact,ls,policy,policy-sample",
                    models, out = "bench-out";
        double timeLimit = 120.0;
        std::string objective = "distance", moves = "plane", geometry = "exact";
        double blendTolerance = 0;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = bench.add_subcommand("cluttered", "solvers and policies on oracle path costs of cluttered workcells vs the proven optimum");
    a->generator.addTo(*cmd);
    cmd->add_option("--count", a->count, "workcells (families in turn)")->capture_default_str()->check(integerIn(1, 100000));
    cmd->add_option("--families", a->families, "comma-separated workcell families")->capture_default_str();
    cmd->add_option("--solvers", a->solvers, "comma-separated solvers; policy solvers run once per model")->capture_default_str();
    cmd->add_option("--models", a->models, "comma-separated policy files (default: models/paper-q100.pt and models/path-aware.pt)");
    cmd->add_option("--time-limit", a->timeLimit, "seconds per instance and solver")->capture_default_str()->check(secondsLimit());
    cmd->add_option("--out", a->out, "folder for cluttered.md and cluttered.csv")->capture_default_str();
    addMotionOptions(*cmd, a->objective, a->moves, a->blendTolerance);
    addGeometryOption(*cmd, a->geometry);
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            if (a->count <= 0) throw InputError("--count must be positive");
            std::vector<std::filesystem::path> models;
            if (!a->models.empty())
                for (const auto& m : splitCommaList(a->models, "--models")) models.emplace_back(m);
            if (models.empty()) {
                models.push_back(shippedModel("paper-q100.pt"));
                if (std::filesystem::exists(shippedModel("path-aware.pt"))) models.push_back(shippedModel("path-aware.pt"));
            }
            std::vector<BenchEntry> entries;
            for (const std::string& name : splitCommaList(a->solvers, "--solvers")) {
                if (!solverRegistry().traits(name).readsPolicyModel) {
                    entries.push_back(benchEntries({name}, solverRegistry()).front());
                    continue;
                }
                for (const auto& model : models) {
                    BenchEntry e = benchEntries({name}, shippedSolvers(model)).front();
                    e.label = name + " (" + model.stem().string() + ")";
                    entries.push_back(e);
                }
            }
            if (entries.empty()) throw InputError("--solvers names no solver");
            std::vector<WorkcellFamily> families;
            for (const auto& f : splitCommaList(a->families, "--families")) families.push_back(parseWorkcellFamily(f));
            if (families.empty()) throw InputError("--families names no family");
            WorkcellRules rules;
            rules.frame = a->generator.rules();
            rules.geometry = geometryOption(a->geometry);
            const WorkcellGenerator generator(rules);
            const MotionSettings motion = MotionSettings::fromNames(a->objective, a->moves, a->blendTolerance);
            std::vector<Instance> batch;
            for (int i = 0; i < a->count; ++i) {
                const Workcell w = generator.generate(families[static_cast<size_t>(i) % families.size()], a->generator.seed, i);
                const PathCostMatrix matrix = OracleCostBuilder().build(w, {});
                // With motion options: the move table's costs (metres or seconds), as `plan` sequences on.
                batch.push_back(motion.usesMoveTable()
                                    ? buildMoveTable(w, buildOccupancyMap(w), matrix, motion, StitchSettings{}, CostMapOptions{})->instance(w)
                                    : matrix.instance(w));
            }
            const auto summary = runBatch(batch, entries, a->timeLimit, progressPrinter("cluttered"));
            const SummaryTables tables = summaryTables(entries, summary, false, motion.objective == Objective::Time);
            std::ostringstream md;
            md << tables.markdown;
            md << "\n" << a->count << " workcells (" << a->families << " in turn), seed " << a->generator.seed
               << ", exact oracle path costs" << (motion.usesMoveTable() ? ", sequenced on the move table (" + motion.describe() + ")" : std::string())
               << ".\n";
            const std::filesystem::path out(a->out);
            writeFileAtomically(out / "cluttered.md", md.str());
            writeFileAtomically(out / "cluttered.csv", tables.csv);
            std::cout << md.str() << "wrote " << (out / "cluttered.md").string() << " and cluttered.csv\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
