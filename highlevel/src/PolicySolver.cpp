// The policy solvers without torch: the shipped decode rules, and a PolicySolver that makes its
// decoder in the policy library (PolicyPlugin.h) on the first decode (docs/policy.md "Loading").
#include "gantryplan/highlevel/policy/PolicySolver.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "PolicyPlugin.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/SolverRegistry.h"

namespace gantryplan {

PolicySolver::PolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                           const std::vector<std::filesystem::path>& regionModelFiles,
                           const std::vector<std::filesystem::path>& wideRegionModelFiles)
    : name_(std::move(name)),
      modelFile_(modelFile),
      decode_(decode),
      regionModelFiles_(regionModelFiles),
      wideRegionModelFiles_(wideRegionModelFiles) {
    if (decode_.wideCutMagazines < 0 || (decode_.wideCutMagazines > 0 && wideRegionModelFiles.empty()))
        throw InputError(name_ + ": a cut of " + std::to_string(decode_.wideCutMagazines) +
                         " magazines per region needs its own region models (none given)");
    // A missing file is named now, before any long work; its contents are read on the first decode.
    std::vector<std::filesystem::path> files{modelFile_};
    files.insert(files.end(), regionModelFiles_.begin(), regionModelFiles_.end());
    files.insert(files.end(), wideRegionModelFiles_.begin(), wideRegionModelFiles_.end());
    for (const std::filesystem::path& f : files) {
        std::error_code ec;
        if (!std::filesystem::exists(f, ec)) throw InputError(f.string() + ": no such policy file");
    }
}

PolicySolver::~PolicySolver() = default;

const Solver& PolicySolver::decoder() const {
    std::call_once(loaded_, [this] {
        decoder_ = policyPlugin().makeDecoder(name_, modelFile_, decode_, regionModelFiles_, wideRegionModelFiles_);
    });
    return *decoder_;
}

SolveResult PolicySolver::solve(const Instance& instance, const SolveOptions& options) const {
    return decoder().solve(instance, options);
}

std::vector<SolveResult> PolicySolver::solveBatch(const std::vector<const Instance*>& instances,
                                                  const SolveOptions& options) const {
    return decoder().solveBatch(instances, options);
}

bool decodesInRegions(const Instance& instance, int regionsFromTasks) {
    return regionsFromTasks > 0 && instance.hasCoordinates() && instance.numTasks() >= regionsFromTasks;
}

bool policyReadsTurned(const Instance& instance) {
    if (!instance.hasCoordinates()) return false;
    std::set<long long> xs, ys;
    for (int i = 1; i <= instance.numTasks(); ++i) {
        xs.insert(std::llround(instance.coordinates()[static_cast<size_t>(i)].x * 1000.0));
        ys.insert(std::llround(instance.coordinates()[static_cast<size_t>(i)].y * 1000.0));
    }
    // Clearly fewer: a quarter more distinct y than x and at least two, so that scattered points
    // whose millimetres happen to coincide once are read as given.
    return ys.size() >= xs.size() + std::max<size_t>(2, (xs.size() + 3) / 4);
}

std::vector<std::filesystem::path> firstRegionModels(const std::vector<std::filesystem::path>& regionModelFiles, int count) {
    const size_t kept = std::min(regionModelFiles.size(), static_cast<size_t>(std::max(0, count)));
    return {regionModelFiles.begin(), regionModelFiles.begin() + static_cast<std::ptrdiff_t>(kept)};
}

DecodeOptions shippedDecodeOptions(int regionsFromTasks) {
    DecodeOptions d;
    d.regionsFromTasks = regionsFromTasks;
    d.regionsBelowToo = true;
    d.regionModelsBelow = kPolicyRegionModelsBelow;
    d.padRegions = true;
    d.threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, kPolicyDecodeThreads);
    return d;
}

namespace {
// Every shipped solver cuts frames of kPolicyStripCutsFromTasks tasks and more along strips too,
// decoded by the first kPolicyStripCutModels regions models.
DecodeOptions withStripCuts(DecodeOptions d) {
    d.stripCutsFromTasks = kPolicyStripCutsFromTasks;
    d.stripCutModels = kPolicyStripCutModels;
    return d;
}
}  // namespace

DecodeOptions greedyPolicyDecodeOptions(int regionsFromTasks) {
    DecodeOptions d = withStripCuts(shippedDecodeOptions(regionsFromTasks));
    d.cuts = kPolicyGreedyCuts;
    d.furtherCutModels = kPolicyFurtherCutModels;
    d.regionAugmentations = kPolicyGreedyRegionSymmetries;
    d.wholeFrameAugmentations = kPolicyWholeFrameSymmetries;
    d.wholeFrameAugmentationsFromTasks = kPolicyWholeFrameSymmetriesFromTasks;
    d.pathCostFramesReadFully = true;
    return d;
}

void registerPolicySolvers(SolverRegistry& registry, const std::filesystem::path& modelFile, int regionsFromTasks,
                           const std::vector<std::filesystem::path>& regionModelFiles) {
    SolverTraits traits;
    traits.readsPolicyModel = true;
    // Greedy8 decodes every region with each regions model, the shorter kept: on the validation
    // seed 0.3 points shorter at 30-200 tasks for a second region decode. Greedy takes the first two
    // and reads large frames' regions mirrored too (kPolicyGreedyRegionModels), multistart the first
    // two (kPolicyMultistartRegionModels), within the 20 ms and 0.3 s at 100 tasks; sampling
    // the first (docs/experiments/policy-decoding.md, "Two regions models", "Multistart by two regions models",
    // "Mirrored regions in `policy`").
    const std::vector<std::filesystem::path> singleRegionModel = firstRegionModels(regionModelFiles, 1);
    const std::vector<std::filesystem::path> greedyRegionModels = firstRegionModels(regionModelFiles, kPolicyGreedyRegionModels);
    const std::vector<std::filesystem::path> multistartRegionModels =
        firstRegionModels(regionModelFiles, kPolicyMultistartRegionModels);
    registry.add("policy",
                 "attention policy, one greedy rollout (" + modelFile.filename().string() +
                     "), large frames cut two ways (150+ tasks also along strips) and read as given and mirrored, frames of "
                     "20-49 tasks and path-cost frames read four ways (path-cost frames of 50+ tasks also cut along strips, "
                     "every cut by both regions models)",
                 traits, [modelFile, regionsFromTasks, greedyRegionModels] {
                     return std::make_unique<PolicySolver>("policy", modelFile, greedyPolicyDecodeOptions(regionsFromTasks),
                                                           greedyRegionModels);
                 });
    registry.add("policy-multistart",
                 "attention policy: best greedy rollout over up to 24 start tasks (12 per region) x 8 symmetries, 150+ tasks "
                 "also cut along strips",
                 traits, [modelFile, regionsFromTasks, multistartRegionModels] {
                     DecodeOptions d = withStripCuts(shippedDecodeOptions(regionsFromTasks));
                     d.multiStart = true;
                     d.maxStarts = 24;  // every start on the paper's frames; bounded work on large ones
                     // Frames of several regions: half the time and the same gaps on the validation
                     // seed; a frame of one region keeps 24 (docs/benchmarks.md, "Multistart from 12
                     // starts a region").
                     d.regionMaxStarts = 12;
                     d.augmentations = 8;
                     return std::make_unique<PolicySolver>("policy-multistart", modelFile, d, multistartRegionModels);
                 });
    registry.add("policy-greedy8",
                 "attention policy: best greedy rollout over the 8 symmetries (one batch), large frames cut two ways (150+ tasks "
                 "also along strips)",
                 traits, [modelFile, regionsFromTasks, regionModelFiles] {
                     DecodeOptions d = withStripCuts(shippedDecodeOptions(regionsFromTasks));
                     d.augmentations = 8;
                     d.cuts = kPolicyGreedyCuts;
                     return std::make_unique<PolicySolver>("policy-greedy8", modelFile, d, regionModelFiles);
                 });
    registry.add("policy-sample",
                 "attention policy: 8 symmetries x (greedy + 16 top-p 0.95 samples), best kept, 150+ tasks also cut along strips",
                 traits, [modelFile, regionsFromTasks, singleRegionModel] {
                     DecodeOptions d = withStripCuts(shippedDecodeOptions(regionsFromTasks));
                     d.samples = 16;
                     d.augmentations = 8;
                     return std::make_unique<PolicySolver>("policy-sample", modelFile, d, singleRegionModel);
                 });
}

}  // namespace gantryplan
