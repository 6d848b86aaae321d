#include "SdvrpState.h"

namespace gantryplan::policy {

SdvrpState::SdvrpState(const PolicyBatch& batch)
    : dist_(batch.dist),
      capacity_(batch.capacity),
      current_(batch.startNode.clone()),
      magazine_(batch.startMagazine.clone()),
      remaining_(batch.demand.clone()),
      cost_(torch::zeros({batch.size()})),
      delivered_(torch::zeros({batch.size()})) {}

torch::Tensor SdvrpState::infeasible() const {
    using torch::indexing::Slice;
    const torch::Tensor taskMask =
        (remaining_.index({Slice(), Slice(1)}) <= 0) | (magazine_ <= 0).unsqueeze(1);
    const torch::Tensor anyTask = (~taskMask).any(1);
    const torch::Tensor depotMask = (current_ == 0) & anyTask;
    return torch::cat({depotMask.unsqueeze(1), taskMask}, 1);
}

void SdvrpState::step(const torch::Tensor& action) {
    const auto rows = torch::arange(action.size(0));
    cost_ = cost_ + dist_.index({rows, current_, action});
    const torch::Tensor atDepot = action == 0;
    const torch::Tensor want = remaining_.gather(1, action.unsqueeze(1)).squeeze(1);
    delivered_ = torch::where(atDepot, torch::zeros_like(want), torch::minimum(want, magazine_));
    remaining_ = remaining_.scatter(1, action.unsqueeze(1), (want - delivered_).unsqueeze(1));
    magazine_ = torch::where(atDepot, capacity_, magazine_ - delivered_);
    current_ = action;
}

bool SdvrpState::allDone() const {
    return (remaining_.sum(1) <= 0).logical_and(current_ == 0).all().item<bool>();
}

}  // namespace gantryplan::policy
