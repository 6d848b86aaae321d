#include "highlevel/Regions.h"

#include <algorithm>
#include <string>

#include "core/Error.h"
#include "highlevel/GiantTour.h"

namespace gantryplan {
namespace {

// What the tours cost when `order` is cut into full magazines from its start: Beasley's split with
// every cut forced to where a magazine runs out.
double wholeMagazineSplitCost(const Instance& instance, const std::vector<int>& order) {
    const long long capacity = instance.capacity();
    double cost = 0;
    long long load = 0;
    int at = 0;
    for (const int task : order) {
        long long owed = instance.demand(task);
        while (owed > 0) {
            if (load == capacity) cost += instance.cost(at, 0), at = 0, load = 0;
            cost += instance.cost(at, task), at = task;
            const long long take = std::min(owed, capacity - load);
            load += take, owed -= take;
        }
    }
    return cost + instance.cost(at, 0);
}

}  // namespace

std::vector<int> regionOrder(const Instance& instance) {
    const std::vector<int> tour = giantTour(instance);
    std::vector<int> best = tour;
    double bestCost = wholeMagazineSplitCost(instance, tour);
    std::vector<int> candidate(tour.size());
    for (const bool reversed : {false, true}) {
        std::vector<int> cycle = tour;
        if (reversed) std::reverse(cycle.begin(), cycle.end());
        for (size_t start = 0; start < cycle.size(); ++start) {
            std::rotate_copy(cycle.begin(), cycle.begin() + static_cast<std::ptrdiff_t>(start), cycle.end(), candidate.begin());
            const double cost = wholeMagazineSplitCost(instance, candidate);
            if (cost < bestCost - 1e-9) bestCost = cost, best = candidate;
        }
    }
    return best;
}

std::vector<Region> cutRegions(const Instance& instance, int count) {
    if (count < 1) throw InputError("regions: the region count must be at least 1, got " + std::to_string(count));
    if (instance.hasStart()) throw InputError("instance '" + instance.name() + "': regions do not continue a start state");
    const std::vector<int> order = regionOrder(instance);
    const long long magazines = std::max(1, (instance.minimumTours() + count - 1) / count);
    const long long regionNails = magazines * instance.capacity();

    std::vector<Region> regions(1);
    long long load = 0;
    for (const int task : order) {
        long long owed = instance.demand(task);
        while (owed > 0) {
            if (load == regionNails) regions.emplace_back(), load = 0;
            const long long take = std::min(owed, regionNails - load);
            regions.back().tasks.push_back(task);
            regions.back().nails.push_back(static_cast<int>(take));
            load += take;
            owed -= take;
        }
    }
    if (regions.back().tasks.empty()) regions.pop_back();
    return regions;
}

Instance regionInstance(const Instance& instance, const Region& region, int index) {
    std::vector<int> nodes{0};
    nodes.insert(nodes.end(), region.tasks.begin(), region.tasks.end());
    std::vector<std::vector<double>> matrix(nodes.size(), std::vector<double>(nodes.size()));
    std::vector<Point3> coordinates;
    for (size_t a = 0; a < nodes.size(); ++a) {
        for (size_t b = 0; b < nodes.size(); ++b) matrix[a][b] = instance.cost(nodes[a], nodes[b]);
        if (instance.hasCoordinates()) coordinates.push_back(instance.coordinates()[static_cast<size_t>(nodes[a])]);
    }
    return Instance::fromMatrix(instance.name() + "/region-" + std::to_string(index + 1), std::move(matrix), region.nails,
                                instance.capacity(), std::move(coordinates), instance.dimensions(), instance.costSource());
}

Solution liftRegionSolution(const Region& region, const Solution& regionSolution) {
    Solution lifted = regionSolution;
    for (Tour& tour : lifted.tours)
        for (Visit& visit : tour.visits) visit.task = region.tasks.at(static_cast<size_t>(visit.task) - 1);
    return lifted;
}

}  // namespace gantryplan
