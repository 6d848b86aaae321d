#pragma once
// Shortest moves over the visibility graph of the corner samples at one travel plane: the
// terminals (the tasks' and the storage's travel points) and the tool's configuration-space
// corners (ToolCollisionChecker::travelPlaneCorners), joined wherever the straight move between
// two of them is free for the checker. Shortest collision-free moves among polygons bend only at
// such corners, so where RRT* misses the best way round an obstacle (another side, a narrow slot)
// the roadmap has it, to within the corners' discretisation of rounded footprints (docs/lowlevel.md).
#include <memory>
#include <vector>

#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace gantryplan {

class CornerRoadmap {
public:
    // Builds the graph when terminals and corners together are at most `maxVertices` (the edges
    // are all pairs), with `threads` threads checking edges every `step` metres; else empty().
    CornerRoadmap(const ToolCollisionChecker& checker, const std::vector<Point3>& terminals, double step, int threads,
                  size_t maxVertices = 1200);
    bool empty() const { return vertices_.empty(); }
    size_t vertexCount() const { return vertices_.size(); }
    size_t edgeCount() const;
    // The shortest path from terminal `from` to every terminal (Dijkstra); an empty path where the
    // graph does not join them.
    std::vector<std::vector<Point3>> shortestPathsFrom(int from) const;

private:
    size_t terminals_ = 0;
    std::vector<Point3> vertices_;
    std::vector<std::vector<std::pair<int, double>>> edges_;  // neighbour, length
};

}  // namespace gantryplan
