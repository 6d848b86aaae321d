#pragma once
// The path-cost matrix of a changed workcell, made from the matrix of the workcell before the
// change instead of from scratch (docs/replanning.md). Every cached path is re-checked against the
// new world with the planners' collision checker (the tool grown by the margin, at the planners'
// step): the ones still free are kept; the others are planned again, first around what the change
// added (a visibility search over the old path's corners and the convex obstacle corners that the
// change created or that lie near them), with RRT* when that finds nothing. Pairs the old matrix
// lacks (tasks added since) are planned as a fresh build would, and a start row from where the
// tool came to rest is added (straight moves where free, the candidates given, everything else
// through the closure). PathCostMatrix::finish checks the result like every matrix.
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "gantryplan/costmap/PathCostMatrix.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

struct PreviousMatrix {
    const PathCostMatrix& matrix;
    const Workcell& workcell;                    // the world `matrix` was built for
    std::shared_ptr<const octomap::OcTree> map;  // its occupancy map; null: built from `workcell`
    // For every node of the new workcell (0 = storage), its node in `matrix`, or -1 when it has none.
    std::vector<int> nodeOf;
};

struct MatrixStart {
    Point3 travelPoint;  // the point above where the tool came to rest (or the end of `exit`)
    // Paths from travelPoint worth keeping, e.g. the rest of the move under way and its way back:
    // each ends at the travel point of node `node`; used when still free.
    struct Candidate {
        int node = 0;
        std::vector<Point3> path;
    };
    std::vector<Candidate> candidates;
    // Where the tool cannot reach travelPoint vertically (at rest over or under an obstacle in a
    // move in 3D): the checked way from the rest point to travelPoint, its last point. The start
    // row then runs from the rest point, every path beginning with this way.
    std::vector<Point3> exit;
};

struct IncrementalCostReport {
    int keptPairs = 0;                           // re-checked and still free
    int replannedPairs = 0;                      // re-checked, blocked, planned again
    int newPairs = 0;                            // not in the previous matrix, planned
    int repairedAround = 0;                      // replanned pairs found by the search around the change (the rest: RRT*)
    int startPaths = 0;                          // direct paths from the start (before the closure)
    std::vector<std::pair<int, int>> replanned;  // the replanned pairs (i < j, new workcell's nodes)
    double seconds = 0;
    // replanned / (kept + replanned): the share of the cached paths the change forced to replan.
    double replannedShare() const;
};

// The matrix of `updated` (same storage, workspace, travel height and tool as the previous world;
// its own obstacles and tasks). `start`, when given, adds the start row. Throws like a build:
// UnreachableTaskError naming the nodes of `updated` that nothing reaches.
PathCostMatrix updatePathCosts(const PreviousMatrix& previous, const Workcell& updated, const CostMapOptions& options,
                               const std::optional<MatrixStart>& start, IncrementalCostReport& report);

}  // namespace gantryplan
