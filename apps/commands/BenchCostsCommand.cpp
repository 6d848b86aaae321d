// `gantryplan bench costs`: RRT* cost matrices against the exact oracle on workcell files.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "CliSupport.h"
#include "costmap/OracleCostBuilder.h"
#include "costmap/RrtStarCostBuilder.h"
#include "environments/WorkcellGenerator.h"
#include "highlevel/AtomicFile.h"
#include "highlevel/InputError.h"
#include "highlevel/Random.h"

namespace gantryplan::cli {

namespace {
// `count` random tasks (demand 5..11) in the workcell's free space, each reachable per the oracle.
Workcell withRandomTasks(Workcell w, int count, std::uint64_t seed) {
    Rng rng(seed, 0x7A5C);
    w.tasks.clear();
    w.name += "-" + std::to_string(count) + "tasks";
    const OracleCostBuilder oracle;
    while (static_cast<int>(w.tasks.size()) < count) {
        const WorkcellTask t{{rng.uniformReal(w.workspaceMin.x + 0.1, w.workspaceMax.x - 0.1),
                              rng.uniformReal(w.workspaceMin.y + 0.1, w.workspaceMax.y - 0.1), w.storage.z},
                             rng.uniformInt(5, 11)};
        Workcell probe = w;
        probe.tasks = {t};
        try {
            oracle.build(probe, {});
        } catch (const InputError&) {
            continue;  // in collision or unreachable: draw again
        }
        w.tasks.push_back(t);
    }
    return w;
}
}  // namespace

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
    cmd->add_option("--threads", a->threads, "planner threads")->capture_default_str();
    cmd->add_option("--tasks", a->tasks, "replace the tasks by this many random reachable ones (scaling runs)");
    cmd->add_option("--naive-seconds", a->naiveSeconds, "also time naive per-pair RRT* with this fixed budget (no straight test, no shortening)");
    cmd->add_option("--out", a->out, "folder for costs.md and costs.csv")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            std::vector<std::string> files = a->workcells;
            if (files.empty())
                for (const char* f : {"columns", "stacks", "clamps", "mixed"})
                    files.push_back(std::string(GANTRYPLAN_SCENARIO_DIR) + "/" + f + "-s123-000.json");
            std::ostringstream md, csv;
            md << "| workcell | pairs | blocked | mean path/straight (blocked) | RRT* build (s) | mean vs oracle | max vs oracle |"
               << (a->naiveSeconds > 0 ? " naive build (s) | naive mean vs oracle | naive max vs oracle |" : "")
               << "\n| --- | --- | --- | --- | --- | --- | --- |" << (a->naiveSeconds > 0 ? " --- | --- | --- |" : "") << "\n";
            csv << "workcell,pairs,blocked,mean_ratio_blocked,rrt_seconds,mean_rel_diff,max_rel_diff,naive_seconds,naive_mean,naive_max\n";
            for (const std::string& file : files) {
                Workcell w = readWorkcellFile(file);
                if (a->tasks > 0) w = withRandomTasks(w, a->tasks, 1);
                CostMapOptions o;
                o.threads = a->threads;
                o.progress = [&](int done, int total) { printProgress(w.name + " pairs", done, total); };
                const PathCostMatrix rrt = RrtStarCostBuilder().build(w, o);
                const PathCostMatrix oracle = OracleCostBuilder().build(w, o);
                auto compare = [&](const PathCostMatrix& m, double& mean, double& worst) {
                    mean = worst = 0;
                    int pairs = 0;
                    for (int i = 0; i < m.nodes(); ++i)
                        for (int j = i + 1; j < m.nodes(); ++j, ++pairs) {
                            const double d = (m.cost[i][j] - oracle.cost[i][j]) / oracle.cost[i][j];
                            mean += d;
                            worst = std::max(worst, std::fabs(d));
                        }
                    mean /= pairs;
                };
                double mean, worst, naiveMean = NAN, naiveWorst = NAN, naiveTime = NAN;
                compare(rrt, mean, worst);
                if (a->naiveSeconds > 0) {
                    CostMapOptions naive = o;
                    naive.planner.naiveSeconds = a->naiveSeconds;
                    const PathCostMatrix n = RrtStarCostBuilder().build(w, naive);
                    naiveTime = n.seconds;
                    compare(n, naiveMean, naiveWorst);
                }
                const Instance euclid = w.euclideanInstance();
                int blocked = 0, pairs = 0;
                double ratio = 0;
                for (int i = 0; i < oracle.nodes(); ++i)
                    for (int j = i + 1; j < oracle.nodes(); ++j, ++pairs)
                        if (oracle.cost[i][j] > euclid.cost(i, j) + 1e-9) ++blocked, ratio += oracle.cost[i][j] / euclid.cost(i, j);
                md << std::fixed << "| " << w.name << " | " << pairs << " | " << std::setprecision(1) << 100.0 * blocked / pairs
                   << " % | " << std::setprecision(3) << (blocked ? ratio / blocked : 1.0) << " | " << std::setprecision(2)
                   << rrt.seconds << " | " << std::setprecision(3) << 100 * mean << " % | " << 100 * worst << " % |";
                if (a->naiveSeconds > 0)
                    md << " " << std::setprecision(2) << naiveTime << " | " << std::setprecision(3) << 100 * naiveMean << " % | "
                       << 100 * naiveWorst << " % |";
                md << "\n";
                csv << w.name << "," << pairs << "," << blocked << "," << (blocked ? ratio / blocked : 1.0) << "," << rrt.seconds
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
