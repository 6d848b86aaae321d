#pragma once
// A primitive obstacle as the tool tip sees it in plan view: the tip positions where the tool's
// footprint (the box sizeX x sizeY or the disc of `radius`, grown by a margin) overlaps the
// obstacle's footprint. That set is the Minkowski sum of the two: the points within `radius` of
// the rectangle core [x0, x1] x [y0, y1]. Box tool and box: the box grown by the tool's half
// extents (radius 0). Box tool and cylinder, cylinder tool and box: a rounded rectangle. Cylinder
// and cylinder: a disc (a core of zero size). Both bodies are vertical prisms, so the tool meets
// the obstacle exactly when the tip is inside the footprint and the z ranges overlap.
#include <vector>

#include "gantryplan/environments/Workcell.h"

namespace gantryplan {

struct GrownFootprint {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the core rectangle, m
    double radius = 0;                      // rounding around the core, m (0: a plain rectangle)
    double zMin = 0, zMax = 0;              // the obstacle's vertical extent, m

    // Strictly inside: a tool touching the obstacle is free, as for FCL (a collision needs a
    // positive overlap); 1e-9 m absorbs rounding, as Workcell's own footprint tests do.
    bool containsStrictly(double x, double y) const;
    // Does the tip moving straight from a to b get strictly inside anywhere on the way?
    bool segmentEntersInterior(double ax, double ay, double bx, double by) const;
    // Does the obstacle meet a tool body spanning [zLow, zHigh]? A positive overlap, blocksTravel's
    // rule at any height.
    bool meetsToolBody(double zLow, double zHigh) const { return zMax > zLow && zMin < zHigh; }
};

// Every box, then every cylinder of the workcell, for its tool grown horizontally by `margin`.
std::vector<GrownFootprint> grownFootprints(const Workcell& workcell, double margin);

// Does the segment pass through the open interior of the rectangle? (Liang–Barsky on the box
// shrunk by 1e-9 m: running along an edge or through a corner is not crossing.)
bool segmentCrossesRectangle(double x0, double y0, double x1, double y1, double ax, double ay, double bx, double by);

}  // namespace gantryplan
