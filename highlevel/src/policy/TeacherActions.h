#pragma once
// A teacher's solution as the actions the policy's environment takes (SdvrpState): the node of
// each step, a visit delivering all it can (min(owed, magazine)), no refill right after a refill
// while work remains. Imitation trains the policy to reproduce them (docs/policy.md "Imitation").
#include <cstdint>
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan::policy {

// The teacher's visits in its order, replayed under the environment's rules: a visit to a task
// the environment has already served is dropped, a refill is inserted where the magazine runs
// dry, nails a replay leaves owed are delivered nearest first, and the last step returns to the
// storage. Instances from a start state are refused (InputError): training frames begin at the storage.
// `reversed`: every tour's visits in the opposite order (the same tours, driven the other way),
// but for a tour with a split visit, which is always driven so that its splits come last.
std::vector<int64_t> teacherActions(const Instance& instance, const Solution& teacher, bool reversed = false);

}  // namespace gantryplan::policy
