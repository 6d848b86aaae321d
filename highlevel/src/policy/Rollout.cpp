#include "Rollout.h"

#include <stdexcept>
#include "core/Error.h"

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
}  // namespace

Rollout rollout(AttentionModel& model, const EncodedBatch& encoded, const PolicyBatch& batch, const RolloutOptions& options) {
    SdvrpState state(batch);
    Rollout out;
    torch::Tensor logProb = torch::zeros({batch.size()});
    const double totalDemand = batch.demand.sum(1).max().item<double>();
    const double minCapacity = batch.capacity.min().item<double>();
    // Every step delivers at least one nail or refills, and refills never follow refills while
    // work remains: this bounds the episode length.
    const int maxSteps = static_cast<int>(2 * (totalDemand + totalDemand / minCapacity) + 2 * batch.nodes() + 4);
    const int candidates = options.candidates >= 0 ? options.candidates : model->config().candidates;
    for (int step = 0; !state.allDone(); ++step) {
        if (step > maxSteps) throw InternalError("policy rollout did not terminate");
        torch::Tensor action;
        if (step == 0 && options.forcedFirst.defined()) {
            action = options.forcedFirst;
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

Solution decodeSolution(const Rollout& r, int row) {
    Solution sol;
    Tour tour;
    for (size_t s = 0; s < r.actions.size(); ++s) {
        const int node = static_cast<int>(r.actions[s][row].item<int64_t>());
        if (node == 0) {
            if (!tour.visits.empty()) sol.tours.push_back(std::move(tour));
            tour = Tour{};
            continue;
        }
        tour.visits.push_back(Visit::delivery(node, static_cast<int>(std::lround(r.delivered[s][row].item<float>()))));
    }
    if (!tour.visits.empty()) sol.tours.push_back(std::move(tour));
    return sol;
}

}  // namespace gantryplan::policy
