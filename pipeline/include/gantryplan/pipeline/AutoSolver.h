#pragma once
// The default sequencer: the exact solver when it proves optimality within a small budget,
// otherwise the policy's best decode as the warm start of half the local search's annealing
// chains (the others from the search's own start), restarted from the best sequence while the
// time limit lasts; where `ls` alone fits the time well, its run comes first, the decode seeding
// the runs after it. stats.solver names the path taken, e.g. "auto: exact (proven)",
// "auto: policy-greedy8 -> ls x2" or "auto: ls alone".
#include <filesystem>
#include <memory>
#include <vector>

#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

class PolicySolver;
struct DecodePlan;

struct AutoSettings {
    double exactShare = 0.5;        // of the time limit the exact solver may use, at most...
    double exactMaxSeconds = 10.0;  // ...and never more than this
    // `policy-multistart` up to this many tasks with demand; beyond, `policy-greedy8` or `policy`,
    // the first whose decode plan's estimate (DecodePlan::estimatedSeconds) fits `policyShare` of
    // the time left, or none.
    int multistartMaxTasks = 20;
    double policyShare = 0.2;
    // Of the local search's annealing chains, those that start from the decoded sequence; the
    // others start from the search's own start, as `ls` alone does, so a decode in a worse basin
    // (walls: row-wise against block-wise tours) does not take every chain there.
    int warmStartChains = 2;
    // `ls` alone's run first, without the decode, when its iteration budget (3000 x tasks) is
    // expected to end within this share of the time left: an estimate of lsSecondsPerTask2 x
    // tasks^2 seconds (measured on one core: 0.07 s at 20 tasks, 0.57-0.78 s at 50, about 2.5 s
    // at 100; docs/experiments/policy-decoding.md, "`auto` runs `ls` alone first").
    double lsSecondsPerTask2 = 3e-4;
    double lsAloneFirstShare = 0.8;
};

class AutoSolver final : public Solver {
public:
    // `regionModels` decode the regions of large frames (empty: `policyModel`; PolicySolver).
    AutoSolver(const std::filesystem::path& policyModel, AutoSettings settings = {},
               const std::vector<std::filesystem::path>& regionModels = {});
    ~AutoSolver() override;
    std::string name() const override { return "auto"; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;

    // The steps it takes on `instance` within the options' time limit, the decode's plan with them.
    std::string explain(const Instance& instance, const SolveOptions& options) const override;

private:
    // The exact solver's budget on `instance`, 0 when its enumeration would not fit.
    double exactBudget(const Instance& instance, double limit) const;
    // The decoder of `instance` with `secondsLeft` (nullptr: none fits), its plan into `plan`.
    const PolicySolver* decoderFor(const Instance& instance, double secondsLeft, DecodePlan* plan) const;
    bool lsAloneFirst(const Instance& instance, double secondsLeft) const;
    // Whether a first decode would have to load the policy library in more than half of `secondsLeft`.
    static bool loadTakesTooLong(double secondsLeft);
    AutoSettings settings_;
    std::unique_ptr<const Solver> exact_, ls_;
    std::vector<std::unique_ptr<const PolicySolver>> decoders_;  // multistart, greedy8, greedy (policyPresets)
};

}  // namespace gantryplan
