#pragma once
// The SDVRP MDP state for a batch of rollouts, separate from the network (as in Kool et al.):
// current node, magazine, remaining demand, travelled cost. Actions are node indices; going to a
// task delivers min(remaining demand, magazine), going to the depot refills. Each row begins at its
// batch's start node with its start magazine (the depot and Q, or a continued plan's start).
#include <torch/torch.h>

#include "PolicyBatch.h"

namespace gantryplan::policy {

class SdvrpState {
public:
    explicit SdvrpState(const PolicyBatch& batch);

    // True where an action is infeasible: tasks with no remaining demand, every task when the
    // magazine is empty, and the depot right after the depot while some task is still feasible.
    torch::Tensor infeasible() const;
    void step(const torch::Tensor& action);  // (R) long
    bool allDone() const;                     // every demand served and every rollout at the depot

    const torch::Tensor& current() const { return current_; }
    const torch::Tensor& magazine() const { return magazine_; }
    const torch::Tensor& remaining() const { return remaining_; }
    const torch::Tensor& cost() const { return cost_; }  // in scaled units
    const torch::Tensor& lastDelivered() const { return delivered_; }

private:
    torch::Tensor dist_, capacity_;
    torch::Tensor current_, magazine_, remaining_, cost_, delivered_;
};

}  // namespace gantryplan::policy
