#pragma once
// Readers for public benchmark files (see tests/data/benchmarks/README.md). Both produce instances
// with rounded Euclidean costs: round-half-away-from-zero of the 2D distance.
#include <filesystem>

#include "highlevel/Instance.h"

namespace gantryplan {

// DIMACS SDVRP track `.sd`: "n Q", n demands, depot x y, then n customer lines "x y".
Instance readDimacsSdvrp(const std::filesystem::path& path);

// TSPLIB/VRPLIB CVRP `.vrp` with EDGE_WEIGHT_TYPE EUC_2D; the depot (DEPOT_SECTION, default node 1)
// becomes node 0 and the other nodes keep their file order.
Instance readTsplibCvrp(const std::filesystem::path& path);

}  // namespace gantryplan
