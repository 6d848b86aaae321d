#pragma once
// A real element planned end to end (docs/lines.md): the element's work phase by phase (frame,
// then each board layer as laid, environments/ElementWork.h), each phase's nails by unit, laid on
// the machine's table; for each, path costs between the storage and every line end (the obstacles
// standing then), a sequence of nail lines (highlevel/LineSolvers.h), the stitched trajectory of its
// passes (lowlevel/PassStitcher.h) and its re-validation with the real tool. Phases run one after
// the other, each from the storage with what the unit's magazine still holds.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/environments/Element.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/LineInstance.h"
#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/lowlevel/PassStitcher.h"
#include "gantryplan/lowlevel/Trajectory.h"
#include "gantryplan/lowlevel/TrajectoryValidator.h"
#include "gantryplan/pipeline/Machine.h"
#include "gantryplan/pipeline/Plan.h"

namespace gantryplan {

// One task of a phase: a nail line, or a framing joint (its nails at one place).
struct ElementTask {
    std::string what;           // "NR line 40", "joint QS line 12 / UG line 3"
    std::vector<Point3> nails;  // on the table, in the line's order from its first nail
};

// What the sequence is worth next to what a machine that does not plan would do, on the same
// costs (seconds): the file's order as written, nearest neighbour, and a lower bound on the moves
// (all but the shots and the passes between them) of any sequence: each task entered once from its
// nearest other node, and the fewest tours each ending from its nearest line end.
struct PhaseBaselines {
    double written = 0, nearestNeighbour = 0;
    double writtenMoves = 0, nearestNeighbourMoves = 0;
    double movesLowerBound = 0;
    // One descent to and one retract from every task, which no order avoids (part of every figure above).
    double unavoidable = 0;
};

// What lies on the table during a phase, in the table's frame (what the pictures draw; the
// obstacles among it are in the workcell): the frame's members and the boards laid so far.
struct LaidPart {
    std::string what;  // "QS line 12", "PLI1 board line 17"
    Polygon outline;   // on the table (x, y; z unused)
    double zMin = 0, zMax = 0;
    bool board = false;
    bool nailedNow = false;  // a board of the layer this phase nails
};

struct PhasePlan {
    std::string name;              // "frame", "PLI1", ...; with " unit 20" when the phase holds several units
    NailingUnit unit;              // the machine's unit that nails it
    bool turned = false;           // the element lies outside up
    double workHeight = 0;         // the nails' height above the table, m
    double unitChangeSeconds = 0;  // made active before this phase (0 when it already was)
    int startMagazine = 0;         // nails in its unit's magazine when the phase begins
    std::vector<ElementTask> tasks;
    std::vector<LaidPart> laid;
    Workcell workcell;                 // the table, the storage, every line end as a task, the obstacles standing
    StitchSettings stitch;             // the machine's motion with the unit's shot
    std::optional<PassOrigin> origin;  // a continued phase: where the tool rests and its paths from there
    std::optional<PathCostMatrix> matrix;
    std::optional<LineInstance> instance;
    SolveResult result;
    double passCost = 0;  // s of the result's passes between shots: its moves are result.cost - passCost
    PhaseBaselines baselines;
    Trajectory trajectory;
    TrajectoryCheck check;
};

struct ElementPlanSeconds {
    double costs = 0, solve = 0, stitch = 0, validate = 0, total = 0;
};

struct ElementPlan {
    std::string file;  // the element's file ("" when made in memory)
    std::string elementName;
    Machine machine;
    PlanSettings settings;
    std::vector<PhasePlan> phases;
    int nailsBlocked = 0;  // taken out by PSF / SZ
    ElementPlanSeconds seconds;
    double cycleSeconds() const;  // every phase's trajectory and unit change
    int nails() const;
};

// Plans `element` on `machine`; settings give the costs, cache, solver, seeds and limits (the
// machine gives the motion: applyMachine). InputError for an element the machine cannot nail (a
// unit it lacks, a nail off its table), InfeasibleError when a line end cannot be reached,
// InternalError when a trajectory fails re-validation or does not run what its sequence priced.
ElementPlan planElement(const Element& element, const Machine& machine, const PlanSettings& settings,
                        const PlanCallbacks& callbacks = {});

// The same from a WUP file, read with the machine's nail spacing rule.
ElementPlan planElementFile(const std::filesystem::path& wup, const Machine& machine, const PlanSettings& settings,
                            const PlanCallbacks& callbacks = {});

// The phase's sequencing problem (docs/lines.md "The problem"), in seconds: between two nodes the
// retract from the first's work point, the moves along `paths[i][j]` (its own path costs' paths, or
// others between the same nodes) and the descent to the second's; along a line the moves from nail
// to nail at the unit's feed; a refill before every tour from the storage. It starts with
// startMagazine nails at the storage, or where the origin rests (up from there, its path, down).
LineInstance phaseInstance(const PhasePlan& phase, const PathTable& paths);

// The trajectory of another solution of a phase's instance, stitched as the plan's was (what a
// baseline sequence would run; not re-validated).
Trajectory stitchPhase(const PhasePlan& phase, const Solution& solution);

// Each shot of a phase's trajectory in the order it is made: the nail (task 1-based, nail 0-based
// along it) and its Nail segment.
struct PhaseShot {
    int task = 0, nail = 0;
    size_t segment = 0;
};
std::vector<PhaseShot> phaseShots(const PhasePlan& phase);

// Where an element's plan stands `time` seconds into phase `phase` (the move under way finished, a
// shot under way set): the nails set by then, where the tool rests, what the magazine holds.
// InputError for a phase or time the plan does not have.
struct ElementStop {
    size_t phase = 0;
    double time = 0;
    Point3 tool;
    int magazineNails = 0;
    std::vector<std::vector<char>> set;  // [task 1..n][nail]: set by then
    int nailsSet() const;
};
ElementStop elementStopAt(const ElementPlan& plan, size_t phase, double time);
// The index of the phase of that name; InputError "--phase X is not a phase of the plan (...)".
size_t phaseNamed(const ElementPlan& plan, const std::string& name);
// Its file, schema "gantryplan.element_state" version 1 (docs/formats.md).
std::string elementStopJsonText(const ElementPlan& plan, const ElementStop& stop);

// A plan stopped during a phase (docs/lines.md "Continuing a plan"): `time` seconds into the
// trajectory of phase `phase` (the move under way is finished, a shot under way set), some nails
// that were shot but did not hold (owed again), some of that phase's tasks no longer to be nailed,
// lines added to it, obstacles that appeared (they stand for the rest of the phase).
struct ElementDisruption {
    size_t phase = 0;
    double time = 0;
    std::vector<std::pair<int, int>> failedNails;  // (task 1-based, nail 0-based along it)
    std::vector<int> cancelledTasks;               // 1-based
    std::vector<BoxObstacle> addedBoxes;           // on the table now (a clamp, a stack set down), table frame
    std::vector<ElementTask> addedTasks;           // lines to nail too (nails on the table, at the phase's work height)
};

// The element's plan from there: the stopped phase continued from where the tool rests with what
// its magazine holds, its owed nails (each run of consecutive owed nails of a line a task of its
// own, path costs updated from the phase's own), then every later phase planned again with the
// magazine the continuation leaves. The phases before are done and not in it. InputError for a
// disruption that does not fit the plan (a phase or task that is not there, a failed nail not yet
// shot, nothing left to nail in the phase, an obstacle over an owed nail); InfeasibleError when
// an added obstacle cuts a line end off.
ElementPlan continueElementPlan(const ElementPlan& plan, const ElementDisruption& disruption,
                                const PlanCallbacks& callbacks = {});

// What sequencing on straight-line moves costs an element (docs/lines.md "Straight moves or path
// costs"): per phase, the moves (s, all but the shots and the passes) of the plan's own sequence and
// of `solver`'s sequence on straight moves between the same points at travel height, each run on
// the path costs.
struct PhaseCostComparison {
    std::string phase;
    double pathCostMoves = 0, straightMoves = 0;
};
std::vector<PhaseCostComparison> compareStraightMoves(const ElementPlan& plan, const std::string& solver = "auto");
// The comparison as a markdown table with its totals.
std::string straightMovesMarkdown(const ElementPlan& plan, const std::vector<PhaseCostComparison>& rows);

// The schema versions of an element's plan.json ("gantryplan.plan", kind "element") and stop file.
inline constexpr int kElementPlanSchemaVersion = 3;
inline constexpr const char* kElementStateSchema = "gantryplan.element_state";
inline constexpr int kElementStateSchemaVersion = 1;

// One paragraph: phases, lines, nails, tours, metres against the baselines, cycle time by segment.
std::string elementPlanSummary(const ElementPlan& plan);
// plan.json ("gantryplan.plan" version 3, kind "element"), plan.svg, and per phase
// <phase>.gcode and <phase>.csv, into `folder` (made if missing).
void writeElementPlanFiles(const ElementPlan& plan, const std::filesystem::path& folder);

}  // namespace gantryplan
