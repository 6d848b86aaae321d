#pragma once
// Shortest tip paths in the plan view among grown footprints (rectangles, rounded rectangles,
// discs: GrownFootprint), the oracle's reference under geometry "exact". A shortest path bends
// only on obstacle boundaries: it is made of segments tangent to the boundary's circles (the
// rounded corners, the discs; a rectangle's corner is a circle of radius 0) and arcs along them.
// The graph has every such bitangent that no footprint's interior meets, and the arcs between
// consecutive tangent points on each circle; Dijkstra over it is exact.
// Each arc is followed, in the returned path, by its circumscribed polyline (tangent to the arc
// in pieces of at most 0.01 rad), which stays outside the obstacle and is longer than the arc by
// a factor tan(x) / x, x <= 0.005: under 1e-5. A polygon circumscribing each disc with the same
// bound (1 / cos(pi / N) - 1 < 1e-5) needs N >= 703 sides per circle, and a visibility graph over
// thousands of corners per cylinder; the tangent graph needs four tangents per pair of circles.
#include <vector>

#include "gantryplan/lowlevel/GrownFootprint.h"

namespace gantryplan {

// paths[s][t], s < t: the shortest move from terminals[s] to terminals[t] (at their height),
// inside the workspace's plan view, or empty when none exists. Terminals must be free.
std::vector<std::vector<std::vector<Point3>>> tangentGraphShortestPaths(const std::vector<GrownFootprint>& obstacles,
                                                                       const std::vector<Point3>& terminals,
                                                                       const Point3& workspaceMin, const Point3& workspaceMax);

}  // namespace gantryplan
