#include "highlevel/policy/PolicySolver.h"

#include <ATen/CPUGeneratorImpl.h>

#include <mutex>

#include "ComputeThreads.h"
#include "ModelFile.h"
#include "Rollout.h"
#include "highlevel/CostEvaluator.h"
#include "highlevel/SolverRegistry.h"
#include "core/Stopwatch.h"

namespace gantryplan {

namespace {
std::once_flag defaultThreads;
}  // namespace

void setPolicyComputeThreads(int threads) {
    std::call_once(defaultThreads, [] {});  // an explicit choice wins over the default
    policy::setComputeThreads(threads);
}

struct PolicySolver::Model {
    // The module holder is a shared handle: inference through a const Model is fine (eval mode,
    // no gradients, nothing cached in the module).
    policy::AttentionModel net{nullptr};
};

PolicySolver::PolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode)
    : name_(std::move(name)), decode_(decode) {
    std::call_once(defaultThreads, [] { policy::setComputeThreads(1); });
    auto m = std::make_shared<Model>();
    m->net = policy::loadModel(modelFile);
    m->net->eval();
    model_ = std::move(m);
}

PolicySolver::~PolicySolver() = default;

SolveResult PolicySolver::solve(const Instance& instance, const SolveOptions& options) const {
    Stopwatch clock;
    torch::NoGradGuard noGrad;
    at::Generator generator = at::detail::createCPUGenerator(options.seed ^ decode_.seed);
    const std::vector<int64_t> starts = [&] {
        std::vector<int64_t> s;
        for (int i = 1; i <= instance.numTasks(); ++i)
            if (instance.demand(i) > 0) s.push_back(i);
        return s;
    }();
    SolveResult result;
    result.stats.solver = name_;
    double best = std::numeric_limits<double>::infinity();
    auto consider = [&](const policy::Rollout& r, const policy::PolicyBatch& batch) {
        const torch::Tensor metres = r.cost * batch.scale;
        const int row = static_cast<int>(metres.argmin().item<int64_t>());
        Solution candidate = policy::decodeSolution(r, row);
        const double c = solutionCost(instance, candidate);
        if (c < best) best = c, result.solution = std::move(candidate);
    };
    if (starts.empty()) {
        result.stats.status = SolveStatus::Feasible;
        return result;
    }
    for (int a = 0; a < std::max(1, decode_.augmentations); ++a) {
        const policy::PolicyBatch batch = policy::makeBatch({&instance}, a);
        const policy::EncodedBatch encoded = model_->net->encode(batch);
        consider(policy::rollout(model_->net, encoded, batch, {}), batch);
        if (decode_.multiStart) {
            const int R = static_cast<int>(starts.size());
            policy::RolloutOptions o;
            o.forcedFirst = torch::tensor(starts, torch::kLong);
            const policy::PolicyBatch many = batch.repeatEach(R);
            consider(policy::rollout(model_->net, policy::repeatEach(encoded, R), many, o), many);
        }
        if (decode_.samples > 0) {
            policy::RolloutOptions o;
            o.choice = policy::Choice::Sample;
            o.topP = decode_.topP;
            o.generator = &generator;
            const policy::PolicyBatch many = batch.repeatEach(decode_.samples);
            consider(policy::rollout(model_->net, policy::repeatEach(encoded, decode_.samples), many, o), many);
        }
    }
    result.cost = best;
    result.stats.status = SolveStatus::Feasible;
    result.stats.seconds = clock.seconds();
    return result;
}

void registerPolicySolvers(SolverRegistry& registry, const std::filesystem::path& modelFile) {
    SolverTraits traits;
    traits.readsPolicyModel = true;
    registry.add("policy", "attention policy, one greedy rollout (" + modelFile.filename().string() + ")", traits,
                 [modelFile] { return std::make_unique<PolicySolver>("policy", modelFile, DecodeOptions{}); });
    registry.add("policy-multistart", "attention policy: best greedy rollout over every start task x 8 symmetries", traits,
                 [modelFile] {
                     DecodeOptions d;
                     d.multiStart = true;
                     d.augmentations = 8;
                     return std::make_unique<PolicySolver>("policy-multistart", modelFile, d);
                 });
    registry.add("policy-sample", "attention policy: 8 symmetries x (greedy + 16 top-p 0.95 samples), best kept", traits,
                 [modelFile] {
                     DecodeOptions d;
                     d.samples = 16;
                     d.augmentations = 8;
                     return std::make_unique<PolicySolver>("policy-sample", modelFile, d);
                 });
}

}  // namespace gantryplan
