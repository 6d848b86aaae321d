#pragma once
// Kool et al. (2019) attention model for the SDVRP, cost-matrix aware (docs/policy.md).
#include <torch/torch.h>

#include "PolicyBatch.h"
#include "RankGroup.h"
#include "SdvrpState.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan::policy {

// What the decoder reuses at every step: computed once per batch from the encoder.
struct EncodedBatch {
    torch::Tensor nodes;         // (R, N, D) node embeddings
    torch::Tensor fixedContext;  // (R, D) projected graph embedding
    torch::Tensor glimpseKey, glimpseValue, logitKey;  // (R, N, D)
};

// Inference decoding (no autograd): what nextLogProbabilities recomputes at every step, kept
// between steps. The node step (remaining demand) changes one node per row and step, so keys,
// values and logit keys are updated at that node only, and they are stored in the layouts that
// nextLogProbabilities copies theirs into: the same operations on the same operands, so the
// log-probabilities are bit for bit the same (tests/test_policy.cpp checks it step by step).
struct DecodingCache {
    int64_t rows = 0, nodes = 0;
    torch::Tensor nodeEmbeddings;    // (R * N, D)
    torch::Tensor fixedContext;      // (R, D)
    torch::Tensor nodeProjections;   // (R * N, 3D): glimpse key | value | logit key, before the node step
    torch::Tensor glimpseKeysT;      // (R, H, dk, N) contiguous, with the node step
    torch::Tensor glimpseValues;     // (R, H, N, dk) contiguous, with the node step
    torch::Tensor logitKeys;         // (R, N, D) contiguous, with the node step
    torch::Tensor distanceWeight, detourWeight;  // the decoder's bias weights, gains applied: (1), or (R, 1) stacked
    // Several models' rows at once (AttentionModelImpl::startStackedDecoding): rows m * R / M + r
    // are model m's, and the step's projections are theirs, stacked, transposed for bmm.
    int64_t models = 1;
    torch::Tensor stepContextWeightsT;  // (M, D + 1, D)
    torch::Tensor outWeightsT;          // (M, D, D)
    torch::Tensor nodeStepWeights;      // (M, 1, 3D)
};

// One decoding step's inputs, filled by the caller (Rollout.cpp) without torch ops.
struct DecodingStep {
    torch::Tensor context;     // (R, D + 1): current node embedding, magazine / Q
    torch::Tensor mask;        // (R, N) bool: infeasible or beyond the candidates
    torch::Tensor distRows;    // (R, N): dist[current, :]
    torch::Tensor detourRows;  // (R, N): detour[current, :] (detour bias only)
};

class AttentionModelImpl : public torch::nn::Module {
public:
    explicit AttentionModelImpl(const PolicyConfig& config);

    EncodedBatch encode(const PolicyBatch& batch);
    // Log-probabilities (R, N) of the next node; infeasible actions get -inf, and so do tasks
    // beyond the `candidates` nearest feasible ones (0 = none beyond).
    torch::Tensor nextLogProbabilities(const EncodedBatch& encoded, const PolicyBatch& batch, const SdvrpState& state,
                                       int candidates);
    // The same log-probabilities as nextLogProbabilities, from a cache (inference only: call under
    // torch::InferenceMode or NoGradGuard). startDecoding applies the node step of `remaining`
    // (R, N) to every node; updateNodes re-applies it at node at[r] - r * N of every row r, whose
    // remaining demand over Q is `remainingOverCapacity` (R).
    DecodingCache startDecoding(const EncodedBatch& encoded, const PolicyBatch& batch, const torch::Tensor& remaining);
    // One cache for several models of one architecture (decodesAlike) on the same batch, each
    // model's encoding of it: rows m * R + r are model m's row r. Their decoding steps then run as
    // one (nextLogProbabilities and updateNodes of any of them, on this cache): the per-step
    // operations, not their arithmetic, are what a small decode costs. Inference only.
    static DecodingCache startStackedDecoding(const std::vector<AttentionModelImpl*>& models, const std::vector<EncodedBatch>& encoded,
                                              const PolicyBatch& batch, const torch::Tensor& remaining);
    // Whether two models' decoding steps can share a stacked cache: the same architecture.
    bool decodesAlike(const AttentionModelImpl& other) const { return config_ == other.config_; }
    void updateNodes(DecodingCache& cache, const torch::Tensor& at, const torch::Tensor& remainingOverCapacity);
    torch::Tensor nextLogProbabilities(const DecodingCache& cache, const DecodingStep& step);
    const PolicyConfig& config() const { return config_; }
    // Data-parallel training: in training mode the encoder's batch statistics span the ranks of
    // `group` (synchronizedBatchNorm); null restores per-process statistics.
    void synchronizeBatchStatistics(c10::intrusive_ptr<RankGroup> group) { batchStatisticsGroup_ = std::move(group); }

private:
    // padding: (R, 1, 1, N) bool, true at padding nodes (PolicyBatch::ownNode), or undefined.
    // h: (R, N, D); or, with `own` defined (the batch's own nodes, flat indices into R x N), those
    // nodes' rows alone, packed, and so is the result.
    torch::Tensor multiHeadAttention(const torch::Tensor& h, const PolicyBatch& batch, int layer, const torch::Tensor& padding,
                                     const torch::Tensor& own);
    torch::Tensor normalize(torch::nn::BatchNorm1d& norm, const torch::Tensor& rows);

    PolicyConfig config_;
    torch::nn::Linear initDepot{nullptr}, initTask{nullptr};
    std::vector<torch::nn::Linear> qkv_, attnOut_, ff1_, ff2_;
    std::vector<torch::nn::BatchNorm1d> norm1_, norm2_;
    torch::Tensor encoderDistanceScale_;  // (layers, heads), starts at 0 = plain Kool
    torch::nn::Linear projectNodeEmbeddings{nullptr}, projectFixedContext{nullptr}, projectStepContext{nullptr},
        projectNodeStep{nullptr}, projectOut{nullptr};
    torch::Tensor decoderDistanceWeight_;  // scalar
    // Detour biases (config.detourBias), stored divided by their gains so that Adam, whose steps
    // are about one learning rate in the stored unit, can move them as far as a detour needs.
    torch::Tensor encoderDetourScale_;  // (layers, heads), starts at 0
    torch::Tensor decoderDetourWeight_;  // scalar
    c10::intrusive_ptr<RankGroup> batchStatisticsGroup_;
};
TORCH_MODULE(AttentionModel);

}  // namespace gantryplan::policy
