#include "gantryplan/pipeline/AutoSolver.h"

#include <algorithm>
#include <cmath>

#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/ExactSolver.h"
#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/SubsetTsp.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"

namespace gantryplan {

namespace {
int tasksWithDemand(const Instance& instance) {
    int n = 0;
    for (int i = 1; i <= instance.numTasks(); ++i) n += instance.demand(i) > 0;
    return n;
}
}  // namespace

AutoSolver::AutoSolver(const std::filesystem::path& policyModel, AutoSettings settings, const std::vector<std::filesystem::path>& regionModels)
    : settings_(settings), exact_(std::make_unique<ExactSolver>()),
      ls_(std::make_unique<LocalSearchSolver>(LocalSearchSolver::Settings{settings.warmStartChains})) {
    // The shipped solvers' decoding: large frames in regions (the time estimates below follow it).
    // greedy8 cuts large frames as `policy-greedy8` does; the one greedy rollout, the decode for
    // budgets too tight for greedy8, keeps one cut (half its region decodes).
    const DecodeOptions greedy = shippedDecodeOptions();
    DecodeOptions symmetries = greedy;
    symmetries.augmentations = 8;
    symmetries.cuts = kPolicyGreedyCuts;
    // As the shipped solvers: greedy and greedy8 with every regions model, multistart with the first two.
    greedy8_ = std::make_unique<PolicySolver>("policy-greedy8", policyModel, symmetries, regionModels);
    greedy1_ = std::make_unique<PolicySolver>("policy", policyModel, greedy, regionModels);
    DecodeOptions multistart = symmetries;
    multistart.multiStart = true;
    multistart_ = std::make_unique<PolicySolver>("policy-multistart", policyModel, multistart,
                                               firstRegionModels(regionModels, kPolicyMultistartRegionModels));
    greedyRegionDecodes_ = static_cast<double>(std::max<size_t>(1, regionModels.size()));
}

AutoSolver::~AutoSolver() = default;

SolveResult AutoSolver::solve(const Instance& instance, const SolveOptions& options) const {
    Stopwatch clock;
    const double limit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 60.0;
    auto log = [&](const std::string& line) {
        if (options.log) options.log("auto: " + line);
    };
    SolveResult best;
    best.stats.status = SolveStatus::NoSolution;
    std::string path;
    auto consider = [&](SolveResult r, const std::string& step) {
        if (r.stats.status == SolveStatus::NoSolution) return;
        if (best.stats.status == SolveStatus::NoSolution || r.cost < best.cost - 1e-9 || r.stats.status == SolveStatus::Optimal) {
            path = step;
            best = std::move(r);
        }
    };
    const int tasks = tasksWithDemand(instance);
    const double exactBudget = std::min(settings_.exactMaxSeconds, settings_.exactShare * limit);
    // The exact solver's route enumeration (2^k subsets x k^2) runs to its end whatever the time
    // limit: try it only when that part fits the budget (measured: ~1 s for 20 tasks, 0.2 s for 18).
    const double enumerationSeconds = 2.5e-9 * std::ldexp(1.0, tasks) * tasks * tasks;
    if (tasks <= SubsetTsp::kMaxCustomers && enumerationSeconds <= exactBudget) {
        SolveOptions exact = options;
        exact.timeLimitSeconds = exactBudget;
        SolveResult r = exact_->solve(instance, exact);
        log("exact in " + std::to_string(r.stats.seconds) + " s: " + toString(r.stats.status));
        const bool proven = r.stats.status == SolveStatus::Optimal;
        consider(std::move(r), proven ? "exact (proven)" : "exact");
        if (proven) {
            best.stats.solver = "auto: " + path;
            best.stats.seconds = clock.seconds();
            return best;
        }
    }
    // Decoding time, measured on one core: ~2.7e-6 s x nodes^2 per greedy rollout in a batch of 8,
    // ~5.4e-6 s x nodes^2 for a rollout alone; in regions, the nodes^2 of one magazine's region
    // (its tasks and the storage, a split task at each end) per magazine, once per regions model
    // for the greedy decodes, and the cut, ~3e-5 s a task
    // (2.8 ms for 98 tasks, 4.6 ms for 194: docs/benchmarks.md); smaller frames both ways. On the
    // shipped decode's two threads the decode takes less: these stay upper bounds.
    const bool cutOnly = decodesInRegions(instance, kPolicyRegionsFromTasks);
    const double wholeNodes2 = cutOnly ? 0.0 : static_cast<double>(instance.numNodes()) * instance.numNodes();
    double greedyRegionNodes2 = 0.0, cutSeconds = 0.0;
    if (instance.hasCoordinates()) {
        const double magazines = std::max(1, instance.minimumTours());
        const double regionNodes = instance.numTasks() / magazines + 3;
        greedyRegionNodes2 = greedyRegionDecodes_ * magazines * regionNodes * regionNodes;
        cutSeconds = 3e-5 * instance.numTasks();
    }
    // greedy8 decodes the regions of each of its cuts (kPolicyGreedyCuts where the frame is cut only).
    const double greedy8Cuts = cutOnly ? kPolicyGreedyCuts : 1;
    const double decodeBudget = settings_.policyShare * (limit - clock.seconds()) - cutSeconds;
    const Solver* policy = tasks <= settings_.multistartMaxTasks                                           ? multistart_.get()
                           : 8 * 2.7e-6 * (wholeNodes2 + greedy8Cuts * greedyRegionNodes2) <= decodeBudget ? greedy8_.get()
                           : 5.4e-6 * (wholeNodes2 + greedyRegionNodes2) <= decodeBudget                   ? greedy1_.get()
                                                                                                           : nullptr;
    if (policy) {
        SolveResult decoded = policy->solve(instance, options);
        log(policy->name() + " in " + std::to_string(decoded.stats.seconds) + " s");
        consider(std::move(decoded), policy->name());
    }
    // When `ls` alone would end its iteration budget well within the time left, its very run
    // (its seed, its own start, no warm start) comes first: `auto` is then never longer than `ls`
    // with the same budget, and the decode seeds the runs after it. Otherwise the decode seeds the
    // first run, whose time `ls` alone would spend on its own start.
    const bool lsAloneFirst = settings_.lsSecondsPerTask2 * tasks * tasks <= settings_.lsAloneFirstShare * (limit - clock.seconds());
    // The local search from the best sequence so far, restarted (next seed, from the best) while
    // time is left: one run stops at its iteration budget, long limits buy further runs.
    const std::string decodedBy = path;
    for (int run = 0; limit - clock.seconds() > 0.01; ++run) {
        SolveOptions polish = options;
        polish.timeLimitSeconds = limit - clock.seconds();
        polish.seed = options.seed + static_cast<std::uint64_t>(run);
        const bool alone = run == 0 && lsAloneFirst;
        if (best.stats.status != SolveStatus::NoSolution && !alone) polish.warmStart = best.solution;
        SolveResult r = ls_->solve(instance, polish);
        const bool outOfTime = r.stats.hitTimeLimit;
        log("ls run " + std::to_string(run + 1) + " in " + std::to_string(r.stats.seconds) + " s: " + std::to_string(r.cost) + " m");
        consider(std::move(r), alone ? "ls alone" : (decodedBy.empty() ? "" : decodedBy + " -> ") + "ls x" + std::to_string(run + 1));
        if (outOfTime) break;
    }
    if (best.stats.status != SolveStatus::NoSolution && best.stats.status != SolveStatus::Optimal) best.stats.status = SolveStatus::Feasible;
    best.stats.solver = "auto: " + path;
    best.stats.seconds = clock.seconds();
    return best;
}

}  // namespace gantryplan
