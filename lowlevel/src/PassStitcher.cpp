#include "gantryplan/lowlevel/PassStitcher.h"

#include <cmath>
#include <string>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
bool near(const Point3& a, const Point3& b) { return sameStitchPoint(a, b); }
}  // namespace

Trajectory stitchPasses(const Workcell& w, const std::vector<PassTour>& tours, const std::vector<std::vector<std::vector<Point3>>>& paths,
                        const StitchSettings& settings, double feedSpeed, const PassOrigin* origin) {
    settings.validateFor(w);
    if (!(feedSpeed > 0) || !std::isfinite(feedSpeed)) throw InputError("the feed along a line must be a positive speed");
    const int nodes = static_cast<int>(w.tasks.size()) + 1;
    if (static_cast<int>(paths.size()) != nodes) throw InputError("path table does not match the workcell's tasks");
    auto workPoint = [&](int node) { return node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position; };
    auto requireNode = [&](int node) {
        if (node < 0 || node >= nodes) throw InputError("a leg names node " + std::to_string(node) + "; the workcell has 0.." + std::to_string(nodes - 1));
    };
    const AxisLimits& limits = settings.limits;
    if (origin && static_cast<int>(origin->pathsFromStart.size()) != nodes) throw InputError("the start's paths do not match the workcell's tasks");
    Trajectory trajectory(origin ? origin->rest : w.storage);
    bool up = false;  // at the point above `at`, else at a work point on a line (or the storage)
    int at = 0;
    bool atOrigin = origin != nullptr;  // at rest where a continued phase begins
    auto along = [&](const std::vector<Point3>& way, int node, int tour) {
        for (const Point3& p : way) trajectory.appendMove(SegmentKind::Pass, node, tour, p, limits, feedSpeed);
    };
    auto leg = [&](const PassLeg& l, int node, int tour) {
        if (l.alongOneLine) {
            if (up) throw InputError("a leg along a line starts above it");
            along(l.on, node, tour);
            return;
        }
        requireNode(l.toNode);
        if (l.fromNode == -1) {
            // From where a continued phase begins: up from the rest point, along the start's path.
            if (!atOrigin) throw InputError("a leg from the start where the tool is not at it");
            const Point3 rest = trajectory.endPosition(), above{rest.x, rest.y, w.travelHeight};
            const std::vector<Point3>& path = origin->pathsFromStart[static_cast<size_t>(l.toNode)];
            if (path.empty() || !near(path.front(), above) || !near(path.back(), w.travelPoint(l.toNode)))
                throw InputError("no path from the start to node " + std::to_string(l.toNode));
            trajectory.appendMove(SegmentKind::Retract, node, tour, above, limits, 0);
            for (size_t k = 1; k < path.size(); ++k) trajectory.appendMove(SegmentKind::Travel, node, tour, path[k], limits, 0);
            appendDescent(trajectory, workPoint(l.toNode), node, tour, settings);
            up = false, at = l.toNode, atOrigin = false;
            along(l.on, node, tour);
            return;
        }
        requireNode(l.fromNode);
        if (!up) {
            along(l.off, node, tour);
            if (!near(trajectory.endPosition(), workPoint(l.fromNode)))
                throw InputError("a leg leaves its line away from node " + std::to_string(l.fromNode) + "'s work point");
            trajectory.appendMove(SegmentKind::Retract, node, tour, w.travelPoint(l.fromNode), limits, 0);
        } else if (l.fromNode != at) {
            throw InputError("a leg starts at node " + std::to_string(l.fromNode) + " but the tool is above node " + std::to_string(at));
        }
        if (l.fromNode != l.toNode) {
            const std::vector<Point3>& path = paths[static_cast<size_t>(l.fromNode)].at(static_cast<size_t>(l.toNode));
            if (path.size() < 2 || !near(path.front(), w.travelPoint(l.fromNode)) || !near(path.back(), w.travelPoint(l.toNode)))
                throw InputError("no cached path from node " + std::to_string(l.fromNode) + " to node " + std::to_string(l.toNode));
            for (size_t k = 1; k < path.size(); ++k) trajectory.appendMove(SegmentKind::Travel, node, tour, path[k], limits, 0);
        }
        appendDescent(trajectory, workPoint(l.toNode), node, tour, settings);
        up = false, at = l.toNode;
        along(l.on, node, tour);
    };
    for (size_t t = 0; t < tours.size(); ++t) {
        const int tour = static_cast<int>(t);
        trajectory.serveStop(-1);
        // An empty first tour: the tool, at rest at the storage, refills before the next (from an
        // origin it goes there first).
        if (tours[t].stops.empty() && t == 0 && !origin) continue;
        if (!(origin && t == 0)) {
            if (t > 0) trajectory.appendDwell(SegmentKind::Refill, 0, tour, settings.refillSeconds);
            trajectory.appendMove(SegmentKind::Retract, 0, tour, w.travelPoint(0), limits, 0);
            up = true, at = 0;
        }
        for (size_t k = 0; k < tours[t].stops.size(); ++k) {
            const PassStop& stop = tours[t].stops[k];
            trajectory.serveStop(static_cast<int>(k));
            leg(stop.leg, stop.node, tour);
            for (const Point3& nail : stop.nails) {
                trajectory.appendMove(SegmentKind::Pass, stop.node, tour, nail, limits, feedSpeed);
                trajectory.appendDwell(SegmentKind::Nail, stop.node, tour, settings.nailSeconds);
            }
        }
        trajectory.serveStop(-1);
        if (tours[t].home.toNode != 0 || !tours[t].home.on.empty()) throw InputError("a tour's last leg does not end at the storage");
        leg(tours[t].home, 0, tour);
    }
    return trajectory;
}

}  // namespace gantryplan
