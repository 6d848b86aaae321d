#include "gantryplan/highlevel/CostEvaluator.h"

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
double costAfterFirstLeg(const Instance& instance, const Tour& tour) {
    double cost = 0.0;
    for (size_t k = 1; k < tour.visits.size(); ++k) cost += instance.cost(tour.visits[k - 1].task, tour.visits[k].task);
    return cost + instance.cost(tour.visits.back().task, 0);
}
}  // namespace

double tourCost(const Instance& instance, const Tour& tour) {
    if (tour.visits.empty()) return 0.0;
    return instance.cost(0, tour.visits.front().task) + costAfterFirstLeg(instance, tour);
}

double firstTourCost(const Instance& instance, const Tour& tour) {
    if (tour.visits.empty()) return instance.startCost(0);
    return instance.startCost(tour.visits.front().task) + costAfterFirstLeg(instance, tour);
}

double tourCost(const Instance& instance, const Solution& solution, size_t index) {
    const Tour& tour = solution.tours.at(index);
    return index == 0 && instance.hasStart() ? firstTourCost(instance, tour) : tourCost(instance, tour);
}

double solutionCost(const Instance& instance, const Solution& solution) {
    // A task that does not exist is the caller's input (a solution built by hand, from Python).
    for (const Tour& tour : solution.tours)
        for (const Visit& v : tour.visits)
            if (v.task < 1 || v.task > instance.numTasks())
                throw InputError("the solution visits task " + std::to_string(v.task) + "; instance '" + instance.name() + "' has tasks 1.." +
                                 std::to_string(instance.numTasks()));
    double cost = 0.0;
    for (size_t k = 0; k < solution.tours.size(); ++k) cost += tourCost(instance, solution, k);
    return cost;
}

double tourCost(const LineInstance& instance, const Solution& solution, size_t index) {
    const Tour& tour = solution.tours.at(index);
    LinePlace at = index == 0 && instance.hasStart() ? LinePlace::start() : LinePlace::storage();
    double cost = 0.0;
    for (const Visit& v : tour.visits) {
        const std::vector<int> stations = visitStations(instance, v.task, v.station, v.nails, v.reversed);
        cost += instance.travel(at, {v.task, stations.front()}) + instance.along(v.task, stations.front(), stations.back());
        at = {v.task, stations.back()};
    }
    return cost + instance.travel(at, LinePlace::storage());
}

double solutionCost(const LineInstance& instance, const Solution& solution) {
    double cost = 0.0;
    for (size_t k = 0; k < solution.tours.size(); ++k) cost += tourCost(instance, solution, k);
    return cost;
}

double passCost(const LineInstance& instance, const Solution& solution) {
    double metres = 0.0;
    for (const Tour& tour : solution.tours)
        for (const Visit& v : tour.visits) {
            const std::vector<int> stations = visitStations(instance, v.task, v.station, v.nails, v.reversed);
            metres += instance.along(v.task, stations.front(), stations.back());
        }
    return metres;
}

}  // namespace gantryplan
