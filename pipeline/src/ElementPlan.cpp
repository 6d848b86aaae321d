#include "gantryplan/pipeline/ElementPlan.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/costmap/IncrementalCosts.h"
#include "gantryplan/environments/ElementWork.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/formats/WupReader.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/LineSolvers.h"
#include "gantryplan/lowlevel/PassStitcher.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace gantryplan {

namespace {

// How the element lies on the table in a phase (docs/lines.md "On the table"): its origin at the
// machine's element origin, its underside on the table; turned over (outside up) it is mirrored
// across its length (y -> the extent's far side).
struct Placement {
    Point3 origin;
    bool turned = false;
    double mirrorY = 0;     // minY + maxY of the element's extent
    double workHeight = 0;  // nails' height above the table
    double lowest = 0, highest = 0;  // the element's z extent as laid so far
    Point3 onTable(double x, double y) const { return {origin.x + x, origin.y + (turned ? mirrorY - y : y), origin.z + workHeight}; }
    double heightOnTable(double z) const { return origin.z + (turned ? highest - z : z - lowest); }
    // A solid's outline and z range (element frame) on the table.
    LaidPart laid(const std::string& what, const Polygon& outline, double zMin, double zMax) const {
        LaidPart part;
        part.what = what;
        for (const Point3& p : outline) part.outline.push_back(onTable(p.x, p.y));
        const double a = heightOnTable(zMin), b = heightOnTable(zMax);
        part.zMin = std::min(a, b), part.zMax = std::max(a, b);
        return part;
    }
};

double lowestOrHighest(const Element& e, const std::vector<LayerId>& laid, bool highest) {
    double v = highest ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    for (const ElementMember& m : e.members)
        if (m.kind != ElementMemberKind::Unprocessed) v = highest ? std::max(v, m.zMax) : std::min(v, m.zMin);
    for (const ElementBoard& b : e.boards)
        if (std::find(laid.begin(), laid.end(), b.layer) != laid.end()) v = highest ? std::max(v, b.z + b.thickness) : std::min(v, b.z);
    return std::isfinite(v) ? v : 0.0;
}

std::string phaseLabel(const std::string& what, int line) { return what + (line > 0 ? " line " + std::to_string(line) : ""); }

// Seconds of a straight move from rest to rest, as the stitcher makes it.
double moveSeconds(const Point3& from, const Point3& to, const AxisLimits& limits, double speedCap) {
    Trajectory t(from);
    t.appendMove(SegmentKind::Travel, 0, 0, to, limits, speedCap);
    return t.duration();
}

// Seconds from a task's first nail to each of its nails, stopping at every nail between, at the
// unit's feed (what a pass and a way along the line take, shots aside).
std::vector<double> offsetsOf(const std::vector<Point3>& nails, const AxisLimits& limits, double feed) {
    std::vector<double> out{0.0};
    for (size_t k = 1; k < nails.size(); ++k) out.push_back(out.back() + moveSeconds(nails[k - 1], nails[k], limits, feed));
    return out;
}

// The working-height way from nail `from` to nail `to` of a task, through the nails between
// (excluding `from`): the path along the line the cost prices.
std::vector<Point3> wayAlong(const std::vector<Point3>& nails, int from, int to) {
    std::vector<Point3> out;
    for (int k = from; k != to;) {
        k += to > from ? 1 : -1;
        out.push_back(nails[static_cast<size_t>(k)]);
    }
    return out;
}

struct PhaseInput {
    std::string name;
    const NailingUnit* unit = nullptr;
    Placement placement;
    std::vector<ElementTask> tasks;
    std::vector<LaidPart> laid;
    std::vector<PhaseObstacle> obstacles;
};

// Whether a task's nails all lie at one place (a joint, a single nail): one node, else one at each end.
bool atOnePlace(const std::vector<Point3>& nails) {
    for (size_t k = 1; k < nails.size(); ++k)
        if (euclideanDistance(nails[k - 1], nails[k]) >= 1e-12) return false;
    return true;
}

// A task's nodes in its phase's workcell: its first nail's place, and its last nail's unless all
// lie at one place (phaseInstance numbers them in the same order).
void addTaskEnds(Workcell& w, const ElementTask& t) {
    w.tasks.push_back({t.nails.front(), 1});
    if (!atOnePlace(t.nails)) w.tasks.push_back({t.nails.back(), 1});
}

Workcell phaseWorkcell(const Machine& machine, const Element& e, const PhaseInput& in, PlanSettings& settings) {
    Workcell w;
    w.name = (e.name.empty() ? std::string("element") : e.name) + " " + in.name;
    w.workspaceMin = machine.tableMin, w.workspaceMax = machine.tableMax;
    w.storage = machine.refillStation;
    applyMachine(machine, w, settings);
    w.tool = in.unit->tool;
    w.capacityNails = in.unit->magazineNails;
    settings.stitch.nailSeconds = in.unit->shotSeconds;
    for (const ElementTask& t : in.tasks) addTaskEnds(w, t);
    const Placement& p = in.placement;
    for (const PhaseObstacle& o : in.obstacles) {
        const PlanBox b = boundsOf(o.outline);
        const Point3 a = p.onTable(b.minX, b.minY), c = p.onTable(b.maxX, b.maxY);
        BoxObstacle box;
        box.min = {std::min(a.x, c.x), std::min(a.y, c.y), o.protectionZone ? p.origin.z + p.workHeight : p.origin.z + p.workHeight + o.zMin};
        box.max = {std::max(a.x, c.x), std::max(a.y, c.y), o.protectionZone ? w.workspaceMax.z : p.origin.z + p.workHeight + o.zMax};
        box.label = o.label;
        w.boxes.push_back(box);
    }
    return w;
}

// Moves of any sequence: every task's first nail is reached from a node not at its ends, and
// every tour that sets nails returns from a line end's node or along a line to one.
double movesLowerBound(const LineInstance& in) {
    double bound = 0, back = std::numeric_limits<double>::infinity();
    for (int t = 1; t <= in.numTasks(); ++t) {
        const LineTask& l = in.task(t);
        double inbound = std::numeric_limits<double>::infinity();
        for (int u = 0; u < in.numNodes(); ++u) {
            if (u == l.endA || u == l.endB) continue;
            inbound = std::min({inbound, in.cost(u, l.endA), in.cost(u, l.endB)});
        }
        if (in.hasStart()) inbound = std::min({inbound, in.startCost(l.endA), in.startCost(l.endB)});
        bound += std::isfinite(inbound) ? inbound : 0.0;
        back = std::min({back, in.cost(l.endA, 0), in.cost(l.endB, 0)});
    }
    return bound + in.minimumTours() * back;
}

// The tours of a line solution as the pass stitcher takes them: each visit's leg from where the
// last one ended, by the route the cost took (LineInstance::route).
std::vector<PassTour> passTours(const LineInstance& in, const std::vector<ElementTask>& tasks, const Solution& solution, bool fromStart) {
    std::vector<PassTour> out;
    auto off = [&](const LinePlace& from, int node) {
        if (from.task <= 0) return std::vector<Point3>{};
        const LineTask& l = in.task(from.task);
        return wayAlong(tasks[static_cast<size_t>(from.task - 1)].nails, from.station, node == l.endA ? 0 : l.nails() - 1);
    };
    auto on = [&](const LinePlace& to, int node) {
        if (to.task <= 0) return std::vector<Point3>{};
        const LineTask& l = in.task(to.task);
        return wayAlong(tasks[static_cast<size_t>(to.task - 1)].nails, node == l.endA ? 0 : l.nails() - 1, to.station);
    };
    auto leg = [&](const LinePlace& from, const LinePlace& to) {
        const LineRoute r = in.route(from, to);
        PassLeg l;
        if (r.alongOneLine) {
            l.alongOneLine = true;
            l.on = wayAlong(tasks[static_cast<size_t>(to.task - 1)].nails, from.station, to.station);
            return l;
        }
        l.fromNode = r.fromNode, l.toNode = r.toNode;
        l.off = off(from, r.fromNode);
        l.on = on(to, r.toNode);
        return l;
    };
    for (const Tour& tour : solution.tours) {
        PassTour pt;
        LinePlace at = fromStart && &tour == &solution.tours.front() ? LinePlace::start() : LinePlace::storage();
        for (const Visit& v : tour.visits) {
            const std::vector<int> stations = visitStations(in, v.task, v.station, v.nails, v.reversed);
            PassStop stop;
            stop.leg = leg(at, {v.task, stations.front()});
            for (int s : stations) stop.nails.push_back(tasks[static_cast<size_t>(v.task - 1)].nails[static_cast<size_t>(s)]);
            stop.node = v.task;
            pt.stops.push_back(std::move(stop));
            at = {v.task, stations.back()};
        }
        pt.home = leg(at, LinePlace::storage());
        out.push_back(std::move(pt));
    }
    return out;
}

// Every phase's tasks, by unit (the frame's joints by the first unit), in the order the element is laid.
std::vector<PhaseInput> phaseInputs(const Element& e, const Machine& machine, const ElementWork& work) {
    const Point3 origin = machine.elementOrigin;
    const PlanBox extent = e.extent();
    std::vector<PhaseInput> out;
    std::vector<LayerId> laid;
    for (const ElementPhase& phase : work.phases) {
        if (phase.layer) laid.push_back(*phase.layer);
        Placement place;
        place.origin = origin;
        place.turned = phase.turned;
        place.mirrorY = extent.minY + extent.maxY;
        place.lowest = lowestOrHighest(e, laid, false), place.highest = lowestOrHighest(e, laid, true);
        place.workHeight = phase.turned ? place.highest - phase.workPlane : phase.workPlane - place.lowest;
        std::vector<LaidPart> onTable;
        for (const ElementMember& m : e.members)
            if (m.kind != ElementMemberKind::Unprocessed)
                onTable.push_back(place.laid(phaseLabel(m.keyword, m.line), m.outline, m.zMin, m.zMax));
        for (const ElementBoard& b : e.boards) {
            if (std::find(laid.begin(), laid.end(), b.layer) == laid.end()) continue;
            LaidPart part = place.laid(phaseLabel(b.layer.name() + " board", b.line), b.outline, b.z, b.z + b.thickness);
            part.board = true;
            part.nailedNow = phase.layer && b.layer == *phase.layer;
            onTable.push_back(std::move(part));
        }
        std::map<int, PhaseInput> byUnit;
        std::vector<int> unitOrder;
        auto inputFor = [&](int code) -> PhaseInput& {
            auto it = byUnit.find(code);
            if (it != byUnit.end()) return it->second;
            unitOrder.push_back(code);
            PhaseInput& in = byUnit[code];
            in.unit = machine.unit(code);
            if (!in.unit) throw InputError(e.file + ": phase " + phase.name + " asks for unit " + std::to_string(code) + ", which " + machine.describe() + " lacks");
            in.placement = place;
            in.laid = onTable;
            in.obstacles = phase.obstacles;
            return in;
        };
        for (const FramingJoint& j : phase.joints) {
            ElementTask t;
            t.what = "joint " + phaseLabel(e.members[static_cast<size_t>(j.members[1])].keyword, e.members[static_cast<size_t>(j.members[1])].line) + " / " +
                     phaseLabel(e.members[static_cast<size_t>(j.members[0])].keyword, e.members[static_cast<size_t>(j.members[0])].line);
            t.nails.assign(static_cast<size_t>(j.demandNails), place.onTable(j.position.x, j.position.y));
            if (!t.nails.empty()) inputFor(machine.units.front().code).tasks.push_back(std::move(t));
        }
        for (const NailLine& l : phase.lines) {
            ElementTask t;
            t.what = phaseLabel("NR", l.line);
            for (const Nail& n : l.nails) t.nails.push_back(place.onTable(n.position.x, n.position.y));
            inputFor(l.unit).tasks.push_back(std::move(t));
        }
        for (int code : unitOrder) {
            PhaseInput in = std::move(byUnit[code]);
            in.name = phase.name + (unitOrder.size() > 1 ? " unit " + std::to_string(code) : "");
            out.push_back(std::move(in));
        }
    }
    return out;
}

}  // namespace

namespace {
// Up from each node's work point to travel height, and down to it as the stitcher descends (fast
// to the standoff, then at the approach speed).
struct VerticalSeconds {
    std::vector<double> up, down;
};
VerticalSeconds verticalSeconds(const Workcell& w, const StitchSettings& st) {
    VerticalSeconds v;
    for (int i = 0; i <= static_cast<int>(w.tasks.size()); ++i) {
        const Point3 p = i == 0 ? w.storage : w.tasks[static_cast<size_t>(i - 1)].position;
        v.up.push_back(moveSeconds(p, w.travelPoint(i), st.limits, 0));
        Trajectory down(w.travelPoint(i));
        appendDescent(down, p, i, 0, st);
        v.down.push_back(down.duration());
    }
    return v;
}
}  // namespace

LineInstance phaseInstance(const PhasePlan& phase, const PathTable& paths) {
    const Workcell& w = phase.workcell;
    const StitchSettings& st = phase.stitch;
    const int nodes = static_cast<int>(w.tasks.size()) + 1;
    if (static_cast<int>(paths.size()) != nodes) throw InternalError("phase instance: the path table does not match the phase's nodes");
    const VerticalSeconds v = verticalSeconds(w, st);
    const std::vector<double>&up = v.up, &down = v.down;
    std::vector<std::vector<double>> seconds(static_cast<size_t>(nodes), std::vector<double>(static_cast<size_t>(nodes), 0.0));
    for (int i = 0; i < nodes; ++i)
        for (int j = 0; j < nodes; ++j) {
            if (i == j) continue;
            const std::vector<Point3>& path = paths[static_cast<size_t>(i)][static_cast<size_t>(j)];
            double t = up[static_cast<size_t>(i)] + down[static_cast<size_t>(j)];
            for (size_t k = 1; k < path.size(); ++k) t += moveSeconds(path[k - 1], path[k], st.limits, 0);
            seconds[static_cast<size_t>(i)][static_cast<size_t>(j)] = t;
        }
    // Every tour from the storage begins with a refill; a phase begins at the storage with what its
    // unit's magazine holds (a start there), so its first tour leaves without one; a continued
    // phase begins where its origin rests.
    std::vector<double> fromStart = seconds.front();
    if (phase.origin) {
        const PassOrigin& o = *phase.origin;
        if (o.pathsFromStart.size() != static_cast<size_t>(nodes)) throw InternalError("phase instance: the start's paths do not match the nodes");
        const double rise = moveSeconds(o.rest, {o.rest.x, o.rest.y, w.travelHeight}, st.limits, 0);
        for (int j = 0; j < nodes; ++j) {
            const std::vector<Point3>& path = o.pathsFromStart[static_cast<size_t>(j)];
            double t = rise + down[static_cast<size_t>(j)];
            for (size_t k = 1; k < path.size(); ++k) t += moveSeconds(path[k - 1], path[k], st.limits, 0);
            fromStart[static_cast<size_t>(j)] = t;
        }
    }
    for (int j = 1; j < nodes; ++j) seconds[0][static_cast<size_t>(j)] += st.refillSeconds;
    std::vector<LineTask> tasks;
    int next = 1;
    for (const ElementTask& t : phase.tasks) {
        LineTask lt;
        lt.offsets = offsetsOf(t.nails, st.limits, phase.unit.feedSpeed);
        lt.endA = next++;
        lt.endB = atOnePlace(t.nails) ? lt.endA : next++;
        tasks.push_back(std::move(lt));
    }
    const int Q = phase.unit.magazineNails;
    return LineInstance::make(w.name, std::move(tasks), std::move(seconds), Q, LineStart{phase.startMagazine, fromStart});
}

Trajectory stitchPhase(const PhasePlan& phase, const Solution& solution) {
    return stitchPasses(phase.workcell, passTours(*phase.instance, phase.tasks, solution, phase.origin.has_value()), phase.matrix->paths(), phase.stitch,
                        phase.unit.feedSpeed, phase.origin ? &*phase.origin : nullptr);
}

namespace {

// Solves, stitches and re-validates a phase whose workcell, path costs, tasks, motion, start
// magazine (and origin, continued) are set; the baselines on the same instance.
void completePhase(PhasePlan& phase, const PlanSettings& settings, ElementPlanSeconds& seconds) {
    Stopwatch stage;
    phase.baselines = {};
    phase.instance.emplace(phaseInstance(phase, phase.matrix->paths()));
    const LineInstance& li = *phase.instance;

    SolveOptions options;
    options.timeLimitSeconds = settings.timeLimitSeconds;
    options.seed = settings.seed;
    phase.result = solveLines(li, settings.solver, options);
    phase.passCost = passCost(li, phase.result.solution);
    const SolveResult written = solveLines(li, "written", options), nn = solveLines(li, "nn", options);
    phase.baselines.written = written.cost, phase.baselines.nearestNeighbour = nn.cost;
    phase.baselines.writtenMoves = written.cost - passCost(li, written.solution);
    phase.baselines.nearestNeighbourMoves = nn.cost - passCost(li, nn.solution);
    phase.baselines.movesLowerBound = movesLowerBound(li);
    const VerticalSeconds v = verticalSeconds(phase.workcell, phase.stitch);
    for (int t = 1; t <= li.numTasks(); ++t) {
        const LineTask& l = li.task(t);
        phase.baselines.unavoidable += std::min(v.down[static_cast<size_t>(l.endA)], v.down[static_cast<size_t>(l.endB)]) +
                                       std::min(v.up[static_cast<size_t>(l.endA)], v.up[static_cast<size_t>(l.endB)]);
    }
    seconds.solve += stage.seconds();

    stage = Stopwatch();
    phase.trajectory = stitchPhase(phase, phase.result.solution);
    seconds.stitch += stage.seconds();

    stage = Stopwatch();
    const auto map = buildOccupancyMap(phase.workcell);
    const ToolCollisionChecker realTool = clearanceChecker(map, phase.workcell, settings);
    const double step = settings.validationStep > 0 ? settings.validationStep : 0.25 * realTool.mapResolution();
    phase.check = validateTrajectory(phase.trajectory, realTool, phase.stitch.limits, step);
    seconds.validate += stage.seconds();
    if (!phase.check.valid) throw InternalError(phase.workcell.name + ": the stitched trajectory failed re-validation: " + phase.check.problem);
    // The sequence priced the trajectory but its shots.
    const double ran = phase.trajectory.duration() - phase.trajectory.secondsOf(SegmentKind::Nail);
    if (std::abs(ran - phase.result.cost) > 1e-6 * std::max(1.0, phase.result.cost))
        throw InternalError(phase.workcell.name + ": the trajectory takes " + std::to_string(ran) + " s but its shots, its sequence priced " +
                            std::to_string(phase.result.cost) + " s");
}

// What the phase's unit's magazine holds when it ends.
int magazineLeft(const PhasePlan& phase) {
    const Solution& s = phase.result.solution;
    return (s.tours.size() == 1 ? phase.startMagazine : phase.unit.magazineNails) - s.tours.back().nailsLoaded();
}

}  // namespace

double ElementPlan::cycleSeconds() const {
    double s = 0;
    for (const PhasePlan& p : phases) s += p.trajectory.duration() + p.unitChangeSeconds;
    return s;
}

int ElementPlan::nails() const {
    int n = 0;
    for (const PhasePlan& p : phases) n += p.instance ? p.instance->totalNails() : 0;
    return n;
}

ElementPlan planElement(const Element& e, const Machine& machine, const PlanSettings& given, const PlanCallbacks& callbacks) {
    Stopwatch total;
    PlanSettings settings = given;
    if (machine.clearance) settings.clearance = *machine.clearance;  // the machine's, as applyMachine gives each phase
    settings.validate();
    machine.validate();
    // A solver that plans no lines is refused before any path is planned.
    requireLineSolver(settings.solver);
    requireUnits(machine, e);
    ElementWorkRules rules;
    rules.nailsFraming = machine.nailsFraming;
    const ElementWork work = elementWork(e, rules);
    ElementPlan plan;
    plan.file = e.file;
    plan.elementName = e.name;
    plan.machine = machine;
    plan.settings = settings;
    plan.nailsBlocked = work.nailsBlocked();
    std::map<int, int> magazine;  // by unit code: nails left after the last phase that used it
    int activeUnit = machine.units.front().code;
    std::set<int> warned;
    for (PhaseInput& in : phaseInputs(e, plan.machine, work)) {
        if (in.tasks.empty()) continue;
        // Passes are stitched with a stop at every nail (docs/lines.md "Trajectory"): say so rather
        // than plan a unit that fires on the fly as if the machine file did not ask for it.
        if (in.unit->firesOnTheFly && warned.insert(in.unit->code).second && callbacks.warn)
            callbacks.warn(machine.describe() + ": unit " + std::to_string(in.unit->code) +
                           " fires on the fly; gantryplan plans its passes with a stop at each nail (docs/lines.md)");
        PhasePlan phase;
        phase.name = in.name;
        phase.unit = *in.unit;
        phase.turned = in.placement.turned;
        phase.workHeight = in.placement.workHeight;
        if (in.unit->code != activeUnit) phase.unitChangeSeconds = in.unit->changeSeconds, activeUnit = in.unit->code;
        PlanSettings used = settings;
        phase.workcell = phaseWorkcell(plan.machine, e, in, used);
        for (const WorkcellTask& t : phase.workcell.tasks)
            if (t.position.x < machine.tableMin.x || t.position.x > machine.tableMax.x || t.position.y < machine.tableMin.y || t.position.y > machine.tableMax.y)
                throw InputError((e.file.empty() ? "the element" : e.file) + ": phase " + phase.name + " has a nail at (" + std::to_string(t.position.x) + ", " +
                                 std::to_string(t.position.y) + ") m on the table, off " + machine.describe() + "'s table");
        try {
            phase.workcell.validate();
            used.stitch.validateFor(phase.workcell);
        } catch (const InputError& error) {
            // The phase's cell is the machine's table with the element on it: say which machine.
            throw InputError(std::string(error.what()) + " (the element on " + machine.describe() + ")");
        }
        phase.tasks = std::move(in.tasks);
        phase.laid = std::move(in.laid);

        Stopwatch stage;
        phase.matrix.emplace(buildCached(*makeCostMatrixBuilder(settings.costs), phase.workcell, costMapOptions(settings, callbacks), settings.cache));
        plan.seconds.costs += stage.seconds();

        const int Q = in.unit->magazineNails;
        const int left = magazine.count(in.unit->code) ? magazine[in.unit->code] : Q;
        phase.startMagazine = left;
        phase.stitch = used.stitch;
        completePhase(phase, settings, plan.seconds);
        magazine[in.unit->code] = magazineLeft(phase);
        plan.phases.push_back(std::move(phase));
    }
    if (plan.phases.empty()) throw InputError((e.file.empty() ? "the element" : e.file) + ": nothing to nail (no framing joints the machine nails, no nail lines)");
    plan.seconds.total = total.seconds();
    return plan;
}

ElementPlan planElementFile(const std::filesystem::path& wup, const Machine& machine, const PlanSettings& settings, const PlanCallbacks& callbacks) {
    machine.validate();
    WupReadOptions options;
    options.nailSpacing = machine.nailSpacing;
    return planElement(readWupFile(wup, options), machine, settings, callbacks);
}

std::vector<PhaseCostComparison> compareStraightMoves(const ElementPlan& plan, const std::string& solver) {
    requireLineSolver(solver);
    std::vector<PhaseCostComparison> out;
    for (const PhasePlan& p : plan.phases) {
        const LineInstance& in = *p.instance;
        const size_t nodes = p.workcell.tasks.size() + 1;
        PathTable straight(nodes, std::vector<std::vector<Point3>>(nodes));
        for (size_t i = 0; i < nodes; ++i)
            for (size_t j = 0; j < nodes; ++j) straight[i][j] = {p.workcell.travelPoint(static_cast<int>(i)), p.workcell.travelPoint(static_cast<int>(j))};
        SolveOptions options;
        options.seed = plan.settings.seed;
        options.timeLimitSeconds = plan.settings.timeLimitSeconds;
        const Solution s = solveLines(phaseInstance(p, straight), solver, options).solution;
        out.push_back({p.name, p.result.cost - p.passCost, solutionCost(in, s) - passCost(in, s)});
    }
    return out;
}

std::string straightMovesMarkdown(const ElementPlan& plan, const std::vector<PhaseCostComparison>& rows) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(1);
    os << "# " << plan.elementName << ": sequenced on straight moves or on the path costs (" << plan.settings.costs << ")\n\n"
       << "Moves: seconds of the cycle but the shots and the passes, each sequence run on the path costs.\n\n"
       << "| phase | on path costs s | on straight moves s | straight costs more |\n| --- | --- | --- | --- |\n";
    double a = 0, b = 0;
    for (const PhaseCostComparison& r : rows) {
        os << "| " << r.phase << " | " << r.pathCostMoves << " | " << r.straightMoves << " | " << std::setprecision(2)
           << 100 * (r.straightMoves / r.pathCostMoves - 1) << " % |\n" << std::setprecision(1);
        a += r.pathCostMoves, b += r.straightMoves;
    }
    os << "| all | " << a << " | " << b << " | " << std::setprecision(2) << 100 * (b / a - 1) << " % |\n";
    return os.str();
}

size_t phaseNamed(const ElementPlan& plan, const std::string& name) {
    std::string names;
    for (size_t k = 0; k < plan.phases.size(); ++k) {
        if (plan.phases[k].name == name) return k;
        names += (names.empty() ? "" : ", ") + plan.phases[k].name;
    }
    throw InputError("--phase " + name + " is not a phase of the plan (" + names + ")");
}

std::vector<PhaseShot> phaseShots(const PhasePlan& phase) {
    // The stitcher shoots the nails of the solution's visits in their order, one Nail segment each.
    std::vector<PhaseShot> shots;
    for (const Tour& tour : phase.result.solution.tours)
        for (const Visit& v : tour.visits)
            for (int s : visitStations(*phase.instance, v.task, v.station, v.nails, v.reversed)) shots.push_back({v.task, s, 0});
    size_t next = 0;
    const std::vector<TrajectorySegment>& segments = phase.trajectory.segments();
    for (size_t k = 0; k < segments.size(); ++k)
        if (segments[k].kind == SegmentKind::Nail) {
            if (next == shots.size())
                throw InternalError("phase " + phase.name + ": the trajectory shoots more nails than its sequence sets");
            shots[next++].segment = k;
        }
    if (next != shots.size())
        throw InternalError("phase " + phase.name + ": the trajectory shoots fewer nails than its sequence sets");
    return shots;
}

ElementStop elementStopAt(const ElementPlan& plan, size_t phaseIndex, double time) {
    if (phaseIndex >= plan.phases.size())
        throw InputError("the stop names phase " + std::to_string(phaseIndex) + "; the plan has phases 0.." + std::to_string(plan.phases.size() - 1));
    const PhasePlan& was = plan.phases[phaseIndex];
    const LineInstance& in = *was.instance;
    if (!(time >= 0 && time <= was.trajectory.duration()))
        throw InputError("the stop's time " + std::to_string(time) + " s is not within phase " + was.name + "'s 0.." +
                         std::to_string(was.trajectory.duration()) + " s");
    // The move under way finished; the magazine follows the shots and refills.
    ElementStop stop;
    stop.phase = phaseIndex;
    stop.time = time;
    const std::vector<TrajectorySegment>& segments = was.trajectory.segments();
    size_t under = 0;
    while (under + 1 < segments.size() && segments[under].startTime + segments[under].duration < time) ++under;
    stop.magazineNails = was.startMagazine;
    for (size_t k = 0; k <= under && k < segments.size(); ++k) {
        if (segments[k].kind == SegmentKind::Nail) --stop.magazineNails;
        if (segments[k].kind == SegmentKind::Refill) stop.magazineNails = was.unit.magazineNails;
    }
    stop.magazineNails = std::max(0, stop.magazineNails);
    stop.tool = segments.empty() ? was.workcell.storage : segments[under].to;
    stop.set.resize(static_cast<size_t>(in.numTasks()) + 1);
    for (int t = 1; t <= in.numTasks(); ++t) stop.set[static_cast<size_t>(t)].assign(static_cast<size_t>(in.task(t).nails()), 0);
    for (const PhaseShot& shot : phaseShots(was))
        if (shot.segment <= under) stop.set[static_cast<size_t>(shot.task)][static_cast<size_t>(shot.nail)] = 1;
    return stop;
}

int ElementStop::nailsSet() const {
    int n = 0;
    for (const std::vector<char>& task : set) n += static_cast<int>(std::count(task.begin(), task.end(), 1));
    return n;
}

ElementPlan continueElementPlan(const ElementPlan& plan, const ElementDisruption& d, const PlanCallbacks& callbacks) {
    Stopwatch total;
    const ElementStop stop = elementStopAt(plan, d.phase, d.time);
    const PhasePlan& was = plan.phases[d.phase];
    const LineInstance& in = *was.instance;
    const int magazine = stop.magazineNails;
    const Point3 rest = stop.tool;
    std::vector<std::vector<char>> owed(stop.set.size());
    for (size_t t = 1; t < stop.set.size(); ++t)
        for (char done : stop.set[t]) owed[t].push_back(done ? 0 : 1);
    for (const auto& [task, nail] : d.failedNails) {
        if (task < 1 || task > in.numTasks() || nail < 0 || nail >= in.task(task).nails())
            throw InputError("failed nail " + std::to_string(nail) + " of task " + std::to_string(task) + " is not a nail of phase " + was.name);
        if (owed[static_cast<size_t>(task)][static_cast<size_t>(nail)])
            throw InputError("failed nail " + std::to_string(nail) + " of task " + std::to_string(task) + " of phase " + was.name + " was not shot by " +
                             std::to_string(d.time) + " s");
        owed[static_cast<size_t>(task)][static_cast<size_t>(nail)] = 1;
    }
    for (int task : d.cancelledTasks) {
        if (task < 1 || task > in.numTasks())
            throw InputError("cancelled task " + std::to_string(task) + " is not a task of phase " + was.name + " (1.." + std::to_string(in.numTasks()) + ")");
        std::fill(owed[static_cast<size_t>(task)].begin(), owed[static_cast<size_t>(task)].end(), 0);
    }
    // Each run of consecutive owed nails of a task is a task of the continued phase.
    PhasePlan next;
    next.name = was.name;
    next.unit = was.unit;
    next.turned = was.turned;
    next.workHeight = was.workHeight;
    next.stitch = was.stitch;
    next.startMagazine = std::max(0, magazine);
    next.laid = was.laid;
    next.workcell = was.workcell;
    next.workcell.tasks.clear();
    for (int t = 1; t <= in.numTasks(); ++t) {
        const std::vector<Point3>& nails = was.tasks[static_cast<size_t>(t - 1)].nails;
        for (int s = 0; s < in.task(t).nails();) {
            if (!owed[static_cast<size_t>(t)][static_cast<size_t>(s)]) {
                ++s;
                continue;
            }
            int e = s;
            while (e + 1 < in.task(t).nails() && owed[static_cast<size_t>(t)][static_cast<size_t>(e + 1)]) ++e;
            ElementTask run;
            run.what = was.tasks[static_cast<size_t>(t - 1)].what + (s == 0 && e == in.task(t).nails() - 1 ? "" : " nails " + std::to_string(s) + ".." + std::to_string(e));
            run.nails.assign(nails.begin() + s, nails.begin() + e + 1);
            addTaskEnds(next.workcell, run);
            next.tasks.push_back(std::move(run));
            s = e + 1;
        }
    }
    for (const ElementTask& added : d.addedTasks) {
        if (added.nails.empty()) throw InputError("an added line of phase " + was.name + " has no nails");
        addTaskEnds(next.workcell, added);
        next.tasks.push_back(added);
    }
    if (next.tasks.empty()) throw InputError("nothing is left to nail in phase " + was.name + " at " + std::to_string(d.time) + " s");
    next.workcell.boxes.insert(next.workcell.boxes.end(), d.addedBoxes.begin(), d.addedBoxes.end());
    next.workcell.validate();  // an added obstacle over an owed nail is named
    // Path costs from the phase's own: nodes at the same place keep their paths (re-checked).
    Stopwatch stage;
    std::vector<int> nodeOf{0};
    for (const WorkcellTask& t : next.workcell.tasks) {
        int found = -1;
        for (size_t k = 0; k < was.workcell.tasks.size() && found < 0; ++k)
            if (sameStitchPoint(was.workcell.tasks[k].position, t.position)) found = static_cast<int>(k) + 1;
        nodeOf.push_back(found);
    }
    const CostMapOptions costOptions = costMapOptions(plan.settings, callbacks);
    MatrixStart start;
    start.travelPoint = {rest.x, rest.y, next.workcell.travelHeight};
    IncrementalCostReport report;
    try {
        next.matrix.emplace(updatePathCosts(PreviousMatrix{*was.matrix, was.workcell, nullptr, nodeOf}, next.workcell, costOptions, start, report));
    } catch (const UnreachableTaskError& e) {
        throw InfeasibleError("phase " + was.name + ": no collision-free path reaches every owed line any more (" + std::string(e.what()) + ")");
    }
    next.origin = PassOrigin{rest, next.matrix->startPaths()};
    ElementPlan out;
    out.file = plan.file;
    out.elementName = plan.elementName;
    out.machine = plan.machine;
    out.settings = plan.settings;
    out.nailsBlocked = plan.nailsBlocked;
    out.seconds.costs += stage.seconds();
    completePhase(next, plan.settings, out.seconds);
    std::map<int, int> left{{next.unit.code, magazineLeft(next)}};
    out.phases.push_back(std::move(next));
    // The later phases again, each with what its unit's magazine now holds.
    for (size_t k = d.phase + 1; k < plan.phases.size(); ++k) {
        PhasePlan later = plan.phases[k];
        if (left.count(later.unit.code)) later.startMagazine = left[later.unit.code];
        completePhase(later, plan.settings, out.seconds);
        left[later.unit.code] = magazineLeft(later);
        out.phases.push_back(std::move(later));
    }
    out.seconds.total = total.seconds();
    return out;
}

}  // namespace gantryplan
