#pragma once
// Workcells in the free space of a real OctoMap: the generator's open frame placed into a window
// of the map (docs/workcells.md).
#include <cstdint>
#include <string>
#include <vector>

#include "gantryplan/environments/WorkcellGenerator.h"

namespace gantryplan {

// The open workcell of (kind, seed, index) moved into `window` = {x0, y0, x1, y1} of the map in
// `mapFile`: the frame keeps its place relative to the window (scaled down to fit), every task
// or storage point where the tool would collide at travel height, or that the storage cannot
// reach there, moves to the nearest reachable free point (5 cm grid), and the work height is
// the lowest at which the tool descends freely at every point. InputError for a bad window or a
// window with no free point.
Workcell placeFrameInMap(const WorkcellGenerator& generator, FrameKind kind, std::uint64_t seed, int index,
                         const std::string& mapFile, const std::vector<double>& window);

}  // namespace gantryplan
