#pragma once
// The one point type of the project: a position in metres in the workcell frame (x, y in the
// table plane, z up). Plain data, shared by the SDVRP model, the low level and the environments.
namespace gantryplan {

struct Point3 {
    double x = 0.0, y = 0.0, z = 0.0;  // metres
};

// Straight-line distance; `dimensions` 2 ignores z.
double euclideanDistance(const Point3& a, const Point3& b, int dimensions = 3);

}  // namespace gantryplan
