// `gantryplan bench sizes`: the size sweep (pipeline/SizeSweep.h) as Markdown and CSV tables.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/SizeSweep.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan::cli {

void addBenchSizesCommand(CLI::App& bench, int& exitCode) {
    struct Args {
        std::string sizes = "20,50,100,200", kinds = "floor,wall,multi", clutter = "open,cluttered",
                    solvers = "policy,policy-greedy8,auto@1,auto@5,ls@1,ls@5", families,
                    model, out = "bench-out";
        int count = 30, referenceRuns = 2, regionsFromTasks = kPolicyRegionsFromTasks;
        double referenceSeconds = 30, exactSeconds = 60;
        std::uint64_t seed = 123;
    };
    auto a = std::make_shared<Args>();
    for (const WorkcellFamily f : clutteredSweepFamilies()) a->families += (a->families.empty() ? "" : ",") + toString(f);
    CLI::App* cmd = bench.add_subcommand("sizes", "the size sweep: frames of every kind and size, open and cluttered, every solver vs a reference");
    cmd->add_option("--sizes", a->sizes, "task counts (comma-separated)")->capture_default_str();
    cmd->add_option("--kinds", a->kinds, "frame kinds: floor, wall, multi")->capture_default_str();
    cmd->add_option("--clutter", a->clutter, "open and/or cluttered (oracle path costs, families in turn)")->capture_default_str();
    cmd->add_option("--families", a->families, "workcell families of the cluttered cells")->capture_default_str();
    cmd->add_option("--solvers", a->solvers, "solvers, NAME@SECONDS for a time budget per instance")->capture_default_str();
    cmd->add_option("--model", a->model, "policy file for the policy solvers (default: the shipped default policy)");
    cmd->add_option("--regions-from", a->regionsFromTasks, "the policy solvers decode frames of this many tasks and more one magazine per region (0 = whole frames)")
        ->capture_default_str()
        ->check(integerIn(0, InstanceBounds::maxTasks));
    cmd->add_option("--count", a->count, "instances per cell")->capture_default_str()->check(integerIn(1, 100000));
    cmd->add_option("--seed", a->seed, "instance seed")->capture_default_str()->check(seedValue());
    cmd->add_option("--reference-seconds", a->referenceSeconds, "seconds of each reference ls run")->capture_default_str()->check(secondsLimit());
    cmd->add_option("--reference-runs", a->referenceRuns, "reference ls runs (best kept)")->capture_default_str()->check(integerIn(1, 100));
    cmd->add_option("--exact-seconds", a->exactSeconds, "time the exact solver gets to prove a reference")->capture_default_str()->check(secondsLimit());
    cmd->add_option("--out", a->out, "folder for sizes.md, sizes.csv (per cell) and sizes-instances.csv (per instance)")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            const SolverRegistry registry = shippedSolvers(a->model.empty() ? defaultPolicyFile() : std::filesystem::path(a->model), a->regionsFromTasks);
            const auto solvers = budgetedSolvers(splitCommaList(a->solvers, "--solvers"), registry, 60.0);
            std::vector<WorkcellFamily> families;
            for (const auto& f : splitCommaList(a->families, "--families")) families.push_back(parseWorkcellFamily(f));
            std::vector<SweepCell> cells;
            const auto sizes = parseIntList(a->sizes, "--sizes");
            for (const std::string& c : splitCommaList(a->clutter, "--clutter"))
                if (c != "open" && c != "cluttered") throw InputError("--clutter: '" + c + "' is not open or cluttered");
            for (const int n : sizes)
                for (const std::string& k : splitCommaList(a->kinds, "--kinds"))
                    for (const std::string& c : splitCommaList(a->clutter, "--clutter")) cells.push_back({n, parseFrameKind(k), c == "cluttered"});
            std::ostringstream md, csv;
            md << "| cell | tasks (mean) | reference |";
            for (const auto& s : solvers) md << " " << s.label << " gap | time (s) |";
            md << "\n| --- | --- | --- |";
            for (size_t k = 0; k < solvers.size(); ++k) md << " --- | --- |";
            md << "\n";
            csv << "cell,kind,tasks_target,tasks_mean,cluttered,instances,proven,solver,budget_s,mean_gap,max_gap,mean_time_s\n";
            // Per instance too: solvers compared instance by instance (paired) see through the
            // instances' spread, which the cell means keep.
            std::ostringstream perInstance;
            perInstance << "cell,instance,tasks,reference,solver,budget_s,cost,gap,time_s\n";
            for (const SweepCell& cell : cells) {
                const auto instances = sweepInstances(cell, a->seed, a->count, families);
                double meanTasks = 0;
                for (const auto& i : instances) meanTasks += i.numTasks();
                meanTasks /= static_cast<double>(instances.size());
                const SweepReference ref = sweepReference(instances, a->exactSeconds, a->referenceSeconds, a->referenceRuns,
                                                          progressPrinter(cell.label() + " reference"));
                const auto results = runSweepCell(instances, ref, solvers, progressPrinter(cell.label()));
                std::ostringstream refText;
                if (ref.proven == static_cast<int>(instances.size())) refText << "proven optimum";
                else if (ref.proven > 0) refText << ref.proven << " proven, else best ls " << a->referenceRuns << "x" << a->referenceSeconds << " s";
                else refText << "best ls " << a->referenceRuns << "x" << a->referenceSeconds << " s";
                md << std::fixed << "| " << cell.label() << " | " << std::setprecision(1) << meanTasks << " | " << refText.str() << " |";
                for (const SweepResult& r : results)
                    md << std::setprecision(2) << " " << 100 * r.meanGap << " % | " << std::setprecision(3) << r.meanSeconds << " |";
                md << "\n";
                for (size_t k = 0; k < results.size(); ++k)
                    csv << cell.label() << "," << toString(cell.kind) << "," << cell.tasks << "," << meanTasks << "," << cell.cluttered << ","
                        << instances.size() << "," << ref.proven << "," << results[k].solver << "," << solvers[k].seconds << ","
                        << std::setprecision(6) << results[k].meanGap << "," << results[k].maxGap << "," << results[k].meanSeconds << "\n";
                for (size_t k = 0; k < results.size(); ++k)
                    for (size_t i = 0; i < instances.size(); ++i)
                        perInstance << cell.label() << "," << instances[i].name() << "," << instances[i].numTasks() << "," << std::setprecision(6)
                                    << ref.cost[i] << "," << results[k].solver << "," << solvers[k].seconds << "," << results[k].cost[i] << ","
                                    << results[k].cost[i] / ref.cost[i] - 1 << "," << results[k].seconds[i] << "\n";
                // Rewritten after every cell: a long sweep that is stopped keeps what it finished.
                writeFileAtomically(std::filesystem::path(a->out) / "sizes.md", md.str());
                writeFileAtomically(std::filesystem::path(a->out) / "sizes.csv", csv.str());
                writeFileAtomically(std::filesystem::path(a->out) / "sizes-instances.csv", perInstance.str());
            }
            std::cout << md.str() << "seed " << a->seed << ", " << a->count << " instances per cell; wrote " << a->out << "/sizes.{md,csv} and sizes-instances.csv\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
