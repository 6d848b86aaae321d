#include "gantryplan/pipeline/AutoSolver.h"

#include <algorithm>
#include <cmath>
#include <sstream>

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
    // The shipped policy solvers themselves (policyPresets): `auto`'s decodes are theirs.
    for (const char* name : {"policy-multistart", "policy-greedy8", "policy"})
        decoders_.push_back(makePolicySolver(policyPreset(name), policyModel, regionModels));
}

double AutoSolver::exactBudget(const Instance& instance, double limit) const {
    const int tasks = tasksWithDemand(instance);
    const double budget = std::min(settings_.exactMaxSeconds, settings_.exactShare * limit);
    // The exact solver's route enumeration (2^k subsets x k^2) runs to its end whatever the time
    // limit: try it only when that part fits the budget (measured: ~1 s for 20 tasks, 0.2 s for 18).
    const double enumerationSeconds = 2.5e-9 * std::ldexp(1.0, tasks) * tasks * tasks;
    return tasks <= SubsetTsp::kMaxCustomers && enumerationSeconds <= budget ? budget : 0.0;
}

bool AutoSolver::loadTakesTooLong(double secondsLeft) {
    return !policyLibraryLoaded() && kPolicyLibraryLoadSeconds > 0.5 * secondsLeft;
}

const PolicySolver* AutoSolver::decoderFor(const Instance& instance, double secondsLeft, DecodePlan* plan) const {
    // A first decode in this process loads the policy library too: not when that alone would
    // take more than half the time left, as in a replan's short limit (docs/policy.md "Loading").
    if (loadTakesTooLong(secondsLeft)) return nullptr;
    // Multistart on small frames, whatever its plan (planned only to be shown); beyond, the
    // fullest decode whose plan fits policyShare of the time left.
    if (tasksWithDemand(instance) <= settings_.multistartMaxTasks) {
        if (plan) *plan = decoders_[0]->plan(instance);
        return decoders_[0].get();
    }
    for (const auto& decoder : {decoders_[1].get(), decoders_[2].get()}) {
        DecodePlan p = decoder->plan(instance);
        if (p.estimatedSeconds() <= settings_.policyShare * secondsLeft) {
            if (plan) *plan = std::move(p);
            return decoder;
        }
    }
    return nullptr;
}

bool AutoSolver::lsAloneFirst(const Instance& instance, double secondsLeft) const {
    const double tasks = tasksWithDemand(instance);
    return settings_.lsSecondsPerTask2 * tasks * tasks <= settings_.lsAloneFirstShare * secondsLeft;
}

std::string AutoSolver::explain(const Instance& instance, const SolveOptions& options) const {
    const double limit = options.timeLimitSeconds > 0 ? options.timeLimitSeconds : 60.0;
    std::ostringstream os;
    os << "auto, " << limit << " s:\n";
    const double exact = exactBudget(instance, limit);
    if (exact > 0)
        os << "1. exact for up to " << exact << " s; a proven optimum is the answer, otherwise on with what it found\n";
    const double left = limit - exact;
    DecodePlan plan;
    const PolicySolver* decoder = decoderFor(instance, left, &plan);
    int step = exact > 0 ? 2 : 1;
    if (decoder)
        os << step++ << ". " << decoder->name() << " (about " << plan.estimatedSeconds()
           << " s on one thread): " << plan.describe();
    else {
        if (loadTakesTooLong(left))
            os << step++ << ". no decode: loading the policy library (about " << kPolicyLibraryLoadSeconds
               << " s) would take more than half the " << left << " s left\n";
        else
            os << step++ << ". no decode: none fits " << settings_.policyShare << " of the " << left << " s left\n";
    }
    os << step << ". ls for the rest of the time, restarted from the best while time is left"
       << (lsAloneFirst(instance, left) ? "; its first run alone (its own start), the decode seeding the runs after it"
                                        : ", its first run seeded by the best so far")
       << "\n";
    return os.str();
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
    if (const double budget = exactBudget(instance, limit); budget > 0) {
        SolveOptions exact = options;
        exact.timeLimitSeconds = budget;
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
    const PolicySolver* policy = decoderFor(instance, limit - clock.seconds(), nullptr);
    if (policy) {
        SolveResult decoded = policy->solve(instance, options);
        log(policy->name() + " in " + std::to_string(decoded.stats.seconds) + " s");
        consider(std::move(decoded), policy->name());
    }
    // When `ls` alone would end its iteration budget well within the time left, its very run
    // (its seed, its own start, no warm start) comes first: `auto` is then never longer than `ls`
    // with the same budget, and the decode seeds the runs after it. Otherwise the decode seeds the
    // first run, whose time `ls` alone would spend on its own start.
    const bool aloneFirst = lsAloneFirst(instance, limit - clock.seconds());
    // The local search from the best sequence so far, restarted (next seed, from the best) while
    // time is left: one run stops at its iteration budget, long limits buy further runs.
    const std::string decodedBy = path;
    for (int run = 0; limit - clock.seconds() > 0.01; ++run) {
        SolveOptions polish = options;
        polish.timeLimitSeconds = limit - clock.seconds();
        polish.seed = options.seed + static_cast<std::uint64_t>(run);
        const bool alone = run == 0 && aloneFirst;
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
