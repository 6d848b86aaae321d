#pragma once
// Where a plan stands while it runs (docs/replanning.md): where the tool is, the nails left in its
// magazine, and for every task of the job the nails set and still owed. File schema
// "gantryplan.execution_state" v1 (docs/formats.md). Task ids are those of the job: the first
// plan's tasks 1..n, then the tasks added while it ran (n+1, ...), whatever plan continues it.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/core/Point3.h"

namespace gantryplan {

struct Plan;

inline constexpr const char* kExecutionStateSchema = "gantryplan.execution_state";
inline constexpr int kExecutionStateSchemaVersion = 1;

enum class TaskStatus {
    Pending,    // nothing set yet: owed = demand
    Partial,    // some set: owed = demand - done
    Done,       // all set: owed = 0
    Failed,     // what was set does not count (a bad connection): all of it owed again
    Cancelled,  // not to be done (any more): owed = 0
    Added,      // a connection added while the plan ran: owed = demand, with its position
};
std::string toString(TaskStatus status);

struct TaskProgress {
    int task = 0;  // job task id
    TaskStatus status = TaskStatus::Pending;
    int demandNails = 0;
    int doneNails = 0;  // set and counting
    int owedNails = 0;  // still to set
    Point3 position;    // the nailing point
};

struct ToolState {
    Point3 position, velocity;
    std::optional<double> planTime;  // the time on the plan's trajectory the state was taken at
    std::optional<int> planEvent;    // or the plan's event (trajectory.json's events[k]): its start
};

struct ExecutionState {
    std::string planId;  // the plan this state is of (plan.json's plan_id)
    ToolState tool;
    int magazineNails = 0;
    std::vector<TaskProgress> tasks;  // every task of the job, by id: tasks[k].task == k + 1
    std::string source;               // the file it was read from, named in errors ("" = made in memory)

    const TaskProgress& task(int id) const { return tasks.at(static_cast<size_t>(id - 1)); }
    int owedNails() const;  // over every task
    // InputError "SOURCE: field 'PATH' WHAT": how every check of a state names what it refuses.
    [[noreturn]] void fail(const std::string& field, const std::string& what) const;
};

nlohmann::json executionStateToJson(const ExecutionState& state);
// The reader checks the document on its own (types, ranges, every status against its numbers);
// how it fits a plan is checked where it is used (replanFromState). `file` names the source.
ExecutionState executionStateFromJson(const nlohmann::json& document, const std::string& file);
ExecutionState readExecutionStateFile(const std::filesystem::path& path);
void writeExecutionStateFile(const std::filesystem::path& path, const ExecutionState& state);

// The state of `plan` at `time` (0..its duration, InputError otherwise) had everything gone as
// planned: a nail counts once its shot's dwell has ended, a refill once its dwell has ended.
ExecutionState executionStateAt(const Plan& plan, double time);
// At the start of the plan's event `event` (its nail shots and refills in time order).
ExecutionState executionStateAtEvent(const Plan& plan, int event);
// The times of the plan's events (nail shots and refills, in order).
std::vector<double> planEventTimes(const Plan& plan);

}  // namespace gantryplan
