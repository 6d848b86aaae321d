#pragma once
// Readers for public benchmark files (see tests/data/benchmarks/README.md). Both produce instances
// with rounded Euclidean costs: round-half-away-from-zero of the 2D distance.
#include <filesystem>
#include <string>

#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

// Every number is read as a checked 64-bit integer or a finite double and held to InstanceBounds;
// errors are InputErrors naming the file, the line and the value. `file` names the text in
// messages and gives the instance its name (the file's stem).

// DIMACS SDVRP track `.sd`: "n Q", n demands, depot x y, then n customer lines "x y".
Instance readDimacsSdvrp(const std::filesystem::path& path);
Instance parseDimacsSdvrp(const std::string& text, const std::string& file);

// TSPLIB/VRPLIB CVRP `.vrp` with EDGE_WEIGHT_TYPE EUC_2D; the depot (the one node of
// DEPOT_SECTION, which is required and has demand 0) becomes node 0 and the other nodes keep
// their file order.
Instance readTsplibCvrp(const std::filesystem::path& path);
Instance parseTsplibCvrp(const std::string& text, const std::string& file);

}  // namespace gantryplan
