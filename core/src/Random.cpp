#include "gantryplan/core/Random.h"

#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

std::uint64_t splitMix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

Rng::Rng(std::uint64_t seed) : Rng(seed, 0) {}

Rng::Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t mix = seed ^ (0xD1B54A32D192ED03ULL * (stream + 1));
    for (auto& word : state_) word = splitMix64(mix);
}

static inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

std::uint64_t Rng::nextU64() {  // xoshiro256**
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
}

double Rng::uniform01() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }

double Rng::uniformReal(double low, double high) { return low + (high - low) * uniform01(); }

int Rng::uniformInt(int low, int high) {
    if (high < low) throw InternalError("Rng::uniformInt: empty range");
    const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(high) - low) + 1;
    const std::uint64_t limit = max() - (max() % span);  // reject the biased tail
    std::uint64_t draw;
    do draw = nextU64();
    while (draw >= limit);
    return static_cast<int>(low + static_cast<std::int64_t>(draw % span));
}

bool Rng::bernoulli(double probability) { return uniform01() < probability; }

}  // namespace gantryplan
