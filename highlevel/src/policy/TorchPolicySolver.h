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
    // As PolicySolver's (highlevel/policy/PolicySolver.h), with the models loaded here: InputError
    // naming a file that is missing or not a policy file.
    TorchPolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                      const std::vector<std::filesystem::path>& regionModelFiles = {});
    ~TorchPolicySolver() override;

    std::string name() const override { return name_; }
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
    std::vector<SolveResult> solveBatch(const std::vector<const Instance*>& instances,
                                        const SolveOptions& options) const override;
    bool solvesInBatches() const override { return true; }

private:
    struct Model;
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
    std::vector<std::shared_ptr<Model>> regionModels_;  // at least one
    DecodeOptions decode_;
};

// Threads of torch's CPU pool (and OpenBLAS's) for every policy in this process.
void setTorchComputeThreads(int threads);

}  // namespace gantryplan
