#include "gantryplan/core/Fingerprint.h"

#include <cstdio>

namespace gantryplan {

std::string fingerprintHex(std::uint64_t h) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return hex;
}

}  // namespace gantryplan
