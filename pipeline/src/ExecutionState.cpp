#include "gantryplan/pipeline/ExecutionState.h"

#include <algorithm>
#include <cmath>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/pipeline/Plan.h"

namespace gantryplan {

namespace {

const std::pair<TaskStatus, const char*> kStatusNames[] = {
    {TaskStatus::Pending, "pending"}, {TaskStatus::Partial, "partial"},     {TaskStatus::Done, "done"},
    {TaskStatus::Failed, "failed"},   {TaskStatus::Cancelled, "cancelled"}, {TaskStatus::Added, "added"},
};

// What a status says about the numbers, as the reader checks it: "" when they fit.
std::string statusMismatch(const TaskProgress& t) {
    const std::string d = std::to_string(t.demandNails), done = std::to_string(t.doneNails), owed = std::to_string(t.owedNails);
    switch (t.status) {
        case TaskStatus::Pending:
            return t.doneNails == 0 && t.owedNails == t.demandNails ? "" : "a pending task has 0 nails done and owes all " + d;
        case TaskStatus::Partial:
            return t.doneNails > 0 && t.owedNails > 0 && t.doneNails + t.owedNails == t.demandNails
                       ? ""
                       : "a partly done task has some of its " + d + " nails done and owes the others (done " + done + ", owed " + owed + ")";
        case TaskStatus::Done: return t.doneNails == t.demandNails && t.owedNails == 0 ? "" : "a done task has all " + d + " nails done and owes none";
        case TaskStatus::Failed: return t.owedNails == t.demandNails ? "" : "a failed task owes all its " + d + " nails again";
        case TaskStatus::Cancelled: return t.owedNails == 0 ? "" : "a cancelled task owes nothing";
        case TaskStatus::Added: return t.doneNails == 0 && t.owedNails == t.demandNails ? "" : "an added task has 0 nails done and owes all " + d;
    }
    return "";
}
}  // namespace

std::string toString(TaskStatus status) {
    for (const auto& [s, name] : kStatusNames)
        if (s == status) return name;
    return "?";
}

int ExecutionState::owedNails() const {
    int sum = 0;
    for (const TaskProgress& t : tasks) sum += t.owedNails;
    return sum;
}

void ExecutionState::fail(const std::string& field, const std::string& what) const {
    throw InputError((source.empty() ? std::string("execution state") : source) + ": field '" + field + "' " + what);
}

nlohmann::json executionStateToJson(const ExecutionState& s) {
    nlohmann::json j;
    j["schema"] = kExecutionStateSchema;
    j["version"] = kExecutionStateSchemaVersion;
    j["plan_id"] = s.planId;
    j["tool"] = {{"position_m", point3Json(s.tool.position)}, {"velocity_m_s", point3Json(s.tool.velocity)}};
    if (s.tool.planTime) j["tool"]["time_s"] = *s.tool.planTime;
    if (s.tool.planEvent) j["tool"]["event"] = *s.tool.planEvent;
    j["magazine_nails"] = s.magazineNails;
    nlohmann::json tasks = nlohmann::json::array();
    for (const TaskProgress& t : s.tasks)
        tasks.push_back({{"task", t.task},
                         {"status", toString(t.status)},
                         {"demand_nails", t.demandNails},
                         {"done_nails", t.doneNails},
                         {"owed_nails", t.owedNails},
                         {"position_m", point3Json(t.position)}});
    j["tasks"] = tasks;
    return j;
}

ExecutionState executionStateFromJson(const nlohmann::json& document, const std::string& file) {
    const JsonView root(document, file);
    root.requireSchema(kExecutionStateSchema, kExecutionStateSchemaVersion);
    ExecutionState s;
    s.source = file;
    s.planId = root.string("plan_id");
    const JsonView tool = root.at("tool");
    if (tool.has("time_s")) {
        const double t = tool.number("time_s");
        if (t < 0) tool.at("time_s").fail("must not be negative");
        s.tool.planTime = t;
    }
    if (tool.has("event")) {
        const long long e = tool.integer("event");
        if (e < 0 || e > 100000000) tool.at("event").fail("must be an event index, 0 or more");
        s.tool.planEvent = static_cast<int>(e);
    }
    if (tool.has("position_m")) s.tool.position = tool.at("position_m").point3();
    else if (!s.tool.planTime && !s.tool.planEvent) tool.fail("needs position_m, time_s or event (where the tool is)");
    if (tool.has("velocity_m_s")) {
        s.tool.velocity = tool.at("velocity_m_s").point3();
        // The plan's axis limits are checked where the state meets its plan (pipeline/Replan.h);
        // anything beyond the speed of sound is no gantry's, whatever the limits.
        for (double v : {s.tool.velocity.x, s.tool.velocity.y, s.tool.velocity.z})
            if (std::abs(v) > 340) tool.at("velocity_m_s").fail("is faster than any gantry moves (|v| > 340 m/s on an axis)");
    }
    const long long magazine = root.integer("magazine_nails");
    if (magazine < 0 || magazine > 1000000000) root.at("magazine_nails").fail("must be a number of nails, 0 or more");
    s.magazineNails = static_cast<int>(magazine);
    const JsonView tasks = root.at("tasks");
    if (tasks.size() == 0) tasks.fail("must list every task of the plan");
    // Bounded here, by this file's field, before anything is built from it.
    if (tasks.size() > static_cast<size_t>(InstanceBounds::maxTasks))
        tasks.fail("lists " + std::to_string(tasks.size()) + " tasks, at most " + std::to_string(InstanceBounds::maxTasks));
    for (size_t k = 0; k < tasks.size(); ++k) {
        const JsonView t = tasks.at(k);
        TaskProgress p;
        const long long id = t.integer("task");
        if (id != static_cast<long long>(k + 1)) t.at("task").fail("is " + std::to_string(id) + ", expected " + std::to_string(k + 1) + " (tasks by id 1..n)");
        p.task = static_cast<int>(id);
        const std::string status = t.string("status");
        auto name = std::find_if(std::begin(kStatusNames), std::end(kStatusNames), [&](const auto& e) { return status == e.second; });
        if (name == std::end(kStatusNames))
            t.at("status").fail("is '" + status + "', expected pending, partial, done, failed, cancelled or added");
        p.status = name->first;
        auto nails = [&](const char* key) {
            const long long v = t.integer(key);
            if (v < 0 || v > 1000000000) t.at(key).fail("must be a number of nails, 0 or more");
            return static_cast<int>(v);
        };
        p.demandNails = nails("demand_nails");
        p.doneNails = t.has("done_nails") ? nails("done_nails") : 0;
        p.owedNails = nails("owed_nails");
        if (p.doneNails > p.demandNails)
            t.at("done_nails").fail("is " + std::to_string(p.doneNails) + ", more than the " + std::to_string(p.demandNails) +
                                    " nails task " + std::to_string(p.task) + " needs");
        if (p.owedNails > p.demandNails)
            t.at("owed_nails").fail("is " + std::to_string(p.owedNails) + ", more than the " + std::to_string(p.demandNails) +
                                    " nails task " + std::to_string(p.task) + " needs");
        if (const std::string why = statusMismatch(p); !why.empty()) t.at("status").fail("is '" + status + "': " + why);
        if (t.has("position_m")) p.position = t.at("position_m").point3();
        else if (p.status == TaskStatus::Added) t.fail("needs position_m: an added task's nailing point");
        else p.position = Point3{std::nan(""), std::nan(""), std::nan("")};  // the plan's own
        s.tasks.push_back(p);
    }
    return s;
}

ExecutionState readExecutionStateFile(const std::filesystem::path& path) {
    return executionStateFromJson(parseJsonText(readTextFile(path), path.string()), path.string());
}

void writeExecutionStateFile(const std::filesystem::path& path, const ExecutionState& state) {
    writeFileAtomically(path, executionStateToJson(state).dump(1) + "\n");
}

ExecutionState executionStateAt(const Plan& plan, double time) {
    const double duration = plan.trajectory.duration();
    // `plan` prints durations to 0.01 s: a time up to half of that past the end is the end.
    constexpr double kPrintedRounding = 0.005;
    if (!(time >= 0) || !(time <= duration + kPrintedRounding))
        throw InputError("time " + std::to_string(time) + " s is outside the plan's 0.." + std::to_string(duration) + " s");
    time = std::min(time, duration);
    ExecutionState s = plan.origin.state;
    s.planId = plan.id;
    s.source.clear();
    const TrajectoryState at = plan.trajectory.stateAt(time);
    s.tool = ToolState{at.position, at.velocity, time, std::nullopt};
    for (const TrajectorySegment& seg : plan.trajectory.segments()) {
        if (seg.startTime + seg.duration > time + 1e-12) break;  // segments are in time order
        if (seg.kind == SegmentKind::Refill) s.magazineNails = plan.workcell.capacityNails;
        if (seg.kind != SegmentKind::Nail) continue;
        TaskProgress& t = s.tasks.at(static_cast<size_t>(plan.origin.taskIds.at(static_cast<size_t>(seg.node)) - 1));
        ++t.doneNails, --t.owedNails, --s.magazineNails;
    }
    for (TaskProgress& t : s.tasks) {
        if (t.status == TaskStatus::Cancelled) continue;
        t.status = t.owedNails == 0 ? TaskStatus::Done : t.doneNails == 0 ? TaskStatus::Pending : TaskStatus::Partial;
    }
    return s;
}

std::vector<double> planEventTimes(const Plan& plan) {
    std::vector<double> times;
    for (const TrajectorySegment& seg : plan.trajectory.segments())
        if (seg.kind == SegmentKind::Nail || seg.kind == SegmentKind::Refill) times.push_back(seg.startTime);
    return times;
}

ExecutionState executionStateAtEvent(const Plan& plan, int event) {
    const std::vector<double> times = planEventTimes(plan);
    if (event < 0 || event >= static_cast<int>(times.size()))
        throw InputError("event " + std::to_string(event) + " is not one of the plan's events 0.." + std::to_string(times.size() - 1));
    ExecutionState s = executionStateAt(plan, times[static_cast<size_t>(event)]);
    s.tool.planEvent = event;
    return s;
}

}  // namespace gantryplan
