#include "RolloutRandomStreams.h"

namespace gantryplan::policy {

RolloutRandomStreams::RolloutRandomStreams(std::uint64_t seed, std::int64_t firstRollout, std::int64_t count) {
    streams_.reserve(static_cast<size_t>(count));
    for (std::int64_t i = 0; i < count; ++i) streams_.emplace_back(seed, static_cast<std::uint64_t>(firstRollout + i));
}

RolloutRandomStreams RolloutRandomStreams::perBlock(std::uint64_t seed, std::int64_t blocks, std::int64_t perBlock) {
    RolloutRandomStreams out;
    out.streams_.reserve(static_cast<size_t>(blocks * perBlock));
    for (std::int64_t b = 0; b < blocks; ++b)
        for (std::int64_t i = 0; i < perBlock; ++i) out.streams_.emplace_back(seed, static_cast<std::uint64_t>(i));
    return out;
}

torch::Tensor RolloutRandomStreams::nextUniforms() {
    torch::Tensor u = torch::empty({static_cast<int64_t>(streams_.size())}, torch::kDouble);
    double* out = u.data_ptr<double>();
    for (Rng& stream : streams_) *out++ = stream.uniform01();
    return u;
}

}  // namespace gantryplan::policy
