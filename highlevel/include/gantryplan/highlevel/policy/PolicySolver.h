#pragma once
// The attention policy's solvers and the rules of the shipped ones (docs/policy.md).
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/highlevel/policy/DecodePlan.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan {

// The attention policy as an SDVRP solver. No torch here, nor in the process until a policy
// decodes: the decoder and its models live in the policy library (libgantryplan_policy), loaded on
// the first decode (docs/policy.md "Loading"), so a program that never decodes never loads torch.
class PolicySolver final : public Solver {
public:
    // `modelFile` (InputError naming the file when it is missing; a file that is not a policy file
    // is refused on the first decode), and `regionModelFiles` for the regions of region decoding
    // (empty: `modelFile` decodes them): each region is decoded by the models its plan names and
    // keeps the shortest tours.
    PolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                 const std::vector<std::filesystem::path>& regionModelFiles = {});
    ~PolicySolver() override;

    std::string name() const override { return name_; }
    // Decodes with the instance's own matrix (coordinates required); sampling draws from a
    // generator seeded by options.seed and the decode seed, so calls never share random state.
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
    // Many instances at once: those of one size decode as one batch (one encoder pass for all their
    // symmetries), with the same tours as one at a time. stats.seconds is the batch's time per instance.
    std::vector<SolveResult> solveBatch(const std::vector<const Instance*>& instances,
                                        const SolveOptions& options) const override;
    bool solvesInBatches() const override { return true; }
    // What it decodes for `instance` (DecodePlan.h), without loading anything.
    DecodePlan plan(const Instance& instance) const;
    // Its name, the plan's estimate and the plan.
    std::string explain(const Instance& instance, const SolveOptions& options) const override;

private:
    const Solver& decoder() const;  // loads the policy library and the models on first use
    std::string name_;
    std::filesystem::path modelFile_;
    DecodeOptions decode_;
    std::vector<std::filesystem::path> regionModelFiles_;
    mutable std::once_flag loaded_;
    mutable std::unique_ptr<Solver> decoder_;
};

// Whether this process has loaded the policy library (a policy decoded or trained). Until it has,
// a first decode costs about kPolicyLibraryLoadSeconds more than its plan's estimate: libtorch and
// the library loaded (docs/policy.md "Loading"); `auto` does not spend a short limit on it.
bool policyLibraryLoaded();
inline constexpr double kPolicyLibraryLoadSeconds = 0.6;

// Threads of torch's CPU pool for every policy in this process (process-wide by torch's design;
// also OpenBLAS's). Until an application sets it, the first policy loaded sets 1: inference is
// per instance, where one thread is fastest and deterministic.
void setPolicyComputeThreads(int threads);

// The rules of the shipped policy solvers (policyPresets below). Each is chosen on the validation
// seed and measured on the test seed; the measurements are in docs/policy.md "Inference" and
// docs/experiments/policy-decoding.md under the section named.

// Frames of this many tasks and more are decoded one magazine per region, smaller ones both whole
// and in regions ("Regions along a closed tour", "Small frames both ways").
inline constexpr int kPolicyRegionsFromTasks = 50;
// Decode threads, fewer on a machine of fewer cores ("Decoding on two threads").
inline constexpr int kPolicyDecodeThreads = 2;
// Region models (the first) that decode the regions of frames below kPolicyRegionsFromTasks
// ("A third regions model").
inline constexpr int kPolicyRegionModelsBelow = 2;
// Cuts of a large frame in `policy` and `policy-greedy8`: the second along another rotation of the
// same closed tour ("Two cuts").
inline constexpr int kPolicyGreedyCuts = 2;
// `policy` on frames decoded in regions alone: its region models, the symmetries its regions are
// read under, the models of its further cuts ("Mirrored regions in `policy`").
inline constexpr int kPolicyGreedyRegionModels = 2;
inline constexpr int kPolicyGreedyRegionSymmetries = 2;
inline constexpr int kPolicyFurtherCutModels = 1;
// Frames of this many tasks and more are also cut along strips, petals out along one strip of
// rows and back along the next ("Strip cuts: petals for frames of 150 tasks and more"), the strip
// cuts by this many models ("Strip cuts in every decoder").
inline constexpr int kPolicyStripCutsFromTasks = 150;
inline constexpr int kPolicyStripCutModels = 1;
// `policy` reads frames of 20-49 tasks, and path-cost frames of any size, under this many
// symmetries, whole and in regions; path-cost frames of 50 tasks and more are read fully
// (DecodeOptions::pathCostFramesReadFully) ("Frames below 50 tasks read four ways", "Path-cost
// frames of 50 tasks and more read fully").
inline constexpr int kPolicyWholeFrameSymmetries = 4;
inline constexpr int kPolicyWholeFrameSymmetriesFromTasks = 20;

// The rules every shipped policy solver starts from: frames of `regionsFromTasks` tasks and more
// one magazine per region, smaller ones both whole and in regions (0 = always whole), those by
// the first kPolicyRegionModelsBelow region models; on up to kPolicyDecodeThreads threads.
DecodeOptions shippedDecodeOptions(int regionsFromTasks = kPolicyRegionsFromTasks);

// Region models (the first) of `policy-multistart` ("Multistart by two regions models").
inline constexpr int kPolicyMultistartRegionModels = 2;

// The first `count` of `regionModelFiles` (all of them if there are fewer), for the decoders
// that take fewer regions models (the shipped multistart: kPolicyMultistartRegionModels;
// sampling: one).
std::vector<std::filesystem::path> firstRegionModels(const std::vector<std::filesystem::path>& regionModelFiles, int count);

// One shipped policy solver: its name, what it does, its decode rules and how many of the region
// models (the first) decode its regions. The registry and `auto` both make theirs from this one
// table (docs/policy.md "The decode plan").
struct PolicyPreset {
    std::string name, description;
    DecodeOptions rules;
    int regionModels = 0;  // 0: every one
};
// "policy", "policy-greedy8", "policy-multistart", "policy-sample".
std::vector<PolicyPreset> policyPresets(int regionsFromTasks = kPolicyRegionsFromTasks);
// The preset of that name; InternalError when there is none.
PolicyPreset policyPreset(const std::string& name, int regionsFromTasks = kPolicyRegionsFromTasks);
// The preset's solver reading `modelFile`, its regions by the first preset.regionModels of `regionModelFiles`.
std::unique_ptr<PolicySolver> makePolicySolver(const PolicyPreset& preset, const std::filesystem::path& modelFile,
                                               const std::vector<std::filesystem::path>& regionModelFiles);

class SolverRegistry;
// Registers every preset, reading `modelFile`, regions by `regionModelFiles` (empty: `modelFile`).
void registerPolicySolvers(SolverRegistry& registry, const std::filesystem::path& modelFile,
                           int regionsFromTasks = kPolicyRegionsFromTasks,
                           const std::vector<std::filesystem::path>& regionModelFiles = {});

}  // namespace gantryplan
