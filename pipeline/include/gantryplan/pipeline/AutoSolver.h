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

struct AutoSettings {
    double exactShare = 0.5;        // of the time limit the exact solver may use, at most...
    double exactMaxSeconds = 10.0;  // ...and never more than this
    // Multistart decoding (every start x 8 symmetries) up to this many tasks with demand; beyond,
    // greedy under the 8 symmetries, or one greedy rollout, whichever fits `policyShare` of the time
    // limit (decoding costs about size^2 x rollouts; see AutoSolver.cpp), or none.
    int multistartMaxTasks = 20;
    double policyShare = 0.2;
    // Of the local search's annealing chains, those that start from the decoded sequence; the
    // others start from the search's own start, as `ls` alone does, so a decode in a worse basin
    // (walls: row-wise against block-wise tours) does not take every chain there.
    int warmStartChains = 2;
    // `ls` alone's run first, without the decode, when its iteration budget (3000 x tasks) is
    // expected to end within this share of the time left: an estimate of lsSecondsPerTask2 x
    // tasks^2 seconds (measured on one core: 0.07 s at 20 tasks, 0.57-0.78 s at 50, about 2.5 s
    // at 100; docs/benchmarks.md, "`auto` runs `ls` alone first").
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

private:
    AutoSettings settings_;
    std::unique_ptr<const Solver> exact_, ls_, greedy1_, greedy8_, multistart_;
    double greedyRegionDecodes_ = 1;  // greedy and greedy8 decode the regions once per regions model
};

}  // namespace gantryplan
