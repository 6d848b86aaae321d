#pragma once
// An SDVRP solution: tours that each leave the storage location (depot, node 0), visit tasks and
// return to it. The depot is implicit at both ends of every tour. A task delivered by several
// visits is split. A pass-through visit delivers nothing; it exists only so that routes on a
// non-metric matrix can be reported along their shortest paths.
#include <string>
#include <vector>

namespace gantryplan {

struct Visit {
    int task = 0;   // node index 1..n
    int nails = 0;  // nails delivered (> 0 unless passThrough)
    bool passThrough = false;
    // A nail line's visit (highlevel/LineInstance.h): the nail it starts at (0-based, along the line
    // from its first nail) and whether it nails toward the line's first nail; a point task's visit
    // leaves both as they are.
    int station = 0;
    bool reversed = false;

    static Visit delivery(int task, int nails) { return {task, nails, false}; }
    static Visit passingThrough(int task) { return {task, 0, true}; }
    static Visit pass(int task, int nails, int station, bool reversed) { return {task, nails, false, station, reversed}; }
    bool operator==(const Visit& o) const {
        return task == o.task && nails == o.nails && passThrough == o.passThrough && station == o.station &&
               reversed == o.reversed;
    }
};

struct Tour {
    std::vector<Visit> visits;
    int nailsLoaded() const;
    bool operator==(const Tour& o) const { return visits == o.visits; }
};

struct Solution {
    std::vector<Tour> tours;
    bool operator==(const Solution& o) const { return tours == o.tours; }
};

// One line per tour, e.g. "0 -> 3(9) -> 5(4) -> 0"; a first tour from a start state
// (StartState.h) begins at "start".
std::string formatSolution(const Solution& solution, bool firstTourFromStart = false);

}  // namespace gantryplan
