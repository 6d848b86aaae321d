#pragma once
// Seeded disruptions of an element's plan (docs/lines.md "Continuing a plan"): each stops the plan
// at a random time of a random phase, fails a shot nail or cancels a line not begun (or both), and
// continues it (continueElementPlan); the shots before and after are recounted from the
// trajectories against the nails owed. Independent disruptions of the same plan, not a chain.
#include <cstdint>
#include <string>
#include <vector>

#include "gantryplan/pipeline/ElementPlan.h"

namespace gantryplan {

struct ElementSimulationReport {
    int disruptions = 0;
    int refused = 0;  // nothing left to nail at that time (taken back)
    long long nailsOwed = 0, nailsSet = 0, nailsLost = 0, nailsDoubled = 0;
    int invalidContinuations = 0;            // failed re-validation
    double meanSeconds = 0, maxSeconds = 0;  // a continuation's planning time
    std::vector<std::string> problems;
    bool passed() const { return problems.empty() && nailsLost == 0 && nailsDoubled == 0 && invalidContinuations == 0; }
};

ElementSimulationReport simulateElement(const ElementPlan& plan, std::uint64_t seed, int disruptions);

}  // namespace gantryplan
