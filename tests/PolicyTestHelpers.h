#pragma once
// Shared by the policy test files: a model small enough to train in a test, and a training
// instance stream that can be asked for any slice (as the trainer's ranks ask).
#include <cstdint>
#include <vector>

#include "TestHelpers.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan::test {

inline PolicyConfig tinyPolicyConfig() {
    PolicyConfig c;
    c.embeddingDim = 16;
    c.heads = 2;
    c.encoderLayers = 1;
    c.feedForwardDim = 32;
    return c;
}

inline std::vector<Instance> randomBatch(std::uint64_t seed, int count, int tasks, int capacity, int maxDemand) {
    Rng rng(seed);
    std::vector<Instance> out;
    for (int i = 0; i < count; ++i) out.push_back(randomInstance(rng, tasks, capacity, maxDemand));
    return out;
}

// Instances first .. first + count - 1 of randomBatch's sequence for `seed` (the earlier ones are
// drawn and dropped: cheap at test sizes).
inline std::vector<Instance> randomBatchSlice(std::uint64_t seed, int first, int count, int tasks, int capacity,
                                              int maxDemand) {
    std::vector<Instance> all = randomBatch(seed, first + count, tasks, capacity, maxDemand);
    return std::vector<Instance>(all.begin() + first, all.end());
}

}  // namespace gantryplan::test
