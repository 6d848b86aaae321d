#pragma once
// Collision of the nailing tool's body with the workcell OctoMap (FCL). A tip position is valid when
// it lies inside the workspace box and the tool body (ToolShape, extending upwards from the tip)
// meets no occupied voxel. Unknown voxels count as free (the map's own knowledge is all we have);
// anything outside the workspace box is never valid. Thread-safe for concurrent queries.
// A margin grows the tool horizontally: with margin m, checks every 2 m along a straight move prove
// the whole continuous move free for the real tool (every point of it lies within m of a check).
#include <memory>
#include <vector>

#include "environments/Workcell.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

class ToolCollisionChecker {
public:
    ToolCollisionChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& workcell, double marginMetres = 0.0);
    ~ToolCollisionChecker();

    bool isFree(const Point3& tip) const;
    // Samples the segment every `step` metres (and both ends). Independent of OMPL's validator.
    bool isSegmentFree(const Point3& a, const Point3& b, double step) const;
    bool isPathFree(const std::vector<Point3>& path, double step) const;
    double mapResolution() const;
    double margin() const;
    // The same checker answering tips at height `z` from a precomputed plan-view grid of the voxel
    // columns that meet the tool body there (exact for the axis-aligned tool against voxel cubes,
    // about 100x faster than FCL); other heights still go to FCL. Planners use it; independent
    // re-validation uses the plain FCL checker (tests compare the two).
    std::shared_ptr<const ToolCollisionChecker> withTravelPlane(double z) const;

    // With a travel plane: tip positions `push` metres outside every convex corner of the tool's
    // configuration-space obstacles at that height (the voxel squares grown by the tool and the
    // margin; for a cylinder tool also the middle of each rounded corner), kept when free. Shortest
    // collision-free moves bend only at such corners, so they are the samples that find narrow
    // passages. Empty without a travel plane.
    std::vector<Point3> travelPlaneCorners(double push) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gantryplan
