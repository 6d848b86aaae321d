#pragma once
// What a plan sequences on when it moves in 3D or minimises cycle time: for every pair of nodes
// the move the plan would make between their standoff points (lowlevel/MoveShaper.h: direct, hop,
// lift or around the cost matrix's path), blended within a tolerance where the tool stays free
// (else stopping at that corner), and its cost under the objective: metres along the move, or
// seconds from rest to rest under the per-axis limits. Closed under shortest paths like every
// matrix (a cheaper chain through a third node replaces a move, stopping above that node).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/costmap/PathCostMatrix.h"
#include "gantryplan/lowlevel/AxisLimits.h"
#include "gantryplan/lowlevel/MoveShaper.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"

namespace octomap {
class OcTree;
}

namespace gantryplan {

enum class Objective { Distance, Time };
std::string toString(Objective objective);
Objective parseObjective(const std::string& text);  // "distance" | "time"; InputError otherwise
std::string movesName(bool threeD);                 // "3d" | "plane"
bool parseMoves(const std::string& text);           // "3d" -> true, "plane" -> false; InputError otherwise

// How a plan moves between tasks. The default (moves in the travel plane, distance, exact stops)
// is the paper's model: the cost matrix itself is the sequencing matrix.
struct MotionSettings {
    Objective objective = Objective::Distance;
    bool threeD = false;          // moves in 3D (direct, hop, lift) where they beat going around
    double blendTolerance = 0.0;  // m a blended corner may pass from the polyline; 0 = exact stops
    bool usesMoveTable() const { return threeD || objective == Objective::Time || blendTolerance > 0; }
    void validate() const;         // InputError naming the setting
    std::string describe() const;  // e.g. "3d moves, time objective, blends within 0.01 m"
    // From the names the command line, files and Python use; validated.
    static MotionSettings fromNames(const std::string& objective, const std::string& moves, double blendTolerance);
    // What a plan moves by unless told otherwise (docs/trajectories.md "Defaults"): 3D moves, the
    // time objective, corners blended within a centimetre: the shortest cycle.
    static MotionSettings shortestCycle();
};

class MoveTable {
public:
    // The planning checker inside `shaper` decides what is free; `threads` shape pairs at once.
    // With `rest` (a continued plan, docs/replanning.md: where the tool comes to rest) and the
    // matrix's start paths, also the moves from there to every node's standoff point.
    MoveTable(const Workcell& workcell, const PathCostMatrix& matrix, const MoveShaper& shaper, const MotionSettings& settings,
              const AxisLimits& limits, int threads, const std::optional<Point3>& rest = std::nullopt);

    int nodes() const { return static_cast<int>(moves_.size()); }
    const NodeMove& move(int from, int to) const { return moves_.at(static_cast<size_t>(from)).at(static_cast<size_t>(to)); }
    const std::vector<std::vector<NodeMove>>& moves() const { return moves_; }
    // A continued plan's first moves, from where the tool rests (empty without a rest point): the
    // straight move to the standoff point when it is free, else up to the travel height, the
    // matrix's start path, and down; blended like the others. A single waypoint where the tool
    // already rests there.
    const std::vector<NodeMove>& startMoves() const { return startMoves_; }
    std::vector<double> startCosts() const;  // under the objective, by node
    double cost(int from, int to) const;     // under the objective
    const MotionSettings& settings() const { return settings_; }
    // The workcell's SDVRP instance on these costs (metres or seconds).
    Instance instance(const Workcell& workcell) const;
    int count(MoveShape shape) const;            // pairs i < j of that shape
    std::string shapeSummary() const;            // "97 direct, 0 hop, ..., 2 chained"
    int chained() const;                         // pairs i < j whose move stops above a third node
    int blendedCorners = 0, stoppedCorners = 0;  // corners of the moves i < j (not chains): blended, stopped to stay free
    double seconds = 0;                          // build time

private:
    MotionSettings settings_;
    std::string source_;
    std::vector<std::vector<NodeMove>> moves_;
    std::vector<NodeMove> startMoves_;
};

// The move table a plan with `motion` sequences on: the moves are checked like the cost matrix's
// paths (the tool grown as `costOptions` grows it, at its check step; the detours below the travel
// height with the planner's own checker, costmap/PrimitiveMargin.h, and with blending also clear of
// the grown obstacles by the tolerance, so that their corners can be rounded). `rest`: a continued plan's
// rest point (the table's start moves, from the matrix's start paths).
std::shared_ptr<const MoveTable> buildMoveTable(const Workcell& workcell, const std::shared_ptr<const octomap::OcTree>& map,
                                                const PathCostMatrix& matrix, const MotionSettings& motion,
                                                const StitchSettings& stitch, const CostMapOptions& costOptions,
                                                const std::optional<Point3>& rest = std::nullopt);

}  // namespace gantryplan
