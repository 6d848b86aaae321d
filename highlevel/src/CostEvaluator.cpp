#include "highlevel/CostEvaluator.h"

namespace gantryplan {

double tourCost(const Instance& instance, const Tour& tour) {
    double cost = 0.0;
    int at = 0;
    for (const Visit& v : tour.visits) {
        cost += instance.cost(at, v.task);
        at = v.task;
    }
    return cost + instance.cost(at, 0);
}

double solutionCost(const Instance& instance, const Solution& solution) {
    double cost = 0.0;
    for (const Tour& t : solution.tours) cost += tourCost(instance, t);
    return cost;
}

}  // namespace gantryplan
