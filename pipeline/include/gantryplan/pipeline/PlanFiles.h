#pragma once
// A plan's output files (docs/formats.md): plan.json (schema "gantryplan.plan" v1), the sampled
// trajectory as CSV and as ROS-style JSON, G-code, the plan-view SVG and the 3D viewer page. Rendered in memory, then
// written as one set: a reader never sees a folder that mixes two plans.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/pipeline/Plan.h"

namespace gantryplan {

inline constexpr const char* kPlanSchema = "gantryplan.plan";
inline constexpr int kPlanSchemaVersion = 2;
// The plan's workcell, written beside plan.json (a continued plan's: with what changed).
inline constexpr const char* kPlanWorkcellFile = "workcell.json";

struct PlanFileOptions {
    double sampleSeconds = 0.05;         // sample interval of trajectory.csv / trajectory.json
    std::filesystem::path scenarioFile;  // recorded in plan.json (empty when the workcell came from memory)
    void validate() const;               // InputError naming the option
};

nlohmann::json planToJson(const Plan& plan, const PlanFileOptions& options);
// plan.json, workcell.json, trajectory.csv, trajectory.json, program.gcode, plan.svg, plan.html, in
// that order.
std::vector<NamedFile> renderPlanFiles(const Plan& plan, const PlanFileOptions& options);
// Writes them under `folder` (see writeFileSetAtomically; plan.json is the set's last file).
void writePlanFiles(const Plan& plan, const std::filesystem::path& folder, const PlanFileOptions& options);

// A plan read back from its plan.json (and the workcell.json beside it), to continue it or to
// take its state: the matrix from its paths (PathCostMatrix::finish checks them), the trajectory
// stitched again from the sequence and compared with the one recorded. InputError naming the
// file and field when it is not a plan of this version or does not hold together.
Plan readPlanFile(const std::filesystem::path& planJson);

}  // namespace gantryplan
