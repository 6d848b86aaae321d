// The policy solvers without torch: the shipped decode rules, and a PolicySolver that makes its
// decoder in the policy library (PolicyPlugin.h) on the first decode (docs/policy.md "Loading").
#include "gantryplan/highlevel/policy/PolicySolver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "PolicyPlugin.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/SolverRegistry.h"

namespace gantryplan {

PolicySolver::PolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                           const std::vector<std::filesystem::path>& regionModelFiles)
    : name_(std::move(name)), modelFile_(modelFile), decode_(decode), regionModelFiles_(regionModelFiles) {
    // A missing file is named now, before any long work; its contents are read on the first decode.
    std::vector<std::filesystem::path> files{modelFile_};
    files.insert(files.end(), regionModelFiles_.begin(), regionModelFiles_.end());
    for (const std::filesystem::path& f : files) {
        std::error_code ec;
        if (!std::filesystem::exists(f, ec)) throw InputError(f.string() + ": no such policy file");
    }
}

PolicySolver::~PolicySolver() = default;

const Solver& PolicySolver::decoder() const {
    std::call_once(loaded_, [this] { decoder_ = policyPlugin().makeDecoder(name_, modelFile_, decode_, regionModelFiles_); });
    return *decoder_;
}

SolveResult PolicySolver::solve(const Instance& instance, const SolveOptions& options) const {
    return decoder().solve(instance, options);
}

std::vector<SolveResult> PolicySolver::solveBatch(const std::vector<const Instance*>& instances,
                                                  const SolveOptions& options) const {
    return decoder().solveBatch(instances, options);
}

DecodePlan PolicySolver::plan(const Instance& instance) const {
    return planDecode(instance, decode_, static_cast<int>(regionModelFiles_.size()));
}

std::string PolicySolver::explain(const Instance& instance, const SolveOptions&) const {
    const DecodePlan p = plan(instance);
    std::ostringstream os;
    os << name_ << " on '" << instance.name() << "' (" << instance.numTasks() << " tasks, about " << p.estimatedSeconds()
       << " s on one thread): " << p.describe() << "  frame model " << modelFile_.filename().string();
    for (size_t m = 0; m < regionModelFiles_.size(); ++m)
        os << "; region model " << m + 1 << " " << regionModelFiles_[m].filename().string();
    if (regionModelFiles_.empty()) os << ", also its region model";
    os << "\n";
    return os.str();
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

std::vector<PolicyPreset> policyPresets(int regionsFromTasks) {
    // Why each rule and count: the constants above, docs/policy.md "Inference" and
    // docs/experiments/policy-decoding.md.
    const DecodeOptions base = withStripCuts(shippedDecodeOptions(regionsFromTasks));
    std::vector<PolicyPreset> presets;
    DecodeOptions greedy = base;
    greedy.cuts = kPolicyGreedyCuts;
    greedy.furtherCutModels = kPolicyFurtherCutModels;
    greedy.regionAugmentations = kPolicyGreedyRegionSymmetries;
    greedy.wholeFrameAugmentations = kPolicyWholeFrameSymmetries;
    greedy.wholeFrameAugmentationsFromTasks = kPolicyWholeFrameSymmetriesFromTasks;
    greedy.pathCostFramesReadFully = true;
    presets.push_back({"policy",
                       "attention policy, one greedy rollout, large frames cut two ways (150+ tasks also along strips) and "
                       "read as given and mirrored, frames of 20-49 tasks and path-cost frames read four ways (path-cost frames "
                       "of 50+ tasks also cut along strips, every cut by both regions models)",
                       greedy, kPolicyGreedyRegionModels});
    DecodeOptions multistart = base;
    multistart.multiStart = true;
    multistart.maxStarts = 24;  // every start on the paper's frames; bounded work on large ones
    // Frames of several regions: half the time and the same gaps on the validation seed; a frame
    // of one region keeps 24 (docs/experiments/policy-decoding.md, "Multistart from 12 starts a region").
    multistart.regionMaxStarts = 12;
    multistart.augmentations = 8;
    presets.push_back({"policy-multistart",
                       "attention policy: best greedy rollout over up to 24 start tasks (12 per region) x 8 symmetries, 150+ "
                       "tasks also cut along strips",
                       multistart, kPolicyMultistartRegionModels});
    DecodeOptions greedy8 = base;
    greedy8.augmentations = 8;
    greedy8.cuts = kPolicyGreedyCuts;
    presets.push_back({"policy-greedy8",
                       "attention policy: best greedy rollout over the 8 symmetries (one batch), large frames cut two ways "
                       "(150+ tasks also along strips)",
                       greedy8, 0});
    DecodeOptions sample = base;
    sample.samples = 16;
    sample.augmentations = 8;
    presets.push_back({"policy-sample",
                       "attention policy: 8 symmetries x (greedy + 16 top-p 0.95 samples), best kept, 150+ tasks also cut "
                       "along strips",
                       sample, 1});
    return presets;
}

PolicyPreset policyPreset(const std::string& name, int regionsFromTasks) {
    for (PolicyPreset& p : policyPresets(regionsFromTasks))
        if (p.name == name) return std::move(p);
    throw InternalError("no policy preset named '" + name + "'");
}

std::unique_ptr<PolicySolver> makePolicySolver(const PolicyPreset& preset, const std::filesystem::path& modelFile,
                                               const std::vector<std::filesystem::path>& regionModelFiles) {
    const std::vector<std::filesystem::path> models =
        preset.regionModels > 0 ? firstRegionModels(regionModelFiles, preset.regionModels) : regionModelFiles;
    return std::make_unique<PolicySolver>(preset.name, modelFile, preset.rules, models);
}

void registerPolicySolvers(SolverRegistry& registry, const std::filesystem::path& modelFile, int regionsFromTasks,
                           const std::vector<std::filesystem::path>& regionModelFiles) {
    SolverTraits traits;
    traits.readsPolicyModel = true;
    for (const PolicyPreset& preset : policyPresets(regionsFromTasks))
        registry.add(preset.name, preset.description + " (" + modelFile.filename().string() + ")", traits,
                     [preset, modelFile, regionModelFiles] { return makePolicySolver(preset, modelFile, regionModelFiles); });
}

}  // namespace gantryplan
