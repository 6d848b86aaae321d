#pragma once
// Generated frames of about a task count, for tests of the decoding and the cuts.
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"

namespace gantryplan::test {

// Frame `index` of batch `seed` of `kind`, sized for about `tasks` tasks (sizeForTaskCount).
inline Instance frameOfAbout(FrameKind kind, int tasks, std::uint64_t seed, int index) {
    FrameRules base;
    base.kind = kind;
    return FrameGenerator(sizeForTaskCount(base, tasks).rules).instance(seed, index);
}

}  // namespace gantryplan::test
