#pragma once
// Route first, cluster second, for frames far larger than a learned policy saw in training: the
// tasks, in the order of one short closed tour through them all (GiantTour.h), are cut into
// regions of whole magazines (a task on a cut is split between its two regions, as the SDVRP
// allows), and each region is an instance of its own at about the size the policy knows. Tours
// never cross regions: each leaves the storage full and returns to it, so the regions' tours
// together serve every nail.
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

struct Region {
    std::vector<int> tasks;       // the instance's task nodes, in region order
    std::vector<int> nails;       // what this region delivers to each of them (> 0)
    bool continuesStart = false;  // the first region of a continued plan: its tour begins at the start
};

// The tasks along giantTour, started and directed where cutting it into full magazines from its
// start (the classic route-first split) gives the shortest tours; from a start state the first
// magazine is the start's and its tour begins at the start. Reads only the costs.
std::vector<int> regionOrder(const Instance& instance);

// Up to `count` orders to cut along, regionOrder's first: each next one the rotation or direction
// of the same closed tour whose full-magazine split is the shortest among those whose magazine
// cuts lie on average at least a quarter magazine (in nails along the tour) from those of every
// order before it, so that each cuts the frame into other regions. Fewer when no further order
// is that far from all before it. InputError when count < 1.
std::vector<std::vector<int>> regionOrders(const Instance& instance, int count);

// Orders to cut along for frames laid with their rows along x: the tasks in strips of equal height
// across y (two, then three), along x in one strip and back in the next, each started both ways
// (four orders). Runs of full magazines along them are petals — out along one strip, back along
// the next — where runs of the closed tour are blocks, and long frames served from one end want
// petals. Reads the coordinates; none (no coordinates, fewer than two rows of y) when it cannot.
std::vector<std::vector<int>> stripOrders(const Instance& instance);

// At most `count` regions: each carries m = ceil(tours / count) full magazines, the last one what
// is left (fewer regions when the tours do not divide), along regionOrder. A continued plan whose
// magazine holds nails has one region more, first: the nails of that magazine (continuesStart),
// its tour from the start; `tours` counts the magazines after it. InputError when count < 1.
std::vector<Region> cutRegions(const Instance& instance, int count);
// The same along `order` (one of regionOrders).
std::vector<Region> cutRegions(const Instance& instance, int count, const std::vector<int>& order);

// Region r as an instance: the storage location and the region's tasks (node k = region.tasks[k-1])
// with the region's nails, its rows and columns of the cost matrix, the coordinates (when the
// instance has them), Q; the first region of a continued plan also the start (its costs to the
// region's nodes).
Instance regionInstance(const Instance& instance, const Region& region, int index);

// A solution of regionInstance in the instance's node numbers.
Solution liftRegionSolution(const Region& region, const Solution& regionSolution);

}  // namespace gantryplan
