#pragma once
// Deterministic pseudo-random numbers that give the same sequence on every platform and standard
// library: std::uniform_*_distribution are implementation-defined, so the project never uses them.
#include <cstdint>

namespace gantryplan {

class Rng {
public:
    explicit Rng(std::uint64_t seed);
    // An independent stream for (seed, stream): lets instance k of a seeded batch be generated alone.
    Rng(std::uint64_t seed, std::uint64_t stream);

    std::uint64_t nextU64();
    double uniform01();                           // [0, 1)
    double uniformReal(double low, double high);  // [low, high)
    int uniformInt(int low, int high);            // inclusive both ends, unbiased
    bool bernoulli(double probability);

    using result_type = std::uint64_t;
    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~result_type{0}; }
    result_type operator()() { return nextU64(); }

private:
    std::uint64_t state_[4];
};

std::uint64_t splitMix64(std::uint64_t& state);

}  // namespace gantryplan
