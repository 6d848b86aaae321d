// Plans a workcell with gantryplan from C++: plan_workcell [WORKCELL.json [OUT_FOLDER]]
// (default: the shipped beams scenario; writes plan.json, trajectories, G-code and SVG).
#include <iostream>

#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/PlanFiles.h"

int main(int argc, char** argv) {
    using namespace gantryplan;
    try {
        const std::filesystem::path file = argc > 1 ? argv[1] : defaultScenarioFile();
        const Workcell workcell = readWorkcellFile(file);
        PlanSettings settings;            // RRT* path costs, auto, the shortest cycle, a 5 mm clearance, no cache
        settings.polishSeconds = 0.5;     // then half a second of local search
        const Plan plan = planWorkcell(workcell, settings);
        PlanFileOptions files;
        files.scenarioFile = file;
        writePlanFiles(plan, argc > 2 ? argv[2] : "consumer-out", files);
        const CostWording cost = costWording(plan);  // seconds of moves by default, metres for the paper's model
        std::cout << workcell.name << ": " << plan.result.solution.tours.size() << " tours, " << cost.noun << " "
                  << plan.result.cost << " " << cost.unit << ", execution " << plan.trajectory.duration() << " s, re-validated "
                  << (plan.check.valid ? "collision-free" : "with a collision") << "\n"
                  << formatSolution(plan.result.solution);
        return plan.check.valid ? 0 : 1;
    } catch (const Error& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
