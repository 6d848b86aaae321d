// `gantryplan bench table2|capacity`: the paper's Table 2 and Table 3 on our generator.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Csv.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/pipeline/BenchBatch.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/PaperReference.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan::cli {

namespace {
struct BenchArgs {
    GeneratorOptions generator;
    int count = 100;
    std::string solvers = "exact,ls,ga,nn";
    std::string out = "bench-out";
    double timeLimit = 120.0;
    std::string capacities = "150,140,130,120,110,100,90,80,70,60,50";
    int regionsFromTasks = kPolicyRegionsFromTasks;
    bool batch = false;
};

void addCommonOptions(CLI::App& cmd, BenchArgs& a) {
    a.generator.addTo(cmd);
    cmd.add_option("--count", a.count, "instances per batch")->capture_default_str()->check(integerIn(1, 100000));
    cmd.add_option("--solvers", a.solvers, "comma-separated solver names; 'exact' gives the gap reference")->capture_default_str();
    cmd.add_option("--out", a.out, "folder for the Markdown and CSV tables")->capture_default_str();
    cmd.add_option("--time-limit", a.timeLimit, "seconds per instance and solver")->capture_default_str()->check(secondsLimit());
    cmd.add_flag("--batch", a.batch,
                 "the policy solvers decode the whole batch in one call (the same plans; their time column is then each instance's share)");
}
}  // namespace

void addBenchCommand(CLI::App& app, int& exitCode) {
    CLI::App* bench = app.add_subcommand("bench", "reproduce the paper's tables on generated instances");
    bench->require_subcommand(1);
    addBenchCostsCommand(*bench, exitCode);
    addBenchClutteredCommand(*bench, exitCode);
    addBenchSizesCommand(*bench, exitCode);

    auto t2 = std::make_shared<BenchArgs>();
    if (std::filesystem::exists(defaultPolicyFile())) t2->solvers += ",policy,policy-multistart,policy-sample";
    CLI::App* table2 = bench->add_subcommand("table2", "every solver on the seeded batch: mean distance, gap to the proven optimum, time");
    addCommonOptions(*table2, *t2);
    table2->add_option("--regions-from", t2->regionsFromTasks,
                       "the policy solvers decode frames of this many tasks and more one magazine per region (0 = whole frames)")
        ->capture_default_str()
        ->check(integerIn(0, InstanceBounds::maxTasks));
    table2->callback([t2, &exitCode] {
        exitCode = runGuarded([&] {
            if (t2->count <= 0) throw InputError("--count must be positive");
            const auto solvers = splitCommaList(t2->solvers, "--solvers");
            const SolverRegistry registry = shippedSolvers(defaultPolicyFile(), t2->regionsFromTasks);
            const auto entries = benchEntries(solvers, registry);  // fails fast on a bad name
            const auto batch = FloorFrameGenerator(t2->generator.rules()).batch(t2->generator.seed, t2->count);
            const auto summary = runBatch(batch, entries, t2->timeLimit, progressPrinter("table2"), t2->batch);
            const SummaryTables tables = summaryTables(entries, summary, true);
            std::ostringstream md;
            md << tables.markdown << "\n" << paper::table2Summary() << "\n";
            const std::filesystem::path out(t2->out);
            writeFileAtomically(out / "table2.md", md.str());
            writeFileAtomically(out / "table2.csv", tables.csv);
            std::cout << md.str() << "wrote " << (out / "table2.md").string() << " and table2.csv\n";
            return 0;
        });
    });

    auto cap = std::make_shared<BenchArgs>();
    cap->solvers = "exact";
    CLI::App* capacity = bench->add_subcommand("capacity", "Table 3: mean optimum (and other solvers' gaps) per magazine capacity");
    addCommonOptions(*capacity, *cap);
    capacity->add_option("--capacities", cap->capacities, "comma-separated Q values, nails")->capture_default_str();
    capacity->callback([cap, &exitCode] {
        exitCode = runGuarded([&] {
            if (cap->count <= 0) throw InputError("--count must be positive");
            const auto solvers = splitCommaList(cap->solvers, "--solvers");
            const auto entries = benchEntries(solvers, solverRegistry());  // fails fast on a bad name
            const std::vector<int> capacities = parseIntList(cap->capacities, "--capacities");  // before any work
            const std::map<int, double>& gurobi = paper::table3Optimum();
            std::ostringstream md, csv;
            md << "| Q (nails) | paper Gurobi (m) |";
            for (const auto& s : solvers) md << " " << s << " mean (m) | " << s << " gap | " << s << " proven | " << s << " time (s) |";
            md << " first solver vs paper |\n| ---";
            for (size_t k = 0; k < 2 + 4 * solvers.size(); ++k) md << " | ---";
            md << " |\n";
            csv << "capacity_nails,paper_gurobi_m,solver,mean_distance_m,mean_gap,proven_optimal,mean_time_s,instances\n";
            for (const int q : capacities) {
                GeneratorOptions g = cap->generator;
                g.capacity = q;
                const auto batch = FloorFrameGenerator(g.rules()).batch(g.seed, cap->count);
                const auto summary = runBatch(batch, entries, cap->timeLimit, progressPrinter("Q=" + std::to_string(q)), cap->batch);
                const double ref = gurobi.count(q) ? gurobi.at(q) : 0.0;
                md << std::fixed << "| " << q << " | " << (ref > 0 ? std::to_string(ref).substr(0, 7) : "-") << " |";
                for (const auto& s : solvers) {
                    const SolverSummary& r = summary.at(s);
                    md << std::setprecision(4) << " " << r.distance << " | " << std::setprecision(3) << 100 * r.gap << " % | "
                       << r.optimal << "/" << r.count << " | " << r.time << " |";
                    csv << q << "," << ref << "," << s << "," << std::setprecision(6) << r.distance << "," << r.gap << ","
                        << r.optimal << "," << r.time << "," << r.count << "\n";
                }
                const double first = summary.at(solvers.front()).distance;
                md << " " << (ref > 0 ? std::to_string(100 * (first - ref) / ref).substr(0, 6) + " %" : "-") << " |\n";
                // Rewritten after every capacity: a long sweep that is stopped keeps what it finished.
                writeFileAtomically(std::filesystem::path(cap->out) / "capacity.md", md.str());
                writeFileAtomically(std::filesystem::path(cap->out) / "capacity.csv", csv.str());
            }
            const std::filesystem::path out(cap->out);
            std::cout << md.str() << "wrote " << (out / "capacity.md").string() << " and capacity.csv\n";
            return 0;
        });
    });

    struct FilesArgs {
        std::string instances, reference, column, solver = "ls", out = "bench-out";
        double timeLimit = 60.0;
        long long iterations = 1000000000LL;
        bool strict = false;
    };
    auto fa = std::make_shared<FilesArgs>();
    CLI::App* files = bench->add_subcommand("files", "one solver on benchmark files against a CSV of reference values (DIMACS bks.csv, CVRP optima.csv)");
    files->add_option("--instances", fa->instances, "folder (searched recursively) of .sd/.vrp/.json instances")->required();
    files->add_option("--reference", fa->reference, "CSV: first column instance name, one column of reference costs")->required();
    files->add_option("--column", fa->column, "reference column name (default: the last column)");
    files->add_option("--solver", fa->solver, "solver name")->capture_default_str();
    files->add_option("--time-limit", fa->timeLimit, "seconds per instance")->capture_default_str()->check(secondsLimit());
    files->add_option("--iterations", fa->iterations, "iteration budget (large: the time limit decides)")
        ->capture_default_str()
        ->check(integerIn(1, 1000000000000LL));
    files->add_option("--out", fa->out, "folder for files.md and files.csv")->capture_default_str();
    files->add_flag("--no-pass-through", fa->strict, "strict: every visit delivers at least one nail");
    files->callback([fa, &exitCode] {
        exitCode = runGuarded([&] {
            const auto solver = solverRegistry().create(fa->solver);
            // Reference table: instance name in the first column, the costs in --column (default: the last).
            const CsvTable table = CsvTable::read(fa->reference);
            if (table.header().empty()) throw InputError(fa->reference + ": no columns");
            const size_t column = fa->column.empty() ? table.header().size() - 1 : table.requireColumn(fa->column);
            std::map<std::string, double> reference;
            for (size_t r = 0; r < table.rows(); ++r) reference[table.cell(r, 0)] = table.number(r, column);
            std::error_code ec;
            if (!std::filesystem::is_directory(fa->instances, ec)) throw InputError(fa->instances + ": no such folder");
            std::vector<std::filesystem::path> paths;
            for (const auto& e : std::filesystem::recursive_directory_iterator(fa->instances)) {
                const auto ext = e.path().extension().string();
                if (e.is_regular_file() && (ext == ".sd" || ext == ".vrp" || ext == ".json") &&
                    reference.count(e.path().stem().string()))
                    paths.push_back(e.path());
            }
            std::sort(paths.begin(), paths.end());
            if (paths.empty()) throw InputError(fa->instances + ": no instance file matches a row of " + fa->reference);
            std::ostringstream md, csv;
            md << "| instance | reference | " << fa->solver << " | gap | time (s) |\n| --- | --- | --- | --- | --- |\n";
            csv << "instance,reference,cost,gap,time_s\n";
            double sumGap = 0;
            int done = 0;
            for (const auto& path : paths) {
                const Instance inst = readInstanceFile(path);
                SolveOptions options;
                options.timeLimitSeconds = fa->timeLimit;
                options.iterationLimit = fa->iterations;
                options.passThrough = !fa->strict;
                const SolveResult r = solveValidated(*solver, inst, options);
                const double ref = reference.at(path.stem().string());
                const double gap = (r.cost - ref) / ref;
                sumGap += gap;
                md << std::fixed << "| " << inst.name() << " | " << std::setprecision(0) << ref << " | " << std::setprecision(2)
                   << r.cost << " | " << std::setprecision(3) << 100 * gap << " % | " << std::setprecision(1) << r.stats.seconds << " |\n";
                csv << inst.name() << "," << ref << "," << std::setprecision(6) << r.cost << "," << gap << "," << r.stats.seconds << "\n";
                printProgress("files", ++done, static_cast<int>(paths.size()));
            }
            md << std::fixed << std::setprecision(3) << "\nmean gap over " << paths.size() << " instances: " << 100 * sumGap / paths.size() << " %\n";
            const std::filesystem::path out(fa->out);
            writeFileAtomically(out / "files.md", md.str());
            writeFileAtomically(out / "files.csv", csv.str());
            std::cout << md.str();
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
