#pragma once
// Time parameterisation of a polyline travelled from rest to rest under per-axis velocity and
// acceleration limits, with parabolic blends at its corners: along a segment the tool speeds up
// and slows down on the line, and near a corner its velocity turns from one segment's direction
// to the next's at a constant acceleration. The blend is the quadratic Bezier
// curve whose control point is the corner, so it stays inside the triangle of the blend's ends and
// the corner, and passes the corner at |dv| T / 8 (its deviation). A corner of tolerance 0 is an
// exact stop (also where the polyline goes straight on); a straight run between stops is the
// rest-to-rest trapezoid (or triangle).
#include <optional>
#include <vector>

#include "gantryplan/core/Point3.h"
#include "gantryplan/lowlevel/AxisLimits.h"

namespace gantryplan {

// p(t) = from + velocity t + acceleration t^2 / 2 for t in [0, duration].
struct BlendPiece {
    Point3 from, velocity, acceleration;
    double duration = 0;
    std::optional<Point3> corner;  // the polyline corner a blend rounds (none: along a segment)
    Point3 positionAt(double t) const;
    Point3 velocityAt(double t) const;
    Point3 to() const { return positionAt(duration); }
    Point3 endVelocity() const { return velocityAt(duration); }
};

struct BlendedMove {
    std::vector<BlendPiece> pieces;
    double duration = 0;  // s
};

// `cornerTolerance[k]` is the largest deviation allowed at waypoint k + 1 (the interior corners),
// metres; 0 stops there. Waypoints closer than a micrometre to the previous one are dropped
// (their corner with them). Each corner is passed at the highest speed its tolerance and both
// segments' limits allow, each segment speeds up and slows down between its corners' speeds
// (trapezoids under its own path limits), and corner speeds are lowered until every segment has
// room for its blends and its speed changes; the lowering is symmetric, so the reversed polyline
// takes the same time. InputError for bad limits or tolerances.
BlendedMove blendPolyline(const std::vector<Point3>& waypoints, const std::vector<double>& cornerTolerance,
                          const AxisLimits& limits);

}  // namespace gantryplan
