#pragma once
// A plan's output files (docs/formats.md): plan.json (schema "gantryplan.plan" v1), the sampled
// trajectory as CSV and as ROS-style JSON, G-code, the plan-view SVG and the 3D viewer page. Rendered in memory, then
// written as one set: a reader never sees a folder that mixes two plans.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/AtomicFile.h"
#include "pipeline/Plan.h"

namespace gantryplan {

inline constexpr const char* kPlanSchema = "gantryplan.plan";
inline constexpr int kPlanSchemaVersion = 1;

struct PlanFileOptions {
    double sampleSeconds = 0.05;       // sample interval of trajectory.csv / trajectory.json
    std::filesystem::path scenarioFile;  // recorded in plan.json (empty when the workcell came from memory)
    void validate() const;             // InputError naming the option
};

nlohmann::json planToJson(const Plan& plan, const PlanFileOptions& options);
// plan.json, trajectory.csv, trajectory.json, program.gcode, plan.svg, plan.html, in that order.
std::vector<NamedFile> renderPlanFiles(const Plan& plan, const PlanFileOptions& options);
// Writes them under `folder` (see writeFileSetAtomically; plan.json is the set's last file).
void writePlanFiles(const Plan& plan, const std::filesystem::path& folder, const PlanFileOptions& options);

}  // namespace gantryplan
