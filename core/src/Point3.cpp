#include "gantryplan/core/Point3.h"

#include <cmath>

namespace gantryplan {

double euclideanDistance(const Point3& a, const Point3& b, int dimensions) {
    const double dx = a.x - b.x, dy = a.y - b.y, dz = dimensions == 3 ? a.z - b.z : 0.0;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace gantryplan
