#pragma once
// The main job as a library call: workcell -> collision-free path-cost matrix (cached) -> SDVRP
// sequence -> stitched, time-parameterised trajectory -> independent re-validation. The exports
// of a plan are in pipeline/PlanFiles.h. Commands, Python and other programs all call this.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "gantryplan/costmap/IncrementalCosts.h"
#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"
#include "gantryplan/lowlevel/TrajectoryValidator.h"
#include "gantryplan/pipeline/ExecutionState.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

struct PlanSettings {
    static constexpr double kMaxSeconds = 1e6;  // time limits (about 11 days)
    static constexpr int kMaxThreads = 256;
    static constexpr double kMinValidationStep = 1e-4;  // m
    std::string costs = "rrtstar";                      // euclidean | rrtstar | oracle
    // Cost-matrix cache folder; empty = none. A library call writes nowhere it was not told to (the
    // CLI's --cache defaults to .gantryplan-cache).
    std::filesystem::path cache;
    std::string solver = "auto";
    std::filesystem::path model;     // policy file; empty = defaultPathAwarePolicyFile()
    double timeLimitSeconds = 60.0;  // solver budget
    double polishSeconds = 0.0;      // then this much local search from its sequence
    std::uint64_t seed = 1;          // planner and solver seed
    int threads = 2;                 // path-planning threads
    StitchSettings stitch;
    MotionSettings motion = MotionSettings::shortestCycle();  // 3D moves, objective, blending
    double validationStep = 0.0;                              // re-validation spacing, m; 0 = a quarter voxel
    // What the tool keeps from every obstacle in every path, move, blend and continuation, and what
    // re-validation checks (docs/lowlevel.md "Clearance"), m.
    static constexpr double kDefaultClearance = 0.005, kMaxClearance = 0.5;
    double clearance = kDefaultClearance;
    void validate() const;  // InputError naming the setting
    std::filesystem::path resolvedModel() const;
};

// Optional observers of a long plan.
struct PlanCallbacks {
    std::function<void(int done, int total)> pathPairs;  // path-cost pairs planned
    std::function<void(const std::string& line)> warn;   // e.g. a damaged cache entry rebuilt
};

// The path planners' options of a plan's settings and observers: seed, threads, clearance.
CostMapOptions costMapOptions(const PlanSettings& settings, const PlanCallbacks& callbacks = {});
// What re-validation checks a plan's trajectory with: the real tool grown by the clearance.
ToolCollisionChecker clearanceChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& workcell,
                                      const PlanSettings& settings);

struct PlanStageSeconds {
    double map = 0, costMatrix = 0, solve = 0, stitch = 0, validate = 0, total = 0;
};

// Where a plan begins in the job it serves (docs/replanning.md): a first plan at the storage with
// a full magazine and every task owed; a continued plan wherever the job stood when it was made.
struct PlanOrigin {
    ExecutionState state;      // the job at the plan's t = 0
    std::vector<int> taskIds;  // the job's task id of every node of the plan's workcell ([0] = 0, the storage)
};

struct ReplanStageSeconds {
    double paths = 0, solve = 0, stitch = 0, validate = 0, total = 0;
};

// What a continued plan (pipeline/Replan.h) changed and how it was made.
struct ReplanRecord {
    std::string fromPlan;                 // id of the plan it continues
    std::string stateSource;              // the state's file ("" when made in memory)
    std::vector<std::string> changes;     // one line each: obstacles, map, tasks, magazine
    std::vector<BoxObstacle> addedBoxes;  // obstacles the continued plan did not have
    std::vector<CylinderObstacle> addedCylinders;
    IncrementalCostReport paths;
    std::string halt;                      // "at rest", "finishes the move under way", "brakes"
    std::optional<double> restOfPlanCost;  // the continued plan's remaining sequence priced here, when it still fits
    bool restOfPlanKept = false;           // ...and nothing cheaper was found: the continuation is that rest
    ReplanStageSeconds seconds;
};

struct Plan {
    Workcell workcell;
    std::shared_ptr<const octomap::OcTree> map;  // the workcell's occupancy map (primitives and/or the real map)
    PlanSettings settings;
    std::filesystem::path model;  // the policy file the solver read; empty when it reads none
    PathCostMatrix matrix;
    Instance instance;        // the workcell's SDVRP instance on `matrix`
    SolveResult result;       // the sequence (after polishing)
    std::string solverLabel;  // e.g. "policy-multistart+ls"
    Trajectory trajectory;
    TrajectoryCheck check;  // re-validation with the real tool grown by the clearance
    PlanStageSeconds seconds;
    PlanOrigin origin;
    std::optional<ReplanRecord> replan;      // set for a continued plan
    std::string id;                          // a fingerprint of what the plan does (states name it)
    std::shared_ptr<const MoveTable> moves;  // what it sequenced on when settings.motion uses one
};

// The origin of a first plan of `workcell`: every task owed, the tool at rest at the storage.
PlanOrigin firstPlanOrigin(const Workcell& workcell);
// The fingerprint of a plan's workcell, sequence, trajectory and origin.
std::string planFingerprint(const Plan& plan);

// Plans workcells with one set of settings. Its solvers are made once (a bad solver name or model
// fails here, before any long work) and kept, so a policy's models load on its first decode and
// not again for each plan (docs/library.md "Planner"). plan() may be called from several threads.
class Planner {
public:
    explicit Planner(PlanSettings settings);
    ~Planner();
    Planner(Planner&&) noexcept;
    Planner& operator=(Planner&&) noexcept;

    // Plans `workcell` end to end. InputError for a bad workcell, InfeasibleError when a task
    // cannot be reached or no sequence is found within the limits, InternalError when the
    // stitched trajectory fails the independent re-validation.
    Plan plan(const Workcell& workcell, const PlanCallbacks& callbacks = {}) const;
    const PlanSettings& settings() const { return settings_; }

private:
    PlanSettings settings_;
    std::filesystem::path model_;  // the policy file the solver reads; empty when it reads none
    std::unique_ptr<const Solver> solver_, polisher_;
};

// One plan (creates a Planner).
Plan planWorkcell(const Workcell& workcell, const PlanSettings& settings, const PlanCallbacks& callbacks = {});

// How a plan's sequence cost reads: "moves" in seconds (the time objective on a move table), else
// "travel" in metres.
struct CostWording {
    const char* noun;
    const char* unit;
};
CostWording costWording(const Plan& plan);

// Whether the trajectory executes what its sequence was priced at: the travel length on a cost
// matrix; on a move table its moves' time (time objective) or length (distance; blends only
// shorten it).
bool executesItsCost(const Trajectory& trajectory, const MotionSettings& motion, bool onMoveTable, double cost);

// The tours as the stitcher takes them.
std::vector<std::vector<StitchStop>> stitchStops(const Solution& solution);

}  // namespace gantryplan
