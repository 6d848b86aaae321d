#pragma once
// The one fingerprint of the project's files and plans: FNV-1a 64 over bytes, chained, shown as 16
// hex digits. Not a cryptographic hash: it names what a cache entry, a plan or a mesh is, so that a
// changed one is never taken for the old.
#include <cstdint>
#include <string>

namespace gantryplan {

inline constexpr std::uint64_t kFingerprintSeed = 1469598103934665603ULL;

inline std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = kFingerprintSeed) {
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
    return h;
}

std::string fingerprintHex(std::uint64_t h);  // 16 lower-case hex digits

}  // namespace gantryplan
