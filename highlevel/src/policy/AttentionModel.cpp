#include "AttentionModel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "SynchronizedBatchNorm.h"
#include "gantryplan/core/Error.h"

namespace gantryplan::policy {

using torch::indexing::Slice;

namespace {
// At weight 1 the decoder treats a detour of 10 % of the scene's extent as one logit. Measured on
// 200 cluttered validation cells with the path-aware weights before any fine-tuning: gains 0, 3
// and 10 give the same greedy gap (4.0 %), 30 and 100 make it worse (8.0 %, 9.6 %).
constexpr double kEncoderDetourGain = 10.0;
constexpr double kDecoderDetourGain = 10.0;
// Packed rows (the nodes `own` names, in order) back in a layout of `rows` rows, the others zero.
torch::Tensor unpack(const torch::Tensor& packed, const torch::Tensor& own, int64_t rows) {
    return torch::zeros({rows, packed.size(1)}, packed.options()).index_copy_(0, own, packed);
}
}  // namespace

AttentionModelImpl::AttentionModelImpl(const PolicyConfig& config) : config_(config) {
    config.validate();
    const int D = config.embeddingDim, F = config.feedForwardDim;
    initDepot = register_module("init_depot", torch::nn::Linear(2, D));
    initTask = register_module("init_task", torch::nn::Linear(3, D));
    for (int l = 0; l < config.encoderLayers; ++l) {
        const std::string p = "layer" + std::to_string(l) + "_";
        qkv_.push_back(register_module(p + "qkv", torch::nn::Linear(torch::nn::LinearOptions(D, 3 * D).bias(false))));
        attnOut_.push_back(register_module(p + "attn_out", torch::nn::Linear(D, D)));
        norm1_.push_back(register_module(p + "norm1", torch::nn::BatchNorm1d(D)));
        ff1_.push_back(register_module(p + "ff1", torch::nn::Linear(D, F)));
        ff2_.push_back(register_module(p + "ff2", torch::nn::Linear(F, D)));
        norm2_.push_back(register_module(p + "norm2", torch::nn::BatchNorm1d(D)));
    }
    encoderDistanceScale_ =
        register_parameter("encoder_distance_scale", torch::zeros({std::max(1, config.encoderLayers), config.heads}),
                           config.matrixBias);
    auto noBias = [](int in, int out) { return torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(false)); };
    projectNodeEmbeddings = register_module("project_node_embeddings", noBias(D, 3 * D));
    projectFixedContext = register_module("project_fixed_context", noBias(D, D));
    projectStepContext = register_module("project_step_context", noBias(D + 1, D));
    projectNodeStep = register_module("project_node_step", noBias(1, 3 * D));
    projectOut = register_module("project_out", noBias(D, D));
    decoderDistanceWeight_ = register_parameter("decoder_distance_weight", torch::ones({1}), config.matrixBias);
    if (config.detourBias) {
        encoderDetourScale_ =
            register_parameter("encoder_detour_scale", torch::zeros({std::max(1, config.encoderLayers), config.heads}));
        decoderDetourWeight_ = register_parameter("decoder_detour_weight", torch::ones({1}));
    }
}

torch::Tensor AttentionModelImpl::multiHeadAttention(const torch::Tensor& h, const PolicyBatch& batch, int layer,
                                                     const torch::Tensor& padding, const torch::Tensor& own) {
    const int64_t R = batch.size(), N = batch.nodes(), H = config_.heads, dk = config_.embeddingDim / H;
    torch::Tensor projected = qkv_[layer]->forward(h);
    if (own.defined()) projected = unpack(projected, own, R * N).view({R, N, 3 * H * dk});
    auto parts = projected.chunk(3, -1);
    auto heads = [&](const torch::Tensor& t) { return t.view({R, N, H, dk}).permute({0, 2, 1, 3}); };
    const torch::Tensor q = heads(parts[0]), k = heads(parts[1]), v = heads(parts[2]);
    torch::Tensor scores = torch::matmul(q, k.transpose(-1, -2)) / std::sqrt(static_cast<double>(dk));
    // Without gradients the (R, H, N, N) temporaries are updated in place: the same kernels and
    // values, fewer fresh pages (a batch of 256 paper instances: 3 MB per temporary).
    const bool inPlace = !torch::GradMode::is_enabled();
    auto subtract = [&](const torch::Tensor& bias) { scores = inPlace ? scores.sub_(bias) : scores - bias; };
    if (config_.matrixBias) subtract(encoderDistanceScale_[layer].view({1, H, 1, 1}) * batch.dist.unsqueeze(1));
    if (config_.detourBias)
        subtract(kEncoderDetourGain * encoderDetourScale_[layer].view({1, H, 1, 1}) * batch.detour.unsqueeze(1));
    // No node attends to padding: its weight is exactly 0, so a real node's attention is its own instance's.
    if (padding.defined())
        scores = inPlace ? scores.masked_fill_(padding, -std::numeric_limits<float>::infinity())
                         : scores.masked_fill(padding, -std::numeric_limits<float>::infinity());
    torch::Tensor out = torch::matmul(torch::softmax(scores, -1), v).permute({0, 2, 1, 3}).reshape({R, N, H * dk});
    if (own.defined()) out = out.view({R * N, H * dk}).index_select(0, own);
    return attnOut_[layer]->forward(out);
}

torch::Tensor AttentionModelImpl::normalize(torch::nn::BatchNorm1d& norm, const torch::Tensor& rows) {
    if (batchStatisticsGroup_ && is_training()) return synchronizedBatchNorm(rows, *norm, batchStatisticsGroup_);
    return norm->forward(rows);
}

EncodedBatch AttentionModelImpl::encode(const PolicyBatch& batch) {
    const int64_t R = batch.size(), N = batch.nodes(), D = config_.embeddingDim;
    const torch::Tensor depot = initDepot->forward(batch.coords.index({Slice(), Slice(0, 1)}));
    const torch::Tensor taskFeatures =
        torch::cat({batch.coords.index({Slice(), Slice(1)}),
                    (batch.demand.index({Slice(), Slice(1)}) / batch.capacity.unsqueeze(1)).unsqueeze(2)},
                   2);
    torch::Tensor h = torch::cat({depot, initTask->forward(taskFeatures)}, 1);
    const torch::Tensor padding = batch.ownNode.defined() ? (~batch.ownNode).view({R, 1, 1, N}) : torch::Tensor();
    // Inference on a padded batch: the linear layers and the norms (per-node affine maps in eval
    // mode) see the instances' own nodes alone, packed, and only attention the padded layout. A
    // padding node's embedding is read by nothing (masked out of attention, the graph mean and
    // every decoder choice), so it is left zero instead of computed: a frame's regions padded to
    // its largest carry about a quarter padding.
    const torch::Tensor own = batch.ownNode.defined() && !is_training() && !torch::GradMode::is_enabled()
                                  ? batch.ownNode.reshape({R * N}).nonzero().squeeze(1)
                                  : torch::Tensor();
    if (own.defined()) h = h.view({R * N, D}).index_select(0, own);
    const int64_t rows = own.defined() ? own.size(0) : R * N;
    auto inLayout = [&](const torch::Tensor& t) { return own.defined() ? t : t.view({R, N, D}); };
    for (int l = 0; l < config_.encoderLayers; ++l) {
        h = inLayout(normalize(norm1_[l], (h + multiHeadAttention(h, batch, l, padding, own)).view({rows, D})));
        // In place without gradients: the widest temporary (R * N x 512, 10 MB at batch 256).
        torch::Tensor hidden = ff1_[l]->forward(h);
        hidden = torch::GradMode::is_enabled() ? torch::relu(hidden) : hidden.relu_();
        h = inLayout(normalize(norm2_[l], (h + ff2_[l]->forward(hidden)).view({rows, D})));
    }
    EncodedBatch e;
    torch::Tensor projections = projectNodeEmbeddings->forward(h);
    if (own.defined()) {
        h = unpack(h, own, R * N).view({R, N, D});
        projections = unpack(projections, own, R * N).view({R, N, 3 * D});
    }
    e.nodes = h;
    // The graph embedding is the mean of the instance's own nodes (padding's embeddings are
    // defined but count for nothing).
    const torch::Tensor graph =
        batch.ownNode.defined()
            ? (h * batch.ownNode.unsqueeze(2)).sum(1) / batch.ownNode.sum(1, /*keepdim=*/true).to(h.scalar_type())
            : h.mean(1);
    e.fixedContext = projectFixedContext->forward(graph);
    auto kv = projections.chunk(3, -1);
    e.glimpseKey = kv[0];
    e.glimpseValue = kv[1];
    e.logitKey = kv[2];
    return e;
}

torch::Tensor AttentionModelImpl::nextLogProbabilities(const EncodedBatch& e, const PolicyBatch& batch,
                                                       const SdvrpState& state, int candidates) {
    const int64_t R = batch.size(), N = batch.nodes(), D = config_.embeddingDim, H = config_.heads, dk = D / H;
    const torch::Tensor rows = torch::arange(R);
    const torch::Tensor current = e.nodes.index({rows, state.current()});  // (R, D)
    const torch::Tensor context =
        torch::cat({current, (state.magazine() / batch.capacity).unsqueeze(1)}, 1);
    const torch::Tensor query = e.fixedContext + projectStepContext->forward(context);  // (R, D)
    // SDVRP dynamic node features: remaining demand shifts keys and values (Kool's node step).
    auto dynamic = projectNodeStep->forward((state.remaining() / batch.capacity.unsqueeze(1)).unsqueeze(2)).chunk(3, -1);
    const torch::Tensor gK = e.glimpseKey + dynamic[0], gV = e.glimpseValue + dynamic[1], lK = e.logitKey + dynamic[2];
    torch::Tensor mask = state.infeasible();  // (R, N)
    if (candidates > 0 && candidates < N - 1) {
        // Only the nearest feasible tasks compete (ties at the k-th distance all stay), and the depot.
        const torch::Tensor fromHere = batch.dist.index({rows, state.current()});
        torch::Tensor ranked = fromHere.masked_fill(mask, std::numeric_limits<float>::infinity());
        ranked.index_put_({Slice(), 0}, std::numeric_limits<float>::infinity());
        const torch::Tensor kth = std::get<0>(ranked.topk(candidates, -1, /*largest=*/false, /*sorted=*/true)).index({Slice(), Slice(candidates - 1, candidates)});
        torch::Tensor far = ranked > kth;
        far.index_put_({Slice(), 0}, false);
        mask = mask | far;
    }

    // One query per row: the products are a broadcast multiply and a sum, not a batched matmul
    // (one tiny GEMM per row and head, whose calls cost more than their arithmetic), on the
    // layouts the decoding cache keeps, so that both decoders sum in the same order.
    const torch::Tensor keysT = gK.view({R, N, H, dk}).permute({0, 2, 3, 1}).contiguous();  // (R, H, dk, N)
    const torch::Tensor values = gV.view({R, N, H, dk}).permute({0, 2, 1, 3}).contiguous();  // (R, H, N, dk)
    torch::Tensor compat = (query.view({R, H, dk, 1}) * keysT).sum(2).view({R, H, 1, N}) / std::sqrt(static_cast<double>(dk));
    compat = compat.masked_fill(mask.view({R, 1, 1, N}), -1e9);
    const torch::Tensor glimpse = projectOut->forward((torch::softmax(compat, -1).view({R, H, N, 1}) * values).sum(2).view({R, D}));
    torch::Tensor logits = (lK.contiguous() * glimpse.view({R, 1, D})).sum(2) / std::sqrt(static_cast<double>(D));
    logits = config_.tanhClip * torch::tanh(logits);
    if (config_.matrixBias)
        logits = logits - decoderDistanceWeight_ * batch.dist.index({rows, state.current()});
    if (config_.detourBias)
        logits = logits - kDecoderDetourGain * decoderDetourWeight_ * batch.detour.index({rows, state.current()});
    logits = logits.masked_fill(mask, -std::numeric_limits<float>::infinity());
    return torch::log_softmax(logits, -1);
}

DecodingCache AttentionModelImpl::startDecoding(const EncodedBatch& e, const PolicyBatch& batch, const torch::Tensor& remaining) {
    const int64_t R = batch.size(), N = batch.nodes(), D = config_.embeddingDim, H = config_.heads, dk = D / H;
    DecodingCache c;
    c.rows = R;
    c.nodes = N;
    c.nodeEmbeddings = e.nodes.reshape({R * N, D}).contiguous();
    c.fixedContext = e.fixedContext;
    c.nodeProjections = torch::cat({e.glimpseKey, e.glimpseValue, e.logitKey}, 2).view({R * N, 3 * D});
    // The node step of every node, as nextLogProbabilities computes it; then the layouts it
    // copies the keys (transposed) and values into.
    auto dynamic = projectNodeStep->forward((remaining / batch.capacity.unsqueeze(1)).unsqueeze(2)).chunk(3, -1);
    c.glimpseKeysT = (e.glimpseKey + dynamic[0]).view({R, N, H, dk}).permute({0, 2, 3, 1}).contiguous();
    c.glimpseValues = (e.glimpseValue + dynamic[1]).view({R, N, H, dk}).permute({0, 2, 1, 3}).contiguous();
    c.logitKeys = (e.logitKey + dynamic[2]).contiguous();
    if (config_.matrixBias) c.distanceWeight = decoderDistanceWeight_.detach();
    if (config_.detourBias) c.detourWeight = (kDecoderDetourGain * decoderDetourWeight_).detach();
    return c;
}

DecodingCache AttentionModelImpl::startStackedDecoding(const std::vector<AttentionModelImpl*>& models,
                                                       const std::vector<EncodedBatch>& encoded, const PolicyBatch& batch,
                                                       const torch::Tensor& remaining) {
    if (models.size() == 1) return models.front()->startDecoding(encoded.front(), batch, remaining);
    const int64_t M = static_cast<int64_t>(models.size()), R = batch.size();
    std::vector<DecodingCache> each;
    for (size_t m = 0; m < models.size(); ++m) {
        if (!models[m]->decodesAlike(*models.front())) throw InternalError("stacked decoding of models of different architectures");
        each.push_back(models[m]->startDecoding(encoded[m], batch, remaining));
    }
    auto cat = [&](torch::Tensor DecodingCache::*field, bool perRow = false) {
        std::vector<torch::Tensor> parts;
        for (const DecodingCache& c : each) parts.push_back(perRow ? (c.*field).expand({R}).reshape({R, 1}) : c.*field);
        return torch::cat(parts, 0).contiguous();
    };
    DecodingCache c;
    c.rows = M * R;
    c.nodes = batch.nodes();
    c.models = M;
    c.nodeEmbeddings = cat(&DecodingCache::nodeEmbeddings);
    c.fixedContext = cat(&DecodingCache::fixedContext);
    c.nodeProjections = cat(&DecodingCache::nodeProjections);
    c.glimpseKeysT = cat(&DecodingCache::glimpseKeysT);
    c.glimpseValues = cat(&DecodingCache::glimpseValues);
    c.logitKeys = cat(&DecodingCache::logitKeys);
    if (each.front().distanceWeight.defined()) c.distanceWeight = cat(&DecodingCache::distanceWeight, true);
    if (each.front().detourWeight.defined()) c.detourWeight = cat(&DecodingCache::detourWeight, true);
    std::vector<torch::Tensor> stepContext, out, nodeStep;
    for (AttentionModelImpl* model : models) {
        stepContext.push_back(model->projectStepContext->weight.detach().t());
        out.push_back(model->projectOut->weight.detach().t());
        nodeStep.push_back(model->projectNodeStep->weight.detach().view({1, -1}));
    }
    c.stepContextWeightsT = torch::stack(stepContext).contiguous();
    c.outWeightsT = torch::stack(out).contiguous();
    c.nodeStepWeights = torch::stack(nodeStep).contiguous();
    return c;
}

void AttentionModelImpl::updateNodes(DecodingCache& c, const torch::Tensor& at, const torch::Tensor& remainingOverCapacity) {
    const int64_t R = c.rows, N = c.nodes, D = config_.embeddingDim, H = config_.heads, dk = D / H;
    // A linear layer of one input multiplies and sums nothing, so this row's node step is the
    // element of the full (R, N) one, and the sum with the projections is the same sum.
    const torch::Tensor nodeStep = c.models == 1 ? projectNodeStep->forward(remainingOverCapacity.view({R, 1}))
                                                 : (remainingOverCapacity.view({c.models, R / c.models, 1}) * c.nodeStepWeights).view({R, 3 * D});
    const torch::Tensor fresh = (c.nodeProjections.index_select(0, at) + nodeStep).contiguous();
    const float* src = fresh.data_ptr<float>();
    const int64_t* flat = at.data_ptr<int64_t>();
    float* keysT = c.glimpseKeysT.data_ptr<float>();
    float* values = c.glimpseValues.data_ptr<float>();
    float* logitKeys = c.logitKeys.data_ptr<float>();
    for (int64_t r = 0; r < R; ++r) {
        const int64_t node = flat[r] - r * N;
        const float* row = src + r * 3 * D;
        for (int64_t h = 0; h < H; ++h)
            for (int64_t j = 0; j < dk; ++j) {
                keysT[((r * H + h) * dk + j) * N + node] = row[h * dk + j];
                values[((r * H + h) * N + node) * dk + j] = row[D + h * dk + j];
            }
        std::copy(row + 2 * D, row + 3 * D, logitKeys + (r * N + node) * D);
    }
}

torch::Tensor AttentionModelImpl::nextLogProbabilities(const DecodingCache& c, const DecodingStep& step) {
    // nextLogProbabilities above, operation for operation, on the cached operands (the same layouts).
    const int64_t R = c.rows, N = c.nodes, D = config_.embeddingDim, H = config_.heads, dk = D / H;
    // A stacked cache's rows take their own model's projections (one bmm over the models).
    auto project = [&](torch::nn::Linear& own, const torch::Tensor& stackedT, const torch::Tensor& x) {
        if (c.models == 1) return own->forward(x);
        return torch::bmm(x.view({c.models, R / c.models, x.size(1)}), stackedT).view({R, stackedT.size(2)});
    };
    const torch::Tensor query = c.fixedContext + project(projectStepContext, c.stepContextWeightsT, step.context);  // (R, D)
    torch::Tensor compat = (query.view({R, H, dk, 1}) * c.glimpseKeysT).sum(2).view({R, H, 1, N}) / std::sqrt(static_cast<double>(dk));
    compat.masked_fill_(step.mask.view({R, 1, 1, N}), -1e9);
    const torch::Tensor glimpse = project(projectOut, c.outWeightsT, (torch::softmax(compat, -1).view({R, H, N, 1}) * c.glimpseValues).sum(2).view({R, D}));
    torch::Tensor logits = (c.logitKeys * glimpse.view({R, 1, D})).sum(2) / std::sqrt(static_cast<double>(D));
    logits = config_.tanhClip * torch::tanh(logits);
    if (config_.matrixBias) logits = logits - c.distanceWeight * step.distRows;
    if (config_.detourBias) logits = logits - c.detourWeight * step.detourRows;
    logits.masked_fill_(step.mask, -std::numeric_limits<float>::infinity());
    return torch::log_softmax(logits, -1);
}

}  // namespace gantryplan::policy
