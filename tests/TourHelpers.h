#pragma once
// Tours the stitcher takes, made without a solver: every task in file order, a new tour whenever
// the next task's nails would overflow the magazine.
#include <vector>

#include "gantryplan/environments/Workcell.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"

namespace gantryplan::test {

inline std::vector<std::vector<StitchStop>> toursInTaskOrder(const Workcell& w) {
    std::vector<std::vector<StitchStop>> tours(1);
    int loaded = 0;
    for (size_t i = 0; i < w.tasks.size(); ++i) {
        if (loaded + w.tasks[i].demandNails > w.capacityNails) tours.emplace_back(), loaded = 0;
        tours.back().push_back({static_cast<int>(i) + 1, w.tasks[i].demandNails});
        loaded += w.tasks[i].demandNails;
    }
    return tours;
}

}  // namespace gantryplan::test
