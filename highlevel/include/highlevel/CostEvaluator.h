#pragma once
// The one cost evaluation: travel cost in metres read from the instance matrix, depot to depot.
#include "highlevel/Instance.h"
#include "highlevel/Solution.h"

namespace gantryplan {

double tourCost(const Instance& instance, const Tour& tour);
double solutionCost(const Instance& instance, const Solution& solution);

}  // namespace gantryplan
