#pragma once
// A whole plan of a shipped scenario made in-process, for the tests of what `plan` writes from one
// (the viewer page): nearest-neighbour sequences;
// the pipeline's own tests cover RRT* and the solvers.
#include <string>

#include "gantryplan/pipeline/Plan.h"

namespace gantryplan::test {

// `scenario`: a shipped scenario's file name; `costs`: a builder ("rrtstar" for a real map). `edit` may change
// the workcell before anything is built from it.
Plan planScenario(const std::string& scenario, const std::string& costs, void (*edit)(Workcell&) = nullptr);

// Plan settings on the exact oracle's path costs, without a cache: fast and deterministic.
inline PlanSettings oraclePlanSettings(const std::string& solver) {
    PlanSettings s;
    s.costs = "oracle";
    s.cache = "";
    s.solver = solver;
    return s;
}

}  // namespace gantryplan::test
