#pragma once
// The attention policy's decoder with its models (libtorch): what PolicySolver (highlevel/policy/
// PolicySolver.h) runs once the policy library is loaded (PolicyPlugin.h). Inside the policy library only.
#include <filesystem>
#include <memory>
#include <vector>

#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan {

class TorchPolicySolver final : public Solver {
public:
    // Loads `modelFile` (InputError naming the file when it is missing or not a policy file), and
    // `regionModelFiles` for the regions of region decoding (empty: `modelFile` decodes them):
    // every region is decoded by each of them and keeps the shortest tours.
    // `wideRegionModelFiles` decode the regions of DecodeOptions::wideCutMagazines magazines (each
    // region the shortest of them); InputError when that cut is asked for without them.
    TorchPolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                      const std::vector<std::filesystem::path>& regionModelFiles = {},
                      const std::vector<std::filesystem::path>& wideRegionModelFiles = {});
    ~TorchPolicySolver() override;

    std::string name() const override { return name_; }
    // Decodes with the instance's own matrix (coordinates required); sampling draws from a
    // generator seeded by options.seed and the decode seed, so calls never share random state.
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
    // Many instances at once: those of one size decode as one batch (one encoder pass for all their
    // symmetries), with the same tours as one at a time. stats.seconds is the batch's time per instance.
    std::vector<SolveResult> solveBatch(const std::vector<const Instance*>& instances,
                                        const SolveOptions& options) const override;
    bool solvesInBatches() const override { return true; }

private:
    struct Model;
    // solveBatch on instances in the models' orientation (policyReadsTurned already applied).
    std::vector<SolveResult> solveOriented(const std::vector<const Instance*>& instances, const SolveOptions& options) const;
    // Instances decoded whole by one model, instance i's multistart from up to maxStarts[i] tasks.
    struct DecodeRequest {
        const Model* model = nullptr;
        std::vector<const Instance*> instances;
        std::vector<int> maxStarts;
        std::vector<int> paddedNodes;    // per instance: decoded padded to this many nodes, 0 = unpadded; empty: none
        std::vector<int> augmentations;  // per instance: read under this many symmetries; empty: DecodeOptions::augmentations
    };
    // Each request's results, in request order. The decode jobs of all requests (a model's
    // instances of one size and start set, as one batch) run on up to decode_.threads threads.
    std::vector<std::vector<SolveResult>> decodeWhole(const std::vector<DecodeRequest>& requests,
                                                      const SolveOptions& options) const;
    std::string name_;
    // Set once at construction; inference does not change them.
    std::shared_ptr<Model> model_;
    std::vector<std::shared_ptr<Model>> regionModels_;      // at least one
    std::vector<std::shared_ptr<Model>> wideRegionModels_;  // the wide cut's (DecodeOptions::wideCutMagazines)
    DecodeOptions decode_;
};

// Threads of torch's CPU pool (and OpenBLAS's) for every policy in this process.
void setTorchComputeThreads(int threads);

}  // namespace gantryplan
