#include "gantryplan/pipeline/Simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/pipeline/DataPaths.h"

namespace gantryplan {

void SimulationSettings::validate() const {
    if (jobs < 1) throw InputError("jobs must be at least 1");
    if (disruptions < 0) throw InputError("disruptions must not be negative");
    if (!family.empty() && family != "all") parseWorkcellFamily(family);
    if (tasks < 0) throw InputError("tasks must not be negative");
    for (double share : {obstacleShare, jamShare, countShare, cancelShare, addShare})
        if (!(share >= 0) || !std::isfinite(share)) throw InputError("disruption shares must be zero or positive");
    if (obstacleShare + jamShare + countShare + cancelShare + addShare <= 0) throw InputError("some disruption must have a positive share");
    replan.validate();
}

namespace {
std::string describe(const Point3& p) {
    std::ostringstream s;
    s.precision(3);
    s << std::fixed << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return s.str();
}

// What the simulator itself knows of the job: every nail that holds, the magazine, what is
// cancelled. It never reads a plan's bookkeeping, only the segments the tool executes.
struct Ledger {
    std::vector<int> demand, set;
    std::vector<char> cancelled;
    int magazine = 0;
    int capacity = 0;
};

class JobSimulation {
public:
    JobSimulation(const SimulationSettings& settings, int job, SimulationReport& report, const Replanner& replanner,
                  const std::function<void(const SimulationEvent&)>& onEvent)
        : settings_(settings), job_(job), report_(report), replanner_(replanner), onEvent_(onEvent), rng_(settings.seed, 0x5100 + job) {}

    void run(Plan plan, int disruptions) {
        ledger_.capacity = plan.workcell.capacityNails;
        ledger_.magazine = plan.workcell.capacityNails;
        for (const TaskProgress& t : plan.origin.state.tasks) {
            ledger_.demand.push_back(t.demandNails);
            ledger_.set.push_back(0);
            ledger_.cancelled.push_back(0);
        }
        // Draws that find nothing to disrupt (no nail to jam, no room for a box) are not counted.
        int done = 0;
        for (int draw = 0; done < disruptions && draw < 4 * disruptions + 8; ++draw) {
            const double duration = plan.trajectory.duration();
            if (duration <= 0) break;
            const int left = disruptions - done;
            // Time only runs forward: after a refused disruption the same plan runs on.
            const double from = executedPlan_ == plan.id ? std::max(0.0, executedUntil_) : 0.0;
            double t = std::min(duration, from + (duration - from) * rng_.uniformReal(0.2, 1.8) / (left + 1));
            if (rng_.bernoulli(0.1)) {  // now and then right at an event: a shot about to fire
                std::vector<double> events;
                for (double e : planEventTimes(plan))
                    if (e >= from) events.push_back(e);
                if (!events.empty()) t = events[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(events.size()) - 1))];
            }
            const int before = report_.disruptions;
            auto next = disrupt(plan, t);
            done += report_.disruptions - before;
            if (stopped_) return;
            if (next) plan = std::move(*next);
        }
        execute(plan, plan.trajectory.duration() + 1.0);
        // The end of the job: every owed nail set exactly once, the tool back at the storage.
        for (size_t k = 0; k < ledger_.demand.size(); ++k) {
            const int id = static_cast<int>(k) + 1;
            report_.nailsOwed += ledger_.cancelled[k] ? 0 : ledger_.demand[k];
            report_.nailsSet += ledger_.set[k];
            if (ledger_.set[k] > ledger_.demand[k]) {
                report_.nailsDoubled += ledger_.set[k] - ledger_.demand[k];
                problem("task " + std::to_string(id) + " got " + std::to_string(ledger_.set[k]) + " nails, it needs " + std::to_string(ledger_.demand[k]));
            } else if (!ledger_.cancelled[k] && ledger_.set[k] < ledger_.demand[k]) {
                report_.nailsLost += ledger_.demand[k] - ledger_.set[k];
                problem("task " + std::to_string(id) + " got " + std::to_string(ledger_.set[k]) + " nails, it needs " + std::to_string(ledger_.demand[k]));
            }
        }
        if (euclideanDistance(plan.trajectory.endPosition(), plan.workcell.storage) > 1e-9) problem("the tool does not end at the storage");
    }

private:
    void problem(const std::string& what) { report_.problems.push_back("job " + std::to_string(job_) + ": " + what); }

    // Runs `plan` up to `until` (from its start), as the line would: every shot takes a nail.
    void execute(const Plan& plan, double until) {
        if (executedPlan_ != plan.id) executedPlan_ = plan.id, executedUntil_ = -1;
        for (const TrajectorySegment& s : plan.trajectory.segments()) {
            if (s.startTime + s.duration <= executedUntil_ + 1e-12) continue;  // run already
            if (s.startTime + s.duration > until + 1e-12) break;
            if (s.kind == SegmentKind::Refill) ledger_.magazine = ledger_.capacity;
            if (s.kind != SegmentKind::Nail) continue;
            const int id = plan.origin.taskIds.at(static_cast<size_t>(s.node));
            if (ledger_.magazine <= 0) {
                ++report_.emptyMagazineShots;
                problem("a shot at task " + std::to_string(id) + " with an empty magazine");
            }
            --ledger_.magazine;
            if (id <= 0 || ledger_.cancelled.at(static_cast<size_t>(id - 1))) problem("a shot at task " + std::to_string(id) + ", which is not owed");
            else ++ledger_.set[static_cast<size_t>(id - 1)];
        }
        executedUntil_ = std::max(executedUntil_, until);
    }

    int owed(size_t k) const { return ledger_.cancelled[k] ? 0 : ledger_.demand[k] - ledger_.set[k]; }

    // A box set down somewhere near the work, clear of the tool, the storage and every task still
    // owed nails (a worker does not put a stack on a connection that still has to be nailed).
    std::optional<BoxObstacle> dropObstacle(const Plan& plan, const ExecutionState& state) {
        const Workcell& w = plan.workcell;
        double x0 = w.storage.x, y0 = w.storage.y, x1 = x0, y1 = y0;
        for (const TaskProgress& t : state.tasks)
            x0 = std::min(x0, t.position.x), y0 = std::min(y0, t.position.y), x1 = std::max(x1, t.position.x), y1 = std::max(y1, t.position.y);
        const double hx = w.tool.halfExtentX() + 0.06, hy = w.tool.halfExtentY() + 0.06;
        auto clearOf = [&](const BoxObstacle& b, const Point3& p, double z0, double z1) {
            return b.max.x <= p.x - hx || b.min.x >= p.x + hx || b.max.y <= p.y - hy || b.min.y >= p.y + hy || b.max.z <= z0 || b.min.z >= z1;
        };
        for (int attempt = 0; attempt < 60; ++attempt) {
            const double sx = rng_.uniformReal(0.15, 0.5), sy = rng_.uniformReal(0.15, 0.5);
            const double cx = rng_.uniformReal(x0 - 0.3, x1 + 0.3), cy = rng_.uniformReal(y0 - 0.3, y1 + 0.3);
            const bool low = rng_.bernoulli(0.2);  // passed over at travel height
            const double top = low ? rng_.uniformReal(w.workspaceMin.z + 0.05, w.travelHeight - 0.05)
                                   : rng_.uniformReal(w.travelHeight + 0.05, w.travelHeight + w.tool.height + 0.3);
            BoxObstacle b{{std::max(w.workspaceMin.x, cx - sx / 2), std::max(w.workspaceMin.y, cy - sy / 2), w.workspaceMin.z},
                          {std::min(w.workspaceMax.x, cx + sx / 2), std::min(w.workspaceMax.y, cy + sy / 2), std::min(top, w.workspaceMax.z)},
                          "dropped " + std::to_string(report_.disruptions + 1)};
            if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z)) continue;
            bool ok = clearOf(b, state.tool.position, state.tool.position.z - 0.06, state.tool.position.z + w.tool.height + 0.06) &&
                      clearOf(b, w.storage, -1e9, 1e9);
            for (size_t k = 0; k < state.tasks.size() && ok; ++k)
                if (state.tasks[k].owedNails > 0) ok = clearOf(b, state.tasks[k].position, -1e9, 1e9);
            if (ok) return b;
        }
        return std::nullopt;
    }

    // Disrupts `plan` at `time`, continues it; the continuation, or nothing when it was refused.
    std::optional<Plan> disrupt(const Plan& plan, double time) {
        execute(plan, time);
        ExecutionState state = executionStateAt(plan, time);
        // The state the line reports must be the simulator's own count.
        if (state.magazineNails != ledger_.magazine)
            problem("the state's magazine " + std::to_string(state.magazineNails) + " is not the simulator's " + std::to_string(ledger_.magazine));
        for (size_t k = 0; k < state.tasks.size(); ++k)
            if (state.tasks[k].owedNails != owed(k) || state.tasks[k].doneNails != ledger_.set[k])
                problem("the state owes " + std::to_string(state.tasks[k].owedNails) + " nails to task " + std::to_string(k + 1) +
                        ", the simulator " + std::to_string(owed(k)));
        const Point3 velocity = state.tool.velocity;
        if (rng_.bernoulli(0.1)) state.tool.planTime.reset();  // now and then only where the tool is

        SimulationEvent event;
        event.job = job_;
        event.time = time;
        WorldChange change;
        Ledger committed = ledger_;  // what the ledger becomes when the replan accepts
        const double total = settings_.obstacleShare + settings_.jamShare + settings_.countShare + settings_.cancelShare + settings_.addShare;
        double pick = rng_.uniformReal(0, total);
        auto choose = [&](double share) { return (pick -= share) < 0; };
        std::vector<size_t> owedTasks, nailed;
        for (size_t k = 0; k < state.tasks.size(); ++k) {
            if (state.tasks[k].owedNails > 0) owedTasks.push_back(k);
            if (state.tasks[k].doneNails > 0 && state.tasks[k].status != TaskStatus::Cancelled) nailed.push_back(k);
        }
        if (choose(settings_.obstacleShare)) {
            event.kind = "obstacle";
            const auto box = dropObstacle(plan, state);
            if (!box) return std::nullopt;
            change.addBoxes.push_back(*box);
            event.what = "box " + describe(box->min) + " to " + describe(box->max);
        } else if (choose(settings_.jamShare)) {
            event.kind = "jam";
            // A jam is found where the tool can still go back: a task an obstacle has covered since
            // it was nailed cannot be nailed again (the replan would rightly refuse it).
            std::vector<size_t> open;
            Workcell probe = plan.workcell;
            for (size_t k : nailed) {
                probe.tasks = {WorkcellTask{state.tasks[k].position, 1}};
                try {
                    probe.requireFreeDescents();
                    open.push_back(k);
                } catch (const InputError&) {
                }
            }
            if (open.empty()) return std::nullopt;
            // The task being nailed, or the last one nailed: its last shots did not hold.
            size_t k = open[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(open.size()) - 1))];
            const TrajectorySegment* now = nullptr;
            for (const TrajectorySegment& s : plan.trajectory.segments())
                if (s.kind == SegmentKind::Nail && s.startTime <= time) now = &s;
            if (now) {
                const size_t recent = static_cast<size_t>(plan.origin.taskIds.at(static_cast<size_t>(now->node)) - 1);
                if (state.tasks[recent].doneNails > 0 && state.tasks[recent].status != TaskStatus::Cancelled &&
                    std::find(open.begin(), open.end(), recent) != open.end())
                    k = recent;
            }
            TaskProgress& t = state.tasks[k];
            const int failed = rng_.uniformInt(1, std::min(3, t.doneNails));
            t.doneNails -= failed;
            t.owedNails += failed;
            t.status = t.doneNails == 0 ? TaskStatus::Pending : TaskStatus::Partial;
            committed.set[k] -= failed;
            event.what = "task " + std::to_string(t.task) + ": " + std::to_string(failed) + " nails did not hold";
        } else if (choose(settings_.countShare)) {
            event.kind = "count";
            int reading = state.magazineNails;
            for (int attempt = 0; attempt < 10 && reading == state.magazineNails; ++attempt)
                reading = std::clamp(state.magazineNails + rng_.uniformInt(-4, 4), 0, ledger_.capacity);
            if (reading == state.magazineNails) return std::nullopt;
            event.what = "magazine holds " + std::to_string(reading) + " nails, not " + std::to_string(state.magazineNails);
            state.magazineNails = reading;
            committed.magazine = reading;
        } else if (choose(settings_.cancelShare)) {
            event.kind = "cancel";
            if (owedTasks.empty()) return std::nullopt;
            const size_t k = owedTasks[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(owedTasks.size()) - 1))];
            state.tasks[k].status = TaskStatus::Cancelled;
            state.tasks[k].owedNails = 0;
            committed.cancelled[k] = 1;
            event.what = "task " + std::to_string(k + 1) + " cancelled";
        } else {
            event.kind = "add";
            const Workcell& w = plan.workcell;
            double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300, z = 0;
            for (const TaskProgress& t : state.tasks)
                x0 = std::min(x0, t.position.x), y0 = std::min(y0, t.position.y), x1 = std::max(x1, t.position.x),
                y1 = std::max(y1, t.position.y), z = t.position.z;
            TaskProgress added;
            added.task = static_cast<int>(state.tasks.size()) + 1;
            added.status = TaskStatus::Added;
            added.demandNails = added.owedNails = rng_.uniformInt(4, 10);
            added.position = Point3{std::clamp(rng_.uniformReal(x0, x1), w.workspaceMin.x, w.workspaceMax.x),
                                    std::clamp(rng_.uniformReal(y0, y1), w.workspaceMin.y, w.workspaceMax.y), z};
            state.tasks.push_back(added);
            committed.demand.push_back(added.demandNails);
            committed.set.push_back(0);
            committed.cancelled.push_back(0);
            event.what = "task " + std::to_string(added.task) + " added: " + std::to_string(added.demandNails) + " nails at " + describe(added.position);
        }
        ++report_.disruptions;
        std::optional<Plan> next;
        try {
            next = replanner_.continuePlan(plan, state, change);
        } catch (const InfeasibleError& e) {
            // A jam where the tool can no longer go back (an obstacle set down since covers the
            // task or closes every way to it, at the map's resolution) has no continuation: such
            // a draw is not a disruption the line could recover from, so it is not drawn (like a
            // draw that finds nothing to disrupt) and the ledger stays as it was.
            if (event.kind == "jam") {
                --report_.disruptions;
                return std::nullopt;
            }
            // A refused continuation: the obstacle is taken away again, the added task not taken on.
            event.refused = true;
            event.why = e.what();
            ++report_.refused;
            if (event.kind != "obstacle" && event.kind != "add") problem("a " + event.kind + " was refused: " + e.what());
            if (event.kind != "obstacle" && event.kind != "add") ledger_ = committed;
        } catch (const Error& e) {
            problem(event.kind + " at " + std::to_string(time) + " s: " + toString(e.category()) + " error: " + e.what());
            if (e.category() == ErrorCategory::Internal) ++report_.invalidContinuations;
            stopped_ = true;
        }
        if (!next) {
            report_.events.push_back(event);
            if (onEvent_) onEvent_(event);
            return std::nullopt;
        }
        ledger_ = committed;
        ++report_.replans;
        event.replanSeconds = next->replan->seconds.total;
        event.replannedShare = next->replan->paths.replannedShare();
        check(plan, time, velocity, *next, event);
        report_.events.push_back(event);
        if (onEvent_) onEvent_(event);
        return next;
    }

    // The continuation on its own: valid against its world, starting where and how the tool
    // moves, owing exactly what the simulator counts, with the magazine the simulator counts.
    void check(const Plan& plan, double time, const Point3& velocity, const Plan& next, const SimulationEvent& event) {
        const std::string at = event.kind + " at " + std::to_string(time) + " s: ";
        const auto map = buildOccupancyMap(next.workcell);
        const ToolCollisionChecker realTool = clearanceChecker(map, next.workcell, next.settings);
        const TrajectoryCheck c = validateTrajectory(next.trajectory, realTool, next.settings.stitch.limits, next.settings.validationStep, velocity);
        if (!c.valid) {
            ++report_.invalidContinuations;
            if (c.problem.find("collides") != std::string::npos) ++report_.collisions;
            if (c.problem.find("limit") != std::string::npos) ++report_.limitViolations;
            problem(at + "the continuation fails validation: " + c.problem);
        }
        if (euclideanDistance(next.trajectory.startPosition(), plan.trajectory.stateAt(time).position) > 1e-9)
            problem(at + "the continuation does not start where the tool is");
        std::vector<int> delivered(ledger_.demand.size(), 0);
        for (const Tour& tour : next.result.solution.tours)
            for (const Visit& v : tour.visits) {
                const int id = next.origin.taskIds.at(static_cast<size_t>(v.task));
                if (id > 0) delivered.at(static_cast<size_t>(id - 1)) += v.nails;
            }
        for (size_t k = 0; k < delivered.size(); ++k)
            if (delivered[k] != owed(k))
                problem(at + "the continuation sets " + std::to_string(delivered[k]) + " nails at task " + std::to_string(k + 1) +
                        ", the simulator counts " + std::to_string(owed(k)) + " owed");
        if (next.instance.firstTourCapacity() != ledger_.magazine)
            problem(at + "the continuation starts with " + std::to_string(next.instance.firstTourCapacity()) + " nails, the magazine holds " +
                    std::to_string(ledger_.magazine));
        if (!next.replan || next.replan->fromPlan != plan.id) problem(at + "the continuation does not name the plan it continues");
    }

    const SimulationSettings& settings_;
    int job_;
    SimulationReport& report_;
    const Replanner& replanner_;
    const std::function<void(const SimulationEvent&)>& onEvent_;
    Rng rng_;
    Ledger ledger_;
    bool stopped_ = false;
    std::string executedPlan_;   // the plan the line runs, and how far it has run
    double executedUntil_ = -1;
};

Workcell jobWorkcell(const SimulationSettings& s, int job) {
    if (!s.scenarios.empty()) return readWorkcellFile(s.scenarios[static_cast<size_t>(job) % s.scenarios.size()]);
    if (s.family.empty()) return readWorkcellFile(defaultScenarioFile());
    const std::vector<WorkcellFamily> cluttered{WorkcellFamily::Mixed, WorkcellFamily::Clamps, WorkcellFamily::Beams, WorkcellFamily::Stacks,
                                                WorkcellFamily::Columns};
    const WorkcellFamily family = s.family == "all" ? cluttered[static_cast<size_t>(job) % cluttered.size()] : parseWorkcellFamily(s.family);
    WorkcellRules rules;
    if (s.tasks > 0) rules.frame = sizeForTaskCount(FrameRules{}, s.tasks).rules;
    return WorkcellGenerator(rules).generate(family, s.seed, job);
}
}  // namespace

SimulationReport simulate(const SimulationSettings& settings, const std::function<void(const SimulationEvent&)>& onEvent) {
    settings.validate();
    SimulationReport report;
    const Replanner replanner(settings.replan);
    for (int job = 0; job < settings.jobs; ++job) {
        Workcell w = jobWorkcell(settings, job);
        PlanSettings ps;
        if (settings.machine) applyMachine(*settings.machine, w, ps);
        ps.costs = settings.costs;
        ps.cache = settings.cache;
        ps.solver = settings.planSolver;
        ps.seed = settings.seed + static_cast<std::uint64_t>(job);
        ps.threads = settings.replan.threads;
        ps.model = settings.replan.model;
        ps.motion = settings.motion;
        Plan plan = planWorkcell(w, ps);
        const int disruptions = settings.disruptions / settings.jobs + (job < settings.disruptions % settings.jobs ? 1 : 0);
        JobSimulation(settings, job, report, replanner, onEvent).run(std::move(plan), disruptions);
        ++report.jobs;
    }
    double seconds = 0, share = 0;
    for (const SimulationEvent& e : report.events)
        if (!e.refused && e.replanSeconds > 0) {
            seconds += e.replanSeconds, share += e.replannedShare;
            report.maxReplanSeconds = std::max(report.maxReplanSeconds, e.replanSeconds);
        }
    if (report.replans) report.meanReplanSeconds = seconds / report.replans, report.meanReplannedShare = share / report.replans;
    return report;
}

}  // namespace gantryplan
