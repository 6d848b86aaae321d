#pragma once
// Turns a task sequence into one continuous, time-parameterised tool trajectory: from the storage
// up to travel height, along the cached collision-free path to the point above each task, a
// vertical approach (fast down to a standoff, then at feed speed), one dwell per nail, a vertical retract, ..., back to the
// storage, a refill dwell before every further tour. Knows nothing of solvers: it takes the tours as stops.
#include <vector>

#include "gantryplan/environments/Workcell.h"
#include "gantryplan/lowlevel/MoveShaper.h"
#include "gantryplan/lowlevel/Trajectory.h"

namespace gantryplan {

struct StitchStop {
    int node = 0;   // task 1..n
    int nails = 0;  // 0 = passing through (no descent)
};

struct StitchSettings {
    AxisLimits limits;
    double approachSpeed = 0.1;      // m/s cap for the last `approachStandoff` of the descent (feed)
    double approachStandoff = 0.05;  // m above the work point where the fast descent hands over to the feed
    double nailSeconds = 0.4;        // s per nail shot
    double refillSeconds = 5.0;      // s to refill the magazine at the storage
    void validate() const;           // throws InputError
    // validate(), and the standoff fits under the workcell's travel height above every work point.
    void validateFor(const Workcell& workcell) const;
};

// The descent every stitcher makes to a work point: fast to `approachStandoff` above it (when the
// tool is higher), then at the approach speed; and whether two points are one stitch point (1 um).
void appendDescent(Trajectory& trajectory, const Point3& work, int node, int tour, const StitchSettings& settings);
bool sameStitchPoint(const Point3& a, const Point3& b);

// Where a continued plan's trajectory begins (docs/replanning.md): the lead-in from the tool's pose
// to rest (a halt, or nothing when the tool is at rest) and the travel-height paths from the point
// above where it rests to every node (PathCostMatrix::startPaths). The first tour then rises to
// travel height (unless its first stop is right below: it goes straight down to it), follows the
// start's path and carries on like any tour; it has no refill.
// With moves (stitchMoves): `movesFromStart[j]` runs from where the lead-in rests to node j's
// standoff point (MoveTable::startMoves) and replaces the first tour's retract and first move.
struct StitchOrigin {
    Trajectory leadIn;
    std::vector<std::vector<Point3>> pathsFromStart;
    std::vector<NodeMove> movesFromStart;
};

// `paths[i][j]` is the travel-height polyline from workcell.travelPoint(i) to travelPoint(j)
// (PathCostMatrix::paths). Throws InputError when a stop or a path does not fit.
Trajectory stitchTrajectory(const Workcell& workcell, const std::vector<std::vector<StitchStop>>& tours,
                            const std::vector<std::vector<std::vector<Point3>>>& paths, const StitchSettings& settings,
                            const StitchOrigin* origin = nullptr);

// The same tours with the moves of a move table (costmap/MoveTable.h): from a node's work point the
// tool retracts to its standoff point, makes the table's move to the next node's standoff point
// (blended where the table blends it), and feeds down at the approach speed; a pass-through only
// makes the moves. `moves[i][j]` runs from node i's standoff point to node j's. Every move, retract
// and feed runs from rest to rest; `blendTolerance` is what programs state for the blends.
Trajectory stitchMoves(const Workcell& workcell, const std::vector<std::vector<StitchStop>>& tours,
                       const std::vector<std::vector<NodeMove>>& moves, const StitchSettings& settings, double blendTolerance,
                       const StitchOrigin* origin = nullptr);

}  // namespace gantryplan
