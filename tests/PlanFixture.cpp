#include "PlanFixture.h"

#include "environments/WorkcellMap.h"
#include "highlevel/NearestNeighbourSolver.h"
#include "lowlevel/TrajectoryStitcher.h"

namespace gantryplan::test {

ScenarioPlan planScenario(const std::string& scenario, const std::string& costs, void (*edit)(Workcell&)) {
    ScenarioPlan p;
    p.workcell = readWorkcellFile(std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "environments" / "scenarios" / scenario);
    if (edit) edit(p.workcell);
    p.map = buildOccupancyMap(p.workcell);
    p.matrix = makeCostMatrixBuilder(costs)->build(p.workcell, {});
    p.solution = NearestNeighbourSolver().solve(p.matrix.instance(p.workcell), {}).solution;
    std::vector<std::vector<StitchStop>> stops;
    for (const Tour& t : p.solution.tours) {
        stops.emplace_back();
        for (const Visit& v : t.visits) stops.back().push_back({v.task, v.passThrough ? 0 : v.nails});
    }
    p.trajectory = stitchTrajectory(p.workcell, stops, p.matrix.paths, StitchSettings{});
    return p;
}

}  // namespace gantryplan::test
