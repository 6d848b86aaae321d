#pragma once
// Continuing a plan while it runs (docs/replanning.md): from an execution state (where the tool
// is, the magazine, every task's nails done and owed) and what changed in the world, the
// continuation — a plan of what is still owed whose first tour starts where the tool comes to
// rest with the magazine it has. The path costs are updated, not rebuilt (IncrementalCosts.h);
// the sequence is solved from the state (every solver takes a start state); the trajectory
// begins with the tool's own motion brought to rest and is re-validated like every plan.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/pipeline/Plan.h"

namespace gantryplan {

// What changed in the world since the plan was made. Tasks change through the state.
struct WorldChange {
    // Obstacles and map of this workcell replace the plan's (its storage, workspace, travel
    // height, tool, capacity and resolution must be the plan's; its tasks are not read).
    std::optional<Workcell> workcell;
    std::vector<BoxObstacle> addBoxes;
    std::vector<CylinderObstacle> addCylinders;
    std::optional<std::filesystem::path> map;  // replaces the plan's OctoMap file
    std::string workcellSource;                // the file `workcell` came from, named in errors
};

struct ReplanSettings {
    std::string solver = "auto";
    // Solver budget, s; 0 = 0.15 s up to 20 tasks owed nails, 0.6 s beyond; < 0 = none (iteration
    // budgets only, which makes the local search deterministic).
    double timeLimitSeconds = 0;
    long long iterations = -1;  // solver iteration budget (SolveOptions::iterationLimit)
    std::uint64_t seed = 1;
    int threads = 2;              // path-planning threads
    std::filesystem::path model;  // policy file; empty = the continued plan's, or the default
    void validate() const;        // InputError naming the setting
};

// Makes continuations; holds the solver (a policy loads its model once).
class Replanner {
public:
    explicit Replanner(ReplanSettings settings);
    ~Replanner();

    // The continuation of `plan` from `state` in the world after `change`. InputError (naming the
    // state's file and field) for a state that does not fit the plan: another plan's, more nails
    // done than a task needs, a tool outside the workspace or inside an obstacle, ...;
    // InfeasibleError when the tool cannot stop short of a new obstacle or a task owed nails
    // cannot be reached; InternalError when the continuation fails its re-validation.
    Plan continuePlan(const Plan& plan, const ExecutionState& state, const WorldChange& change,
                      const PlanCallbacks& callbacks = {}) const;
    const ReplanSettings& settings() const { return settings_; }

private:
    ReplanSettings settings_;
    std::filesystem::path model_;
    std::unique_ptr<const Solver> solver_;
    bool readsModel_ = false;
};

// One continuation (creates a Replanner).
Plan replanFromState(const Plan& plan, const ExecutionState& state, const WorldChange& change,
                     const ReplanSettings& settings = {}, const PlanCallbacks& callbacks = {});

// The obstacle of an --add-obstacle value: "box:x0,y0,z0,x1,y1,z1" or "cylinder:x,y,radius,z0,z1",
// optionally ":label". InputError naming `option` otherwise.
void parseObstacle(const std::string& text, const std::string& option, WorldChange& change);

}  // namespace gantryplan
