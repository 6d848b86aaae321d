#include "Rollout.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan::policy {

EncodedBatch repeatEach(const EncodedBatch& e, int times) {
    if (times == 1) return e;
    auto rep = [times](const torch::Tensor& t) { return t.repeat_interleave(times, 0); };
    return EncodedBatch{rep(e.nodes), rep(e.fixedContext), rep(e.glimpseKey), rep(e.glimpseValue), rep(e.logitKey)};
}

namespace {
// Row-wise inverse of the cumulative distribution at u (R) in [0, 1): the first action whose
// cumulative mass exceeds u times the row's mass. Each row reads only its own probabilities and
// draw. Rounding can put u * mass at the very top: then the last action with mass is taken.
torch::Tensor invertCumulative(const torch::Tensor& probs, const torch::Tensor& u) {
    const torch::Tensor cumulative = probs.to(torch::kDouble).cumsum(-1);
    const torch::Tensor threshold = u.unsqueeze(1) * cumulative.select(1, -1).unsqueeze(1);
    const torch::Tensor chosen = (cumulative <= threshold).sum(1);
    const int64_t N = probs.size(1);
    const torch::Tensor lastWithMass = (N - 1) - (probs > 0).flip(1).to(torch::kLong).argmax(1);
    return torch::minimum(chosen, lastWithMass);
}

torch::Tensor sampleTopP(const torch::Tensor& logProb, double topP, RolloutRandomStreams* streams) {
    torch::Tensor probs = logProb.exp();
    if (topP < 1.0) {
        auto sorted = probs.sort(-1, /*descending=*/true);
        const torch::Tensor values = std::get<0>(sorted), indices = std::get<1>(sorted);
        // Keep the smallest prefix whose mass reaches topP (always at least the top action).
        const torch::Tensor drop = (values.cumsum(-1) - values) >= topP;
        const torch::Tensor kept = values.masked_fill(drop, 0.0);
        probs = torch::zeros_like(probs).scatter(1, indices, kept);
    }
    if (streams) return invertCumulative(probs, streams->nextUniforms());
    return probs.multinomial(1).squeeze(1);
}

// Every step delivers at least one nail or refills, and refills never follow refills while
// work remains: this bounds the episode length.
int maxRolloutSteps(const PolicyBatch& batch) {
    const double totalDemand = batch.demand.sum(1).max().item<double>();
    const double minCapacity = batch.capacity.min().item<double>();
    return static_cast<int>(2 * (totalDemand + totalDemand / minCapacity) + 2 * batch.nodes() + 4);
}
}  // namespace

Rollout rollout(AttentionModel& model, const EncodedBatch& encoded, const PolicyBatch& batch, const RolloutOptions& options) {
    SdvrpState state(batch);
    Rollout out;
    torch::Tensor logProb = torch::zeros({batch.size()});
    const int maxSteps = maxRolloutSteps(batch);
    const int candidates = options.candidates >= 0 ? options.candidates : model->config().candidates;
    for (int step = 0; !state.allDone(); ++step) {
        if (step > maxSteps) throw InternalError("policy rollout did not terminate");
        torch::Tensor action;
        if (step == 0 && options.forcedFirst.defined()) {
            action = options.forcedFirst;
        } else if (options.teacher) {
            const torch::Tensor lp = model->nextLogProbabilities(encoded, batch, state, candidates);
            action = static_cast<size_t>(step) < options.teacher->size() ? (*options.teacher)[static_cast<size_t>(step)]
                                                                         : torch::zeros({batch.size()}, torch::kLong);
            const torch::Tensor chosen = lp.gather(1, action.unsqueeze(1)).squeeze(1);
            // An action the environment forbids (a teacher replayed wrongly) would make the loss infinite.
            if (!torch::isfinite(chosen).all().item<bool>())
                throw InternalError("imitation: step " + std::to_string(step) + " takes an action the environment forbids");
            logProb = logProb + chosen;
            out.stepLogProb.push_back(chosen);
        } else {
            const torch::Tensor lp = model->nextLogProbabilities(encoded, batch, state, candidates);
            action = options.choice == Choice::Greedy ? lp.argmax(1) : sampleTopP(lp.detach(), options.topP, options.streams);
            logProb = logProb + lp.gather(1, action.unsqueeze(1)).squeeze(1);
        }
        state.step(action);
        out.actions.push_back(action);
        out.delivered.push_back(state.lastDelivered());
    }
    out.cost = state.cost();
    out.logProb = logProb;
    return out;
}

Rollout inferenceRollout(AttentionModel& model, const EncodedBatch& encoded, const PolicyBatch& batch,
                         const RolloutOptions& options) {
    return stackedInferenceRollout({model.get()}, {encoded}, batch, options);
}

Rollout stackedInferenceRollout(const std::vector<AttentionModelImpl*>& models, const std::vector<EncodedBatch>& encoded,
                                const PolicyBatch& untiled, const RolloutOptions& options) {
    torch::NoGradGuard noGrad;
    const int M = static_cast<int>(models.size());
    if (M < 1 || encoded.size() != models.size() || (M > 1 && options.streams))
        throw InternalError("stacked rollout: one encoding per model, and no random streams for several models");
    AttentionModelImpl& model = *models.front();  // any of them steps the stacked cache
    const PolicyBatch batch = untiled.tile(M);
    const int64_t R = batch.size(), N = batch.nodes(), D = model.config().embeddingDim;
    const int maxSteps = maxRolloutSteps(batch);
    const int candidates = options.candidates >= 0 ? options.candidates : model.config().candidates;
    const bool detour = model.config().detourBias;
    // SdvrpState's tensors, read and written here element by element: its transition and mask are
    // exact (integer nail counts, one float sum per step for the cost), and a dozen tensor
    // operations per step on R rows cost more than the loops.
    const torch::Tensor dist = batch.dist.contiguous(), detourMatrix = batch.detour.contiguous();
    const torch::Tensor capacityT = batch.capacity.contiguous();
    torch::Tensor remainingT = batch.demand.clone().contiguous(), magazineT = batch.startMagazine.clone().contiguous();
    torch::Tensor currentT = batch.startNode.clone().contiguous(), costT = torch::zeros({R}), logProbT = torch::zeros({R});
    const float* distance = dist.data_ptr<float>();
    const float* detours = detourMatrix.data_ptr<float>();
    const float* capacity = capacityT.data_ptr<float>();
    float* remaining = remainingT.data_ptr<float>();
    float* magazine = magazineT.data_ptr<float>();
    int64_t* current = currentT.data_ptr<int64_t>();
    float* cost = costT.data_ptr<float>();
    float* logProb = logProbT.data_ptr<float>();
    // Nodes still owed nails, per row (SdvrpState::allDone sums the row; the counts are >= 0).
    std::vector<int64_t> owed(static_cast<size_t>(R), 0);
    for (int64_t r = 0; r < R; ++r)
        for (int64_t j = 0; j < N; ++j) owed[static_cast<size_t>(r)] += remaining[r * N + j] > 0;

    DecodingCache cache = AttentionModelImpl::startStackedDecoding(models, encoded, untiled, untiled.demand);
    DecodingStep in;
    in.context = torch::empty({R, D + 1});
    in.mask = torch::empty({R, N}, torch::kBool);
    in.distRows = torch::empty({R, N});
    if (detour) in.detourRows = torch::empty({R, N});
    const float* nodeEmbeddings = cache.nodeEmbeddings.data_ptr<float>();
    torch::Tensor at = torch::empty({R}, torch::kLong), remainingOverCapacity = torch::empty({R});
    std::vector<float> ranked(static_cast<size_t>(N)), sorted(static_cast<size_t>(N));

    Rollout out;
    for (int step = 0;; ++step) {
        bool done = true;
        for (int64_t r = 0; r < R && done; ++r) done = owed[static_cast<size_t>(r)] == 0 && current[r] == 0;
        if (done) break;
        if (step > maxSteps) throw InternalError("policy rollout did not terminate");
        torch::Tensor action;
        if (step == 0 && options.forcedFirst.defined()) {
            action = M == 1 ? options.forcedFirst : options.forcedFirst.repeat({M});
        } else {
            bool* mask = in.mask.data_ptr<bool>();
            float* context = in.context.data_ptr<float>();
            float* distRows = in.distRows.data_ptr<float>();
            float* detourRows = detour ? in.detourRows.data_ptr<float>() : nullptr;
            for (int64_t r = 0; r < R; ++r) {
                const int64_t here = current[r];
                // SdvrpState::infeasible.
                bool* m = mask + r * N;
                const bool empty = magazine[r] <= 0;
                bool anyTask = false;
                for (int64_t j = 1; j < N; ++j) {
                    m[j] = remaining[r * N + j] <= 0 || empty;
                    anyTask = anyTask || !m[j];
                }
                m[0] = here == 0 && anyTask;
                const float* fromHere = distance + (r * N + here) * N;
                std::memcpy(distRows + r * N, fromHere, sizeof(float) * static_cast<size_t>(N));
                if (detour) std::memcpy(detourRows + r * N, detours + (r * N + here) * N, sizeof(float) * static_cast<size_t>(N));
                if (candidates > 0 && candidates < N - 1) {
                    // As nextLogProbabilities: tasks farther than the k-th nearest feasible one are out.
                    for (int64_t j = 0; j < N; ++j) ranked[static_cast<size_t>(j)] = m[j] || j == 0 ? std::numeric_limits<float>::infinity() : fromHere[j];
                    sorted = ranked;
                    std::nth_element(sorted.begin(), sorted.begin() + (candidates - 1), sorted.end());
                    const float kth = sorted[static_cast<size_t>(candidates - 1)];
                    for (int64_t j = 1; j < N; ++j) m[j] = m[j] || ranked[static_cast<size_t>(j)] > kth;
                }
                std::memcpy(context + r * (D + 1), nodeEmbeddings + (r * N + here) * D, sizeof(float) * static_cast<size_t>(D));
                context[r * (D + 1) + D] = magazine[r] / capacity[r];
            }
            const torch::Tensor lp = model.nextLogProbabilities(cache, in);
            action = options.choice == Choice::Greedy ? lp.argmax(1) : sampleTopP(lp, options.topP, options.streams);
            action = action.contiguous();
            const float* chosenLp = lp.data_ptr<float>();
            const int64_t* a = action.data_ptr<int64_t>();
            for (int64_t r = 0; r < R; ++r) logProb[r] = logProb[r] + chosenLp[r * N + a[r]];
        }
        action = action.contiguous();
        // SdvrpState::step.
        torch::Tensor deliveredT = torch::empty({R});
        float* delivered = deliveredT.data_ptr<float>();
        const int64_t* a = action.data_ptr<int64_t>();
        int64_t* flat = at.data_ptr<int64_t>();
        float* ratio = remainingOverCapacity.data_ptr<float>();
        for (int64_t r = 0; r < R; ++r) {
            const int64_t to = a[r];
            cost[r] = cost[r] + distance[(r * N + current[r]) * N + to];
            float& left = remaining[r * N + to];
            const float want = left;
            delivered[r] = to == 0 ? 0.0f : std::min(want, magazine[r]);
            left = want - delivered[r];
            owed[static_cast<size_t>(r)] -= want > 0 && left <= 0;
            magazine[r] = to == 0 ? capacity[r] : magazine[r] - delivered[r];
            current[r] = to;
            flat[r] = r * N + to;
            ratio[r] = left / capacity[r];
        }
        // The visited node's remaining demand changed: its node step too.
        model.updateNodes(cache, at, remainingOverCapacity);
        out.actions.push_back(action);
        out.delivered.push_back(deliveredT);
    }
    out.cost = costT;
    out.logProb = logProbT;
    return out;
}

Solution decodeSolution(const Rollout& r, int row) {
    Solution sol;
    Tour tour;
    for (size_t s = 0; s < r.actions.size(); ++s) {
        const int node = static_cast<int>(r.actions[s].accessor<int64_t, 1>()[row]);
        if (node == 0) {
            if (!tour.visits.empty()) sol.tours.push_back(std::move(tour));
            tour = Tour{};
            continue;
        }
        tour.visits.push_back(Visit::delivery(node, static_cast<int>(std::lround(r.delivered[s].accessor<float, 1>()[row]))));
    }
    if (!tour.visits.empty()) sol.tours.push_back(std::move(tour));
    return sol;
}

}  // namespace gantryplan::policy
