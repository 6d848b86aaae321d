#pragma once
// The exact shortest 3D move between two standoff points among prismatic obstacles (the boxes and
// cylinders of a workcell of geometry "exact"), in the class of moves the move table makes: up (or
// not) to one height, the shortest way round what meets the tool's body at that height, and down
// — per-height footprints joined by vertical moves. Heights: every standoff height, every
// obstacle's top, the travel height and the workspace's top; at each, the tangent graph of the
// footprints that meet the body (exact, TangentGraph.h). The reference the move table's distance
// entries are measured against (bench/geometry_accuracy.cpp, "3D moves"); a chain through other
// nodes' standoff points (the table's closure) is compared with the same closure of these.
#include <vector>

#include "gantryplan/environments/Workcell.h"

namespace gantryplan {

struct LayeredMoves {
    std::vector<std::vector<double>> length;              // [from][to], m; infinity where no layer joins them
    std::vector<std::vector<double>> height;              // the layer of each move, m
    std::vector<std::vector<std::vector<Point3>>> paths;  // standoff point .. standoff point
};

// `standoff[i]`: node i's standoff point (MoveShaper::standoffPoint). InputError for a workcell
// that is not of geometry "exact" or holds a map or meshes.
LayeredMoves layeredMoveOracle(const Workcell& workcell, const std::vector<Point3>& standoff);

}  // namespace gantryplan
