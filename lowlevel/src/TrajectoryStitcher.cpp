#include "gantryplan/lowlevel/TrajectoryStitcher.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gantryplan/core/Error.h"

namespace gantryplan {

bool sameStitchPoint(const Point3& a, const Point3& b) {
    return std::abs(a.x - b.x) < 1e-6 && std::abs(a.y - b.y) < 1e-6 && std::abs(a.z - b.z) < 1e-6;
}

void appendDescent(Trajectory& trajectory, const Point3& work, int node, int tour, const StitchSettings& settings) {
    const double standoffZ = work.z + settings.approachStandoff;
    if (trajectory.endPosition().z > standoffZ)
        trajectory.appendMove(SegmentKind::Approach, node, tour, Point3{work.x, work.y, standoffZ}, settings.limits, 0);
    trajectory.appendMove(SegmentKind::Approach, node, tour, work, settings.limits, settings.approachSpeed);
}

namespace {
bool near(const Point3& a, const Point3& b) { return sameStitchPoint(a, b); }
}  // namespace

void StitchSettings::validate() const {
    limits.validate();
    if (!(approachSpeed > 0) || !std::isfinite(approachSpeed)) throw InputError("approach speed must be positive");
    if (!(nailSeconds >= 0) || !(refillSeconds >= 0)) throw InputError("dwell times must not be negative");
    if (!(approachStandoff >= 0) || !std::isfinite(approachStandoff)) throw InputError("approach standoff must not be negative");
}

void StitchSettings::validateFor(const Workcell& w) const {
    validate();
    // The feed starts `approachStandoff` above the work: above the travel height it would start
    // where no move goes, so the setting could not mean what it says.
    for (int node = 0; node <= static_cast<int>(w.tasks.size()); ++node) {
        const double z = node == 0 ? w.storage.z : w.tasks[static_cast<size_t>(node - 1)].position.z;
        if (z + approachStandoff > w.travelHeight + 1e-9)
            throw InputError("approach standoff " + std::to_string(approachStandoff) + " m reaches above the travel height " +
                             std::to_string(w.travelHeight) + " m of " + w.describe() + " (" + (node == 0 ? std::string("the storage") : "task " + std::to_string(node)) +
                             " at z " + std::to_string(z) + " m): at most " + std::to_string(std::max(0.0, w.travelHeight - z)) + " m");
    }
}

Trajectory stitchTrajectory(const Workcell& w, const std::vector<std::vector<StitchStop>>& tours,
                            const std::vector<std::vector<std::vector<Point3>>>& paths, const StitchSettings& settings,
                            const StitchOrigin* origin) {
    settings.validateFor(w);
    const int nodes = static_cast<int>(w.tasks.size()) + 1;
    if (static_cast<int>(paths.size()) != nodes) throw InputError("path table does not match the workcell's tasks");
    if (origin && static_cast<int>(origin->pathsFromStart.size()) != nodes)
        throw InputError("the start's paths do not match the workcell's tasks");
    if (origin && tours.empty()) throw InputError("a continued plan needs its first tour (the way to the storage)");
    auto workPoint = [&](int node) { return node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position; };
    Trajectory trajectory = origin ? origin->leadIn : Trajectory(w.storage);
    const AxisLimits& limits = settings.limits;
    auto descend = [&](int node, int tour) { appendDescent(trajectory, workPoint(node), node, tour, settings); };
    auto follow = [&](const std::vector<Point3>& path, int to, int tour) {
        for (size_t k = 1; k < path.size(); ++k) trajectory.appendMove(SegmentKind::Travel, to, tour, path[k], limits, 0);
    };
    auto travel = [&](int from, int to, int tour) {
        const std::vector<Point3>& path = paths[static_cast<size_t>(from)].at(static_cast<size_t>(to));
        if (from == to) return;
        if (path.size() < 2 || !near(path.front(), w.travelPoint(from)) || !near(path.back(), w.travelPoint(to)))
            throw InputError("no cached path from node " + std::to_string(from) + " to node " + std::to_string(to));
        follow(path, to, tour);
    };
    // A continued plan's first tour: from rest up to travel height (or straight down when the
    // tool works next right below where it rests) and along the start's path to its first node.
    auto leaveTheStart = [&](int to, bool descendsThere) {
        const Point3 rest = trajectory.endPosition();
        const Point3 above{rest.x, rest.y, w.travelHeight};
        const std::vector<Point3>& path = origin->pathsFromStart[static_cast<size_t>(to)];
        if (path.empty() || !near(path.front(), above) || !near(path.back(), w.travelPoint(to)))
            throw InputError("no path from the start to node " + std::to_string(to));
        const Point3 work = workPoint(to);
        const bool rightBelow = descendsThere && path.size() == 1 && std::abs(rest.x - work.x) < 1e-9 &&
                                std::abs(rest.y - work.y) < 1e-9 && rest.z <= w.travelHeight + 1e-9 && rest.z >= work.z - 1e-9;
        if (rightBelow) return;
        trajectory.appendMove(SegmentKind::Retract, to, 0, above, limits, 0);
        follow(path, to, 0);
    };
    for (size_t t = 0; t < tours.size(); ++t) {
        const int tour = static_cast<int>(t);
        const bool fromStart = origin && t == 0;
        trajectory.serveStop(-1);
        if (t > 0) trajectory.appendDwell(SegmentKind::Refill, 0, tour, settings.refillSeconds);
        if (!fromStart) trajectory.appendMove(SegmentKind::Retract, 0, tour, w.travelPoint(0), limits, 0);
        int at = 0;
        for (const StitchStop& stop : tours[t]) {
            trajectory.serveStop(static_cast<int>(&stop - tours[t].data()));
            if (stop.node < 1 || stop.node >= nodes) throw InputError("stop at unknown task " + std::to_string(stop.node));
            if (stop.nails < 0) throw InputError("negative nail count at task " + std::to_string(stop.node));
            if (fromStart && &stop == &tours[t].front()) leaveTheStart(stop.node, stop.nails > 0);
            else travel(at, stop.node, tour);
            at = stop.node;
            if (stop.nails == 0) continue;
            descend(at, tour);
            for (int n = 0; n < stop.nails; ++n) trajectory.appendDwell(SegmentKind::Nail, at, tour, settings.nailSeconds);
            trajectory.appendMove(SegmentKind::Retract, at, tour, w.travelPoint(at), limits, 0);
        }
        trajectory.serveStop(-1);
        if (fromStart && tours[t].empty()) leaveTheStart(0, true);
        else travel(at, 0, tour);
        descend(0, tour);
    }
    return trajectory;
}

Trajectory stitchMoves(const Workcell& w, const std::vector<std::vector<StitchStop>>& tours,
                       const std::vector<std::vector<NodeMove>>& moves, const StitchSettings& settings, double blendTolerance,
                       const StitchOrigin* origin) {
    settings.validateFor(w);
    const int nodes = static_cast<int>(w.tasks.size()) + 1;
    if (static_cast<int>(moves.size()) != nodes) throw InputError("move table does not match the workcell's tasks");
    auto workPoint = [&](int node) { return node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position; };
    auto standoff = [&](int node) { return moves[static_cast<size_t>(node)].at(static_cast<size_t>(node)).waypoints.at(0); };
    const AxisLimits& limits = settings.limits;
    if (origin && static_cast<int>(origin->movesFromStart.size()) != nodes) throw InputError("the start's moves do not match the workcell's tasks");
    Trajectory trajectory = origin ? origin->leadIn : Trajectory(w.storage);
    // from -1: the continued plan's first move, from where the lead-in rests. A tool resting right
    // below the standoff point (MoveTable::startMoves: a single waypoint there) descends from where
    // it is when it works there, and else first rises to the standoff point.
    auto move = [&](int from, int to, int tour, bool descendsThere) {
        if (from < 0) {
            const NodeMove& m = origin->movesFromStart[static_cast<size_t>(to)];
            const bool rightBelow = m.waypoints.size() == 1 && near(m.waypoints.front(), trajectory.endPosition());
            if (m.waypoints.empty() || !near(m.waypoints.front(), trajectory.endPosition()) ||
                (!rightBelow && !near(m.waypoints.back(), standoff(to))))
                throw InputError("no move from the start to node " + std::to_string(to));
            if (rightBelow && !descendsThere) trajectory.appendMove(SegmentKind::Retract, to, tour, standoff(to), limits, 0);
            if (m.waypoints.size() >= 2)
                trajectory.appendBlendedMove(SegmentKind::Travel, to, tour, blendPolyline(m.waypoints, m.cornerTolerance, limits), blendTolerance);
            return;
        }
        if (from == to) return;
        const NodeMove& m = moves[static_cast<size_t>(from)].at(static_cast<size_t>(to));
        if (m.waypoints.size() < 2 || !near(m.waypoints.front(), standoff(from)) || !near(m.waypoints.back(), standoff(to)))
            throw InputError("no move from node " + std::to_string(from) + " to node " + std::to_string(to));
        trajectory.appendBlendedMove(SegmentKind::Travel, to, tour, blendPolyline(m.waypoints, m.cornerTolerance, limits), blendTolerance);
    };
    for (size_t t = 0; t < tours.size(); ++t) {
        const int tour = static_cast<int>(t);
        trajectory.serveStop(-1);
        const bool continued = origin && t == 0;  // no refill: the magazine holds what the state says
        if (!continued) {
            if (t > 0) trajectory.appendDwell(SegmentKind::Refill, 0, tour, settings.refillSeconds);
            trajectory.appendMove(SegmentKind::Retract, 0, tour, standoff(0), limits, 0);
        }
        int at = continued ? -1 : 0;
        for (const StitchStop& stop : tours[t]) {
            trajectory.serveStop(static_cast<int>(&stop - tours[t].data()));
            if (stop.node < 1 || stop.node >= nodes) throw InputError("stop at unknown task " + std::to_string(stop.node));
            if (stop.nails < 0) throw InputError("negative nail count at task " + std::to_string(stop.node));
            move(at, stop.node, tour, stop.nails > 0);
            at = stop.node;
            if (stop.nails == 0) continue;
            trajectory.appendMove(SegmentKind::Approach, at, tour, workPoint(at), limits, settings.approachSpeed);
            for (int n = 0; n < stop.nails; ++n) trajectory.appendDwell(SegmentKind::Nail, at, tour, settings.nailSeconds);
            trajectory.appendMove(SegmentKind::Retract, at, tour, standoff(at), limits, 0);
        }
        trajectory.serveStop(-1);
        move(at, 0, tour, true);
        trajectory.appendMove(SegmentKind::Approach, 0, tour, w.storage, limits, settings.approachSpeed);
    }
    return trajectory;
}

}  // namespace gantryplan
