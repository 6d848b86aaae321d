#pragma once
// Runs the policy on a batch of rollouts until every demand is served.
#include <torch/torch.h>

#include <vector>

#include "AttentionModel.h"
#include "RolloutRandomStreams.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan::policy {

enum class Choice { Greedy, Sample };

struct RolloutOptions {
    Choice choice = Choice::Greedy;
    double topP = 1.0;           // nucleus sampling mass (sampling only)
    torch::Tensor forcedFirst;   // optional (R) long: first node of every rollout (POMO starts)
    // Sampling only: one stream per rollout row (one draw per sampled step); without it, torch's
    // generator.
    RolloutRandomStreams* streams = nullptr;
    int candidates = -1;                 // -1: the model's PolicyConfig::candidates
    // Imitation (rollout() only): step s takes (*teacher)[s] (R) long, the storage once they end;
    // logProb sums the model's log-probabilities of those actions (TeacherActions.h).
    const std::vector<torch::Tensor>* teacher = nullptr;
};

struct Rollout {
    torch::Tensor cost;     // (R) in scaled units
    torch::Tensor logProb;  // (R) sum of log-probabilities of the chosen (not forced) actions
    std::vector<torch::Tensor> actions, delivered;  // per step, (R)
    std::vector<torch::Tensor> stepLogProb;         // imitation only: per step, (R), with gradients
};

EncodedBatch repeatEach(const EncodedBatch& e, int times);
Rollout rollout(AttentionModel& model, const EncodedBatch& encoded, const PolicyBatch& batch, const RolloutOptions& options);
// rollout() for decoding without gradients (the solvers): the same actions, deliveries, costs and
// log-probabilities, bit for bit, with the state in plain arrays and the decoder's per-batch work
// done once (DecodingCache). Call under torch::InferenceMode or NoGradGuard.
Rollout inferenceRollout(AttentionModel& model, const EncodedBatch& encoded, const PolicyBatch& batch,
                         const RolloutOptions& options);
// inferenceRollout of several models of one architecture (AttentionModelImpl::decodesAlike) on
// one batch, each with its encoding of it, their steps run as one: rows m * R + r are model m's
// rollout of row r, its tours those of inferenceRollout up to the summation order of the stacked
// projections (bmm). No random streams (sampling's are per row of one model).
Rollout stackedInferenceRollout(const std::vector<AttentionModelImpl*>& models, const std::vector<EncodedBatch>& encoded,
                                const PolicyBatch& batch, const RolloutOptions& options);
// Tours of rollout `row` as a Solution (depot visits close tours).
Solution decodeSolution(const Rollout& r, int row);

}  // namespace gantryplan::policy
