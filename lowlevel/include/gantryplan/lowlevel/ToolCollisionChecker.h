#pragma once
// Collision of the nailing tool's body with the workcell OctoMap (FCL). A tip position is valid when
// it lies inside the workspace box and the tool body (ToolShape, extending upwards from the tip)
// meets no occupied voxel. Unknown voxels count as free (the map's own knowledge is all we have);
// anything outside the workspace box is never valid. Thread-safe for concurrent queries.
// A margin grows the tool horizontally: with margin m, checks every 2 m along a straight move prove
// the whole continuous move free for the real tool (every point of it lies within m of a check).
// Workcells with geometry "exact" are checked against their real boxes and cylinders (analytic
// for the axis-aligned vertical tool, GrownFootprint), and segments against them are decided
// continuously: at any height exactly when horizontal or vertical, conservatively otherwise
// (docs/lowlevel.md, "Exact geometry"). The sensed map, if any, is sampled as in voxel mode.
#include <memory>
#include <vector>

#include "gantryplan/environments/Workcell.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

class ToolCollisionChecker {
public:
    ToolCollisionChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& workcell, double marginMetres = 0.0);
    // Geometry "exact": segment checks against the primitives are continuous, so they need no
    // margin to be safe; they grow the tool by `exactMarginMetres` instead (planners: 0 unless a
    // safety margin was asked for). Point checks (isFree: what sampled checks, OMPL's tree edges
    // among them, are made of) and the sensed map keep `marginMetres`. Voxel mode ignores it.
    ToolCollisionChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& workcell, double marginMetres,
                         double exactMarginMetres);
    ~ToolCollisionChecker();

    bool isFree(const Point3& tip) const;
    // Samples the segment every `step` metres (and both ends). Independent of OMPL's validator.
    // Geometry "exact": the primitives are decided continuously instead, only the sensed map is sampled.
    bool isSegmentFree(const Point3& a, const Point3& b, double step) const;
    bool isPathFree(const std::vector<Point3>& path, double step) const;
    double mapResolution() const;
    double margin() const;
    // Whether isSegmentFree decides every move continuously (geometry "exact" and nothing sensed):
    // then no margin is needed to make its answers safe, and planners check tree edges with it.
    bool decidesSegmentsExactly() const;
    // The same checker answering tips at height `z` from a precomputed plan-view grid of the voxel
    // columns that meet the tool body there (exact for the axis-aligned tool against voxel cubes,
    // about 100x faster than FCL); other heights still go to FCL. Planners use it; independent
    // re-validation uses the plain FCL checker (tests compare the two).
    std::shared_ptr<const ToolCollisionChecker> withTravelPlane(double z) const;

    // With a travel plane: tip positions `push` metres outside every convex corner of the tool's
    // configuration-space obstacles at that height (the voxel squares grown by the tool and the
    // margin; for a cylinder tool also the middle of each rounded corner), kept when free. Shortest
    // collision-free moves bend only at such corners, so they are the samples that find narrow
    // passages. Empty without a travel plane. Geometry "exact": the corners of the grown
    // rectangles, and around each rounded corner or disc nine points (every 11.25 degrees, far
    // enough out that the chord between neighbours clears it).
    std::vector<Point3> travelPlaneCorners(double push) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gantryplan
