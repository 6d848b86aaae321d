#pragma once
// The shapes a move between two nodes may take in 3D. A move runs from the standoff point above
// one node's work point to the standoff point above the next (the feed moves below them are the
// same for every move into or out of a node). Three shapes, lowest first:
//   direct  - the straight move between the standoff points, when the tool is free along it;
//   hop     - up at the first node to the lowest height at which the straight plan-view move is
//             free, across, and down: a low hop over the free table, or a lift over an obstacle
//             lower than the gantry's reach (heights: the tops of the obstacles, the travel
//             height, the top of the workspace);
//   skirt   - a detour below the travel height: the cost matrix's path followed at the standoff
//             height where it is free there too, or the shortest path at a lower height (the
//             standoff heights and obstacle tops below the travel height, at most 8; corner
//             roadmap, lowlevel/CornerRoadmap.h), reached by vertical moves;
//   around  - up to the travel height, the cost matrix's collision-free path there, and down.
// Which one a plan takes is the objective's choice (costmap/MoveTable.h). The gantry's Z range is
// the workspace box's.
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/environments/Workcell.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace gantryplan {

// Lift: a hop above the travel height; Skirt: the travel-height path followed low, at the
// standoff height, where it is free there too (round a column without climbing).
enum class MoveShape { Direct, Hop, Lift, Around, Skirt };
std::string toString(MoveShape shape);

// Appends `p` unless the polyline already ends there (within 1e-9 m).
void appendDistinct(std::vector<Point3>& polyline, const Point3& p);

struct ShapedMove {
    MoveShape shape = MoveShape::Around;
    std::vector<Point3> waypoints;  // standoff point .. standoff point
};

// A move as a plan executes it: its polyline, the tolerance each interior corner is blended with
// (0: an exact stop) and what it costs.
struct NodeMove {
    MoveShape shape = MoveShape::Around;
    std::vector<Point3> waypoints;
    std::vector<double> cornerTolerance;  // one per interior waypoint
    double length = 0;                    // m, along the polyline
    double seconds = 0;                   // s, from rest to rest (blendPolyline)
    int via = -1;                         // a node it stops above on the way (a shortest-path chain), or -1
};

class MoveShaper {
public:
    // `checker` is the planning checker (the tool grown by its margin), `step` its check spacing;
    // `standoff` metres above every work point (at most up to the travel height).
    // `detourCheckers`, when given, plan the detours below the travel height instead, each its own
    // set of layers (e.g. the planner's checker: for geometry "exact" without a map, no point
    // margin, so the detours hug the obstacles as the travel-height paths do; and one grown by a
    // blend tolerance, whose corners leave room to be rounded); a null one stands for the shaper's
    // own plan-view grids, and none given for one such set. `checker` keeps its margin for sampled
    // checks.
    MoveShaper(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& workcell, double standoff, double step,
               const std::vector<std::shared_ptr<const ToolCollisionChecker>>& detourCheckers = {});
    ~MoveShaper();

    // 0 = storage, i = task i.
    const Point3& standoffPoint(int node) const;
    // The move `node` -> `node` up to the travel height and down again is always free (the
    // workcell's descents are); `aroundPath` is the travel-height path between the two nodes'
    // travel points. The candidates in the order above: around always, direct and the lowest hop
    // when free (`threeD`; without it around only). Thread-safe.
    std::vector<ShapedMove> candidates(int from, int to, const std::vector<Point3>& aroundPath, bool threeD) const;
    // Whether a straight piece is free for the planning checker (plan-view grids at the heights
    // the shaper knows, sampled FCL checks elsewhere).
    bool isSegmentFree(const Point3& a, const Point3& b) const;
    bool isFree(const Point3& tip) const;
    const ToolCollisionChecker& checker() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gantryplan
