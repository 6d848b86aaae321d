#pragma once
// One random stream per rollout, keyed by the rollout's index in the global batch: a rollout draws
// the same numbers whichever rank computes it and wherever it sits in that rank's batch, which
// torch's single generator (one draw per row in batch order) cannot give.
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "gantryplan/core/Random.h"

namespace gantryplan::policy {

class RolloutRandomStreams {
public:
    // Streams for the global rollouts firstRollout .. firstRollout + count - 1 of batch seed `seed`.
    RolloutRandomStreams(std::uint64_t seed, std::int64_t firstRollout, std::int64_t count);
    // Streams for `blocks` consecutive blocks of `perBlock` rollouts, every block numbered from 0:
    // each instance of a decoding batch draws the same numbers alone or beside any others.
    static RolloutRandomStreams perBlock(std::uint64_t seed, std::int64_t blocks, std::int64_t perBlock);
    // (count) float64 in [0, 1): the next number of every stream.
    torch::Tensor nextUniforms();

private:
    RolloutRandomStreams() = default;
    std::vector<Rng> streams_;
};

}  // namespace gantryplan::policy
