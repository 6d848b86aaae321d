// build/bench/gantryplan_line_search_sweep [--seeds N] FILE.wup...
// How the ls of nail lines converges on real elements (docs/experiments/line-search.md): each
// phase's moves (seconds of the cycle but the shots and passes) by patience (kicks in a row without improvement, as a
// multiple of the line count) and seed, with the time each run took.
#include <cstdio>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/LineSolvers.h"
#include "gantryplan/pipeline/ElementPlan.h"

using namespace gantryplan;

int main(int argc, char** argv) {
    PlanSettings settings;
    settings.costs = "euclidean";
    int seeds = 3;
    std::vector<std::string> files;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--seeds" && k + 1 < argc) seeds = std::stoi(argv[++k]);
        else files.push_back(a);
    }
    std::printf("| element | phase | lines | nails | patience x lines | seed | moves s | run s |\n|---|---|---|---|---|---|---|---|\n");
    for (const std::string& f : files) {
        try {
            const ElementPlan plan = planElementFile(f, defaultMachine(), settings);
            for (const PhasePlan& p : plan.phases) {
                const LineInstance& in = *p.instance;
                for (const double patience : {1.0, 3.0, 10.0, 30.0})
                    for (int seed = 1; seed <= seeds; ++seed) {
                        SolveOptions o;
                        o.seed = static_cast<std::uint64_t>(seed);
                        o.iterationLimit = static_cast<long long>(patience * in.numTasks());
                        o.timeLimitSeconds = 600;
                        const SolveResult r = solveLines(in, "ls", o);
                        std::printf("| %s | %s | %d | %d | %.0f | %d | %.2f | %.2f |\n", f.substr(f.find_last_of('/') + 1).c_str(), p.name.c_str(),
                                    in.numTasks(), in.totalNails(), patience, seed, r.cost - passCost(in, r.solution), r.stats.seconds);
                        std::fflush(stdout);
                    }
            }
        } catch (const Error& e) {
            std::printf("| %s | refused: %s |\n", f.c_str(), e.what());
        }
    }
    return 0;
}
