#pragma once
// The one cost evaluation: travel cost in metres read from the instance matrix. Every tour ends at
// the depot; it starts there too, except the first tour of an instance with a start state, which
// starts at the start (StartState.h).
#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/LineInstance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

// Depot to depot.
double tourCost(const Instance& instance, const Tour& tour);
// From the instance's start (InternalError without one) to the depot.
double firstTourCost(const Instance& instance, const Tour& tour);
// Tour `index` of a solution: the first one from the start when the instance has one.
double tourCost(const Instance& instance, const Solution& solution, size_t index);
double solutionCost(const Instance& instance, const Solution& solution);

// Nail lines (highlevel/LineInstance.h): every move priced by LineInstance::travel, each visit's
// pass by the distance along its line between the first and the last nail it sets. InputError for
// a visit that leaves its line.
double tourCost(const LineInstance& instance, const Solution& solution, size_t index);
double solutionCost(const LineInstance& instance, const Solution& solution);
// The cost of a solution's nailing passes from nail to nail (part of solutionCost; no order changes
// it but where a line is cut).
double passCost(const LineInstance& instance, const Solution& solution);

}  // namespace gantryplan
