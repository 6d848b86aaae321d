#include "PlanFixture.h"

#include "gantryplan/pipeline/DataPaths.h"

namespace gantryplan::test {

Plan planScenario(const std::string& scenario, const std::string& costs, void (*edit)(Workcell&)) {
    Workcell workcell = readWorkcellFile(shippedScenario(scenario));
    if (edit) edit(workcell);
    PlanSettings settings;
    settings.costs = costs;
    settings.cache = "";
    settings.solver = "nn";
    return planWorkcell(workcell, settings);
}

}  // namespace gantryplan::test
