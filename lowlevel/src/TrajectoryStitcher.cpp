#include "lowlevel/TrajectoryStitcher.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include "core/Error.h"

namespace gantryplan {

namespace {
bool near(const Point3& a, const Point3& b) {
    return std::abs(a.x - b.x) < 1e-6 && std::abs(a.y - b.y) < 1e-6 && std::abs(a.z - b.z) < 1e-6;
}
}  // namespace

void StitchSettings::validate() const {
    limits.validate();
    if (!(approachSpeed > 0) || !std::isfinite(approachSpeed)) throw InputError("approach speed must be positive");
    if (!(nailSeconds >= 0) || !(refillSeconds >= 0)) throw InputError("dwell times must not be negative");
    if (!(approachStandoff >= 0) || !std::isfinite(approachStandoff)) throw InputError("approach standoff must not be negative");
}

Trajectory stitchTrajectory(const Workcell& w, const std::vector<std::vector<StitchStop>>& tours,
                            const std::vector<std::vector<std::vector<Point3>>>& paths, const StitchSettings& settings) {
    settings.validate();
    const int nodes = static_cast<int>(w.tasks.size()) + 1;
    if (static_cast<int>(paths.size()) != nodes) throw InputError("path table does not match the workcell's tasks");
    auto workPoint = [&](int node) { return node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position; };
    Trajectory trajectory(w.storage);
    const AxisLimits& limits = settings.limits;
    auto descend = [&](int node, int tour) {
        const Point3 work = workPoint(node);
        const double standoffZ = work.z + settings.approachStandoff;
        if (trajectory.endPosition().z > standoffZ)
            trajectory.appendMove(SegmentKind::Approach, node, tour, Point3{work.x, work.y, standoffZ}, limits, 0);
        trajectory.appendMove(SegmentKind::Approach, node, tour, work, limits, settings.approachSpeed);
    };
    auto travel = [&](int from, int to, int tour) {
        const std::vector<Point3>& path = paths[static_cast<size_t>(from)].at(static_cast<size_t>(to));
        if (from == to) return;
        if (path.size() < 2 || !near(path.front(), w.travelPoint(from)) || !near(path.back(), w.travelPoint(to)))
            throw InputError("no cached path from node " + std::to_string(from) + " to node " + std::to_string(to));
        for (size_t k = 1; k < path.size(); ++k) trajectory.appendMove(SegmentKind::Travel, to, tour, path[k], limits, 0);
    };
    for (size_t t = 0; t < tours.size(); ++t) {
        const int tour = static_cast<int>(t);
        if (t > 0) trajectory.appendDwell(SegmentKind::Refill, 0, tour, settings.refillSeconds);
        trajectory.appendMove(SegmentKind::Retract, 0, tour, w.travelPoint(0), limits, 0);
        int at = 0;
        for (const StitchStop& stop : tours[t]) {
            if (stop.node < 1 || stop.node >= nodes) throw InputError("stop at unknown task " + std::to_string(stop.node));
            if (stop.nails < 0) throw InputError("negative nail count at task " + std::to_string(stop.node));
            travel(at, stop.node, tour);
            at = stop.node;
            if (stop.nails == 0) continue;
            descend(at, tour);
            for (int n = 0; n < stop.nails; ++n) trajectory.appendDwell(SegmentKind::Nail, at, tour, settings.nailSeconds);
            trajectory.appendMove(SegmentKind::Retract, at, tour, w.travelPoint(at), limits, 0);
        }
        travel(at, 0, tour);
        descend(0, tour);
    }
    return trajectory;
}

}  // namespace gantryplan
