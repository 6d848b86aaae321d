#include "gantryplan/pipeline/ElementSimulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/core/Stopwatch.h"

namespace gantryplan {

namespace {

using Key = std::array<long long, 3>;  // a position in micrometres
Key keyOf(const Point3& p) { return {std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6)}; }

struct Shot {
    int task = 0;
    int nail = 0;  // along the task
    Point3 at;
};

// The shots of a phase's trajectory begun before `time`, each named by its task (the segment's
// node) and its nail (where it stands on the task's line; the k-th shot of a task whose nails lie
// at one place is its k-th nail).
std::vector<Shot> shotsBefore(const PhasePlan& phase, double time) {
    std::vector<Shot> out;
    std::map<int, int> perTask;
    for (const TrajectorySegment& s : phase.trajectory.segments()) {
        if (s.kind != SegmentKind::Nail || !(s.startTime < time)) continue;
        const std::vector<Point3>& nails = phase.tasks.at(static_cast<size_t>(s.node - 1)).nails;
        int nail = perTask[s.node]++;
        for (size_t k = 0; k < nails.size(); ++k)
            if (keyOf(nails[k]) == keyOf(s.from) && keyOf(nails.front()) != keyOf(nails.back())) nail = static_cast<int>(k);
        out.push_back({s.node, nail, s.from});
    }
    return out;
}

}  // namespace

ElementSimulationReport simulateElement(const ElementPlan& plan, std::uint64_t seed, int disruptions) {
    if (disruptions < 0) throw InputError("disruptions must not be negative");
    ElementSimulationReport r;
    Rng rng(seed);
    double seconds = 0;
    for (int k = 0; k < disruptions; ++k) {
        ElementDisruption d;
        d.phase = static_cast<size_t>(rng.uniformInt(0, static_cast<int>(plan.phases.size()) - 1));
        const PhasePlan& phase = plan.phases[d.phase];
        d.time = rng.uniformReal(0, phase.trajectory.duration());
        const std::vector<Shot> before = shotsBefore(phase, d.time);
        int failed = -1;
        if (!before.empty() && rng.bernoulli(0.5)) {
            failed = rng.uniformInt(0, static_cast<int>(before.size()) - 1);
            d.failedNails = {{before[static_cast<size_t>(failed)].task, before[static_cast<size_t>(failed)].nail}};
        }
        std::vector<char> touched(phase.tasks.size() + 1, 0);
        for (const Shot& s : before) touched[static_cast<size_t>(s.task)] = 1;
        if (rng.bernoulli(0.3)) {
            std::vector<int> fresh;
            for (int t = 1; t <= static_cast<int>(phase.tasks.size()); ++t)
                if (!touched[static_cast<size_t>(t)]) fresh.push_back(t);
            if (!fresh.empty()) d.cancelledTasks = {fresh[static_cast<size_t>(rng.uniformInt(0, static_cast<int>(fresh.size()) - 1))]};
        }
        ++r.disruptions;
        Stopwatch clock;
        ElementPlan continued;
        try {
            continued = continueElementPlan(plan, d);
        } catch (const InputError& e) {
            ++r.refused;
            continue;
        } catch (const Error& e) {
            ++r.invalidContinuations;
            r.problems.push_back("disruption " + std::to_string(k) + " (phase " + phase.name + ", " + std::to_string(d.time) + " s): " + e.what());
            continue;
        }
        const double took = clock.seconds();
        seconds += took, r.maxSeconds = std::max(r.maxSeconds, took);
        // Shots before (but the failed one) and after against the nails owed, as multisets.
        std::map<Key, long long> balance;
        for (size_t t = 0; t < phase.tasks.size(); ++t) {
            if (std::find(d.cancelledTasks.begin(), d.cancelledTasks.end(), static_cast<int>(t) + 1) != d.cancelledTasks.end()) continue;
            for (const Point3& n : phase.tasks[t].nails) ++balance[keyOf(n)], ++r.nailsOwed;
        }
        for (size_t s = 0; s < before.size(); ++s)
            if (static_cast<int>(s) != failed) --balance[keyOf(before[s].at)], ++r.nailsSet;
        const PhasePlan& rest = continued.phases.front();
        if (!rest.check.valid) ++r.invalidContinuations;
        for (const TrajectorySegment& s : rest.trajectory.segments())
            if (s.kind == SegmentKind::Nail) --balance[keyOf(s.from)], ++r.nailsSet;
        for (const auto& [where, owed] : balance) {
            if (owed > 0) r.nailsLost += owed;
            if (owed < 0) r.nailsDoubled -= owed;
        }
        if (continued.phases.size() != plan.phases.size() - d.phase)
            r.problems.push_back("disruption " + std::to_string(k) + ": the continuation has " + std::to_string(continued.phases.size()) + " phases");
        for (size_t q = 1; q < continued.phases.size(); ++q)
            if (continued.phases[q].instance->totalNails() != plan.phases[d.phase + q].instance->totalNails())
                r.problems.push_back("disruption " + std::to_string(k) + ": phase " + continued.phases[q].name + " nails another count");
    }
    const int ran = r.disruptions - r.refused - r.invalidContinuations;
    r.meanSeconds = ran > 0 ? seconds / ran : 0.0;
    return r;
}

}  // namespace gantryplan
