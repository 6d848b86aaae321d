#pragma once
// The trajectory of a nail-line plan (docs/lines.md "Trajectory"): tours of passes, each reached by
// a leg. A leg leaves the line the tool is on along it to one of its ends (at the nails' height),
// rises to travel height, follows the cached path to the point above an end of the next line,
// descends there (fast, then at the approach speed) and runs along that line to the nail the pass
// starts at; between two nails of one line it runs straight along it. A pass stops and shoots at
// each of its nails, moving along the line at the unit's feed between them. Every tour leaves the
// storage, after a refill but for the first, and ends there; an empty first tour is a refill at
// once (the next tour's). Knows nothing of solvers.
#include <vector>

#include "gantryplan/environments/Workcell.h"
#include "gantryplan/lowlevel/Trajectory.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"

namespace gantryplan {

struct PassLeg {
    bool alongOneLine = false;     // straight along the line the tool is on: only `on` is used
    std::vector<Point3> off;       // along the line it leaves, to `fromNode`'s work point (empty: it is there)
    int fromNode = 0, toNode = 0;  // the cached path between the points above them (0: the storage; from -1: the origin)
    std::vector<Point3> on;        // along the line it enters, from `toNode`'s work point to the pass's first nail
};

struct PassStop {
    PassLeg leg;
    std::vector<Point3> nails;  // in the order they are shot
    int node = 0;               // what its segments name (an element plan: the phase's task, 1-based)
};

struct PassTour {
    std::vector<PassStop> stops;
    PassLeg home;  // to the storage (toNode 0, `on` empty)
};

// Where a continued phase begins (pipeline/ElementPlan.h continueElementPlan): the tool at rest at
// `rest`; `pathsFromStart[j]` runs from the point above it at travel height to node j's
// (PathCostMatrix::startPaths). The first tour rises from the rest point, follows the start's path
// (a leg from node -1) and carries on like any tour; it has no refill.
struct PassOrigin {
    Point3 rest;
    std::vector<std::vector<Point3>> pathsFromStart;
};

// `paths[i][j]` as for stitchTrajectory; `feedSpeed` caps the moves along a line. InputError when a
// leg names a node or path that does not fit.
Trajectory stitchPasses(const Workcell& workcell, const std::vector<PassTour>& tours,
                        const std::vector<std::vector<std::vector<Point3>>>& paths, const StitchSettings& settings,
                        double feedSpeed, const PassOrigin* origin = nullptr);

}  // namespace gantryplan
