#pragma once
// The gantry's per-axis velocity and acceleration limits (m/s, m/s^2). The defaults are those of a
// mid-size timber-framing gantry; set the real machine's in the scenario or on the command line.
#include "gantryplan/core/Point3.h"

namespace gantryplan {

struct AxisLimits {
    Point3 maxVelocity{1.0, 1.0, 0.5};
    Point3 maxAcceleration{2.0, 2.0, 1.0};
    void validate() const;  // throws InputError unless every limit is positive and finite
};

}  // namespace gantryplan
