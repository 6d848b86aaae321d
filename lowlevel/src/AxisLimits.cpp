#include "gantryplan/lowlevel/AxisLimits.h"

#include <cmath>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

void AxisLimits::validate() const {
    for (double v : {maxVelocity.x, maxVelocity.y, maxVelocity.z, maxAcceleration.x, maxAcceleration.y, maxAcceleration.z})
        if (!std::isfinite(v) || v <= 0) throw InputError("axis velocity and acceleration limits must be positive");
}

}  // namespace gantryplan
