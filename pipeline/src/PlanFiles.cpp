#include "pipeline/PlanFiles.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/Error.h"
#include "highlevel/InstanceJson.h"
#include "highlevel/SolutionJson.h"
#include "lowlevel/TrajectoryExport.h"
#include "pipeline/PlanPicture.h"
#include "pipeline/PlanViewer.h"

namespace gantryplan {

namespace {
nlohmann::json pointJson(const Point3& p) { return {p.x, p.y, p.z}; }

// The trajectory files would hold duration / dt rows: refuse intervals that would make them huge.
constexpr double kMaxSamples = 5e6;
}  // namespace

void PlanFileOptions::validate() const {
    if (!(sampleSeconds > 0) || !std::isfinite(sampleSeconds)) throw InputError("sample interval must be a positive number of seconds");
}

nlohmann::json planToJson(const Plan& plan, const PlanFileOptions& options) {
    const PlanSettings& s = plan.settings;
    nlohmann::json j;
    j["schema"] = kPlanSchema;
    j["version"] = kPlanSchemaVersion;
    j["gantryplan_version"] = GANTRYPLAN_VERSION;
    j["scenario"] = {{"name", plan.workcell.name}, {"file", options.scenarioFile.string()}, {"family", plan.workcell.family}};
    j["settings"] = {{"costs", s.costs},
                     {"solver", s.solver},
                     {"model", plan.model.string()},
                     {"polish_s", s.polishSeconds},
                     {"seed", s.seed},
                     {"max_velocity_m_s", pointJson(s.stitch.limits.maxVelocity)},
                     {"max_acceleration_m_s2", pointJson(s.stitch.limits.maxAcceleration)},
                     {"approach_speed_m_s", s.stitch.approachSpeed},
                     {"approach_standoff_m", s.stitch.approachStandoff},
                     {"nail_s", s.stitch.nailSeconds},
                     {"refill_s", s.stitch.refillSeconds},
                     {"validation_step_m", s.validationStep}};
    j["instance"] = instanceToJson(plan.instance);
    j["solution"] = solutionToJson(plan.instance, plan.result);
    j["cost_matrix"] = {{"builder", plan.matrix.builder()},
                        {"from_cache", plan.matrix.fromCache},
                        {"detour_pairs", plan.matrix.detourPairs()},
                        {"straight_pairs", plan.matrix.straightPairs()}};
    const Trajectory& t = plan.trajectory;
    j["trajectory"] = {{"duration_s", t.duration()},
                       {"travel_m", t.travelLength()},
                       {"path_m", t.pathLength()},
                       {"segments", t.segments().size()},
                       {"validation",
                        {{"valid", plan.check.valid},
                         {"poses_checked", plan.check.poses},
                         {"max_velocity_ratio", plan.check.maxVelocityRatio},
                         {"max_acceleration_ratio", plan.check.maxAccelerationRatio}}}};
    const PlanStageSeconds& st = plan.seconds;
    j["stages_s"] = {{"map", st.map},         {"cost_matrix", st.costMatrix}, {"solve", st.solve},
                     {"stitch", st.stitch},   {"validate", st.validate},      {"total", st.total}};
    return j;
}

std::vector<NamedFile> renderPlanFiles(const Plan& plan, const PlanFileOptions& options) {
    options.validate();
    if (plan.trajectory.duration() / options.sampleSeconds > kMaxSamples)
        throw InputError("sample interval " + std::to_string(options.sampleSeconds) + " s would write more than " +
                         std::to_string(static_cast<long long>(kMaxSamples)) + " trajectory samples");
    const Workcell& w = plan.workcell;
    std::ostringstream distance, time;
    distance << std::fixed << std::setprecision(2) << "travel " << plan.result.cost << " m";
    time << std::fixed << std::setprecision(1) << "execution " << plan.trajectory.duration() << " s";
    const PlanPanel panel{w.name + " — " + plan.solverLabel + " on " + plan.matrix.builder() + " costs",
                          tourPaths(plan.matrix, plan.result.solution), {distance.str(), time.str()}};
    const std::string html =
        planHtml(planViewScene(w, *plan.map, plan.matrix, plan.result.solution, plan.trajectory, panel.title, panel.legend));
    return {{"plan.json", planToJson(plan, options).dump(1) + "\n"},
            {"trajectory.csv", trajectoryToCsv(plan.trajectory, options.sampleSeconds)},
            {"trajectory.json", trajectoryToJointTrajectoryJson(plan.trajectory, options.sampleSeconds, "workcell").dump(1) + "\n"},
            {"program.gcode", trajectoryToGcode(plan.trajectory, w.name + ", " + plan.solverLabel)},
            {"plan.svg", planSvg(w, {panel})},
            {"plan.html", html}};
}

void writePlanFiles(const Plan& plan, const std::filesystem::path& folder, const PlanFileOptions& options) {
    writeFileSetAtomically(folder, renderPlanFiles(plan, options), "plan.json");
}

}  // namespace gantryplan
