#pragma once
// A simulated production line for replanning (docs/replanning.md): it runs a plan, disrupts it at
// random times — an obstacle set down, a jam (some of a task's nails do not hold), a wrong
// magazine count, a connection cancelled or added —, continues the plan from each state and
// keeps its own count of every nail set, to check the whole history: every owed nail set exactly
// once, no collision, the limits held, every continuation valid. Deterministic by seed.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/pipeline/Machine.h"
#include "gantryplan/pipeline/Replan.h"

namespace gantryplan {

struct SimulationSettings {
    std::uint64_t seed = 1;
    int jobs = 1;          // plans simulated from scratch, each disrupted `disruptions / jobs` times
    int disruptions = 24;  // in all
    // The jobs' workcells: these files in turn; when empty, `family` workcells by (seed, job)
    // ("all": the cluttered families in turn), or with no family the default scenario.
    std::vector<std::filesystem::path> scenarios;
    std::string family;
    int tasks = 0;                  // generated workcells: frames of about this many tasks (0: the paper's)
    std::string costs = "rrtstar";  // the first plans' path costs (continuations update them)
    std::filesystem::path cache = ".gantryplan-cache";
    std::string planSolver = "policy-greedy8";                // deterministic
    MotionSettings motion = MotionSettings::shortestCycle();  // how the plans (and so their continuations) move
    std::optional<Machine> machine;                           // the machine the jobs run on (else each workcell as its file says)
    // Continuations: the local search on an iteration budget (deterministic; no time limit).
    ReplanSettings replan = [] {
        ReplanSettings r;
        r.solver = "ls";
        r.timeLimitSeconds = -1;
        r.iterations = 20000;
        return r;
    }();
    // How likely each kind of disruption is (normalised).
    double obstacleShare = 0.4, jamShare = 0.25, countShare = 0.2, cancelShare = 0.075, addShare = 0.075;
    void validate() const;  // InputError naming the setting
};

struct SimulationEvent {
    int job = 0;
    double time = 0;       // on the plan it disrupted, s
    std::string kind;      // obstacle | jam | count | cancel | add
    std::string what;      // one line
    bool refused = false;  // the replan refused it (an obstacle or a task nothing can reach): undone
    std::string why;       // the refusal
    double replanSeconds = 0;
    double replannedShare = 0;
};

struct SimulationReport {
    int jobs = 0, disruptions = 0, replans = 0, refused = 0;
    long long nailsOwed = 0, nailsSet = 0, nailsLost = 0, nailsDoubled = 0;
    int invalidContinuations = 0, collisions = 0, limitViolations = 0, emptyMagazineShots = 0;
    double meanReplanSeconds = 0, maxReplanSeconds = 0, meanReplannedShare = 0;
    std::vector<SimulationEvent> events;
    std::vector<std::string> problems;  // every failed check, one line each
    bool passed() const { return problems.empty(); }
};

SimulationReport simulate(const SimulationSettings& settings, const std::function<void(const SimulationEvent&)>& onEvent = {});

}  // namespace gantryplan
