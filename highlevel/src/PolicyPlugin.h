#pragma once
// What the policy library (libgantryplan_policy, libtorch) offers the rest of gantryplan, which
// loads it with dlopen on first use (docs/policy.md "Loading"): so the CLI, a library consumer and
// Python start without torch until a policy decodes or trains. Private to gantryplan_highlevel
// (the loader, PolicySolver.cpp) and the policy library (the table, TorchPolicySolver.cpp).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"
#include "gantryplan/highlevel/policy/Trainer.h"

namespace gantryplan {

// Bumped when the table changes: a library of another build is refused by name, not called.
inline constexpr int kPolicyPluginVersion = 2;

struct PolicyPluginApi {
    int version = 0;
    std::unique_ptr<Solver> (*makeDecoder)(const std::string& name, const std::filesystem::path& modelFile,
                                           const DecodeOptions& decode,
                                           const std::vector<std::filesystem::path>& regionModelFiles) = nullptr;
    void (*setComputeThreads)(int threads) = nullptr;
    TrainSummary (*train)(const TrainOptions& options) = nullptr;
    void (*exportPolicy)(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile) = nullptr;
};

// The policy library's table, loaded once (beside libgantryplan_highlevel, or the file
// GANTRYPLAN_POLICY_LIBRARY names); IoError naming the file when it cannot be loaded.
const PolicyPluginApi& policyPlugin();

// The policy library's own implementations behind the table (Trainer.cpp).
TrainSummary trainPolicyWithTorch(const TrainOptions& options);
void exportPolicyWithTorch(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile);

}  // namespace gantryplan
