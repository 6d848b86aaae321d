#pragma once
// The instance distributions the policy is trained on (docs/policy.md), as the trainer's
// generator: (batch seed, count) -> instances, deterministic by seed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "environments/FloorFrameGenerator.h"
#include "environments/WorkcellGenerator.h"
#include "highlevel/Instance.h"

namespace gantryplan {

using InstanceStream = std::function<std::vector<Instance>(std::uint64_t seed, int count)>;

// "paper": the §4.1 rules as given; "broad": Q uniform in 50..150 and standard demands 2..20 nails,
// drawn per instance or per task at random (the paper's §5.1 idea); "cluttered": exact-oracle
// path-cost matrices of random workcells around the paper's frames, the families drawn uniformly
// from `families` (repeats weigh more). InputError for another name or an empty family list.
InstanceStream trainingDistribution(const std::string& name, const FloorFrameRules& paper,
                                    const std::vector<WorkcellFamily>& families);
std::vector<std::string> trainingDistributionNames();

}  // namespace gantryplan
