// `gantryplan bench costs`: RRT* cost matrices against the exact oracle on workcell files.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RandomTasks.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/pipeline/DataPaths.h"

namespace gantryplan::cli {

void addBenchCostsCommand(CLI::App& bench, int& exitCode) {
    struct Args {
        std::vector<std::string> workcells;
        std::string out = "bench-out";
        int threads = 2, tasks = 0;
        double naiveSeconds = 0.0;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = bench.add_subcommand("costs", "RRT* path-cost matrices vs the exact oracle: accuracy, build time, blocked share");
    cmd->add_option("workcells", a->workcells, "workcell files (default: the shipped cluttered scenarios)");
    cmd->add_option("--threads", a->threads, "planner threads")->capture_default_str()->check(threadCount());
    cmd->add_option("--tasks", a->tasks, "replace the tasks by this many random reachable ones (scaling runs)")
        ->check(integerIn(0, InstanceBounds::maxTasks));
    cmd->add_option("--naive-seconds", a->naiveSeconds, "also time naive per-pair RRT* with this fixed budget (no straight test, no shortening)")
        ->check(numberIn(0, 3600));
    cmd->add_option("--out", a->out, "folder for costs.md and costs.csv")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            std::vector<std::string> files = a->workcells;
            if (files.empty())
                for (const char* f : {"columns", "stacks", "clamps", "mixed"})
                    files.push_back(shippedScenario(std::string(f) + "-s123-000.json").string());
            std::ostringstream md, csv;
            md << "| workcell | pairs | blocked | mean path/straight (blocked) | RRT* build (s) | mean vs oracle | max vs oracle |"
               << (a->naiveSeconds > 0 ? " naive build (s) | naive mean vs oracle | naive max vs oracle |" : "")
               << "\n| --- | --- | --- | --- | --- | --- | --- |" << (a->naiveSeconds > 0 ? " --- | --- | --- |" : "") << "\n";
            csv << "workcell,pairs,blocked,mean_ratio_blocked,rrt_seconds,mean_rel_diff,max_rel_diff,naive_seconds,naive_mean,naive_max\n";
            for (const std::string& file : files) {
                Workcell w = readWorkcellFile(file);
                if (a->tasks > 0) w = withRandomReachableTasks(w, a->tasks, 1);
                CostMapOptions o;
                o.threads = a->threads;
                o.progress = progressPrinter(w.name + " pairs");
                const PathCostMatrix rrt = RrtStarCostBuilder().build(w, o);
                const PathCostMatrix oracle = OracleCostBuilder().build(w, o);
                const MatrixDifference vsOracle = compareMatrices(rrt, oracle);
                double naiveMean = NAN, naiveWorst = NAN, naiveTime = NAN;
                if (a->naiveSeconds > 0) {
                    const PathCostMatrix n = RrtStarCostBuilder::naive(a->naiveSeconds).build(w, o);
                    const MatrixDifference d = compareMatrices(n, oracle);
                    naiveTime = n.seconds, naiveMean = d.mean, naiveWorst = d.maxAbsolute;
                }
                const DetourSummary detours = detourSummary(oracle, w);
                const int pairs = detours.pairs, blocked = detours.blocked;
                const double mean = vsOracle.mean, worst = vsOracle.maxAbsolute;
                md << std::fixed << "| " << w.name << " | " << pairs << " | " << std::setprecision(1) << 100.0 * blocked / pairs
                   << " % | " << std::setprecision(3) << detours.meanRatioBlocked << " | " << std::setprecision(2)
                   << rrt.seconds << " | " << std::setprecision(3) << 100 * mean << " % | " << 100 * worst << " % |";
                if (a->naiveSeconds > 0)
                    md << " " << std::setprecision(2) << naiveTime << " | " << std::setprecision(3) << 100 * naiveMean << " % | "
                       << 100 * naiveWorst << " % |";
                md << "\n";
                csv << w.name << "," << pairs << "," << blocked << "," << detours.meanRatioBlocked << "," << rrt.seconds
                    << "," << mean << "," << worst << "," << naiveTime << "," << naiveMean << "," << naiveWorst << "\n";
            }
            const std::filesystem::path out(a->out);
            writeFileAtomically(out / "costs.md", md.str());
            writeFileAtomically(out / "costs.csv", csv.str());
            std::cout << md.str();
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
