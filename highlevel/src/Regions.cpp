#include "highlevel/Regions.h"

#include <algorithm>
#include <string>

#include "core/Error.h"
#include "highlevel/GiantTour.h"

namespace gantryplan {
namespace {

// Hands `onPiece(task, nails, startsPiece)` the tasks of `order` with their demands cut into pieces
// of `pieceNails` each (the last what is left): a task on a cut comes twice, the end of one piece
// and the start of the next.
template <typename OnPiece>
void cutIntoPieces(const Instance& instance, const std::vector<int>& order, long long pieceNails, OnPiece onPiece) {
    long long load = 0;
    bool first = true;
    for (const int task : order) {
        long long owed = instance.demand(task);
        while (owed > 0) {
            const bool starts = first || load == pieceNails;
            if (starts) load = 0, first = false;
            const long long take = std::min(owed, pieceNails - load);
            onPiece(task, static_cast<int>(take), starts);
            load += take, owed -= take;
        }
    }
}

// What the tours cost when `order` is cut into full magazines from its start: Beasley's split with
// every cut forced to where a magazine runs out.
double wholeMagazineSplitCost(const Instance& instance, const std::vector<int>& order) {
    double cost = 0;
    int at = 0;
    cutIntoPieces(instance, order, instance.capacity(), [&](int task, int, bool startsTour) {
        if (startsTour && at != 0) cost += instance.cost(at, 0), at = 0;
        cost += instance.cost(at, task), at = task;
    });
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

    std::vector<Region> regions;
    cutIntoPieces(instance, order, magazines * instance.capacity(), [&](int task, int nails, bool startsRegion) {
        if (startsRegion) regions.emplace_back();
        regions.back().tasks.push_back(task);
        regions.back().nails.push_back(nails);
    });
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
