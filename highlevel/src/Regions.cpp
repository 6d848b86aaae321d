#include "gantryplan/highlevel/Regions.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/GiantTour.h"

namespace gantryplan {
namespace {

// Hands `onPiece(task, nails, startsPiece)` the tasks of `order` with their demands cut into pieces:
// the first of `firstPieceNails` (when > 0), then pieces of `pieceNails` each (the last what is
// left). A task on a cut comes twice, the end of one piece and the start of the next.
template <typename OnPiece>
void cutIntoPieces(const Instance& instance, const std::vector<int>& order, long long firstPieceNails, long long pieceNails,
                   OnPiece onPiece) {
    long long room = 0;  // nails the current piece still takes
    long long nextPiece = firstPieceNails > 0 ? firstPieceNails : pieceNails;
    bool started = false;
    for (const int task : order) {
        long long owed = instance.demand(task);
        while (owed > 0) {
            const bool starts = !started || room == 0;
            if (starts) room = nextPiece, nextPiece = pieceNails, started = true;
            const long long take = std::min(owed, room);
            onPiece(task, static_cast<int>(take), starts);
            room -= take, owed -= take;
        }
    }
}

// The nails of the first piece: a continued plan's first tour carries the start's magazine.
long long firstPieceNails(const Instance& instance) { return instance.hasStart() ? instance.firstTourCapacity() : 0; }

// What the tours cost when `order` is cut into full magazines from its start: Beasley's split with
// every cut forced to where a magazine runs out; from a start state the first magazine is the
// start's and its tour begins there (a start with an empty magazine goes straight to the storage).
double wholeMagazineSplitCost(const Instance& instance, const std::vector<int>& order) {
    const long long startNails = firstPieceNails(instance);
    const bool fromStart = startNails > 0;
    double cost = instance.hasStart() && !fromStart ? instance.startCost(0) : 0.0;
    int at = 0, pieces = 0;
    cutIntoPieces(instance, order, startNails, instance.capacity(), [&](int task, int, bool startsTour) {
        if (startsTour && at != 0) cost += instance.cost(at, 0), at = 0;
        if (startsTour && pieces++ == 0 && fromStart) cost += instance.startCost(task);
        else cost += instance.cost(at, task);
        at = task;
    });
    return cost + instance.cost(at, 0);
}

}  // namespace

std::vector<std::vector<int>> stripOrders(const Instance& instance) {
    if (!instance.hasCoordinates()) return {};
    const std::vector<Point3>& at = instance.coordinates();
    std::vector<int> owed;
    for (int task = 1; task <= instance.numTasks(); ++task)
        if (instance.demand(task) > 0) owed.push_back(task);
    if (owed.empty()) return {};
    const auto [low, high] = std::minmax_element(owed.begin(), owed.end(), [&](int a, int b) { return at[a].y < at[b].y; });
    const double bottom = at[*low].y, height = at[*high].y - bottom;
    if (!(height > 0)) return {};
    std::vector<std::vector<int>> orders;
    for (const int strips : {2, 3}) {
        std::vector<std::vector<int>> strip(static_cast<size_t>(strips));
        for (const int task : owed)
            strip[static_cast<size_t>(std::min(strips - 1, static_cast<int>((at[task].y - bottom) / height * strips)))].push_back(task);
        for (const bool ascendingFirst : {false, true}) {
            std::vector<int> order;
            bool ascending = ascendingFirst;
            for (std::vector<int> tasks : strip) {
                std::stable_sort(tasks.begin(), tasks.end(),
                                 [&](int a, int b) { return ascending ? at[a].x < at[b].x : at[a].x > at[b].x; });
                order.insert(order.end(), tasks.begin(), tasks.end());
                ascending = !ascending;
            }
            orders.push_back(std::move(order));
        }
    }
    return orders;
}

std::vector<std::vector<int>> regionOrders(const Instance& instance, int count) {
    if (count < 1) throw InputError("regions: the cut count must be at least 1, got " + std::to_string(count));
    const std::vector<int> tour = giantTour(instance);
    const size_t n = tour.size();
    const std::vector<int> cycles[2] = {tour, std::vector<int>(tour.rbegin(), tour.rend())};
    // Every rotation of the closed tour in both directions, in the order regionOrder has always
    // tried them (forward from the first task, then reversed), with its split's cost.
    struct Candidate {
        bool reversed;
        size_t start;
        double cost;
    };
    auto orderOf = [&](const Candidate& c) {
        const std::vector<int>& cycle = cycles[c.reversed];
        std::vector<int> order(n);
        std::rotate_copy(cycle.begin(), cycle.begin() + static_cast<std::ptrdiff_t>(c.start), cycle.end(), order.begin());
        return order;
    };
    std::vector<Candidate> candidates;
    for (const bool reversed : {false, true})
        for (size_t start = 0; start < n; ++start) {
            Candidate c{reversed, start, 0.0};
            c.cost = wholeMagazineSplitCost(instance, orderOf(c));
            candidates.push_back(c);
        }
    // Where each candidate's regions begin, in nails along the forward tour (mod its total): two
    // orders whose cuts lie close together cut the frame into nearly the same regions.
    std::vector<long long> before(n + 1, 0);
    for (size_t p = 0; p < n; ++p) before[p + 1] = before[p] + instance.demand(tour[p]);
    const long long total = std::max(1LL, before[n]);
    const long long startNails = firstPieceNails(instance);
    auto cutsOf = [&](const Candidate& c) {
        std::vector<long long> cuts;
        const long long origin = c.reversed ? before[n - c.start] : before[c.start];
        for (long long along = 0; along < total; along += cuts.size() == 1 && startNails > 0 ? startNails : instance.capacity())
            cuts.push_back(((c.reversed ? origin - along : origin + along) % total + total) % total);
        return cuts;
    };
    auto meanDistance = [&](const std::vector<long long>& from, const std::vector<long long>& to) {
        double sum = 0.0;
        for (const long long a : from) {
            long long nearest = total;
            for (const long long b : to) {
                const long long d = std::llabs(a - b) % total;
                nearest = std::min(nearest, std::min(d, total - d));
            }
            sum += static_cast<double>(nearest);
        }
        return sum / static_cast<double>(std::max<size_t>(1, from.size()));
    };
    std::vector<std::vector<int>> orders;
    std::vector<std::vector<long long>> chosenCuts;
    const double apart = 0.25 * static_cast<double>(instance.capacity());
    auto farFromChosen = [&](const Candidate& c) {
        if (chosenCuts.empty()) return true;
        const std::vector<long long> cuts = cutsOf(c);
        for (const auto& chosen : chosenCuts)
            if (meanDistance(cuts, chosen) < apart) return false;
        return true;
    };
    while (static_cast<int>(orders.size()) < count) {
        const Candidate* best = nullptr;
        for (const Candidate& c : candidates)
            if ((!best || c.cost < best->cost - 1e-9) && farFromChosen(c)) best = &c;
        if (!best) break;  // every further cut lies close to one already taken
        orders.push_back(orderOf(*best));
        std::vector<long long> cuts = cutsOf(*best);
        if (cuts.size() == 1) break;  // one region: every order cuts the same
        chosenCuts.push_back(std::move(cuts));
    }
    return orders;
}

std::vector<int> regionOrder(const Instance& instance) { return regionOrders(instance, 1).front(); }

std::vector<Region> cutRegions(const Instance& instance, int count) {
    if (count < 1) throw InputError("regions: the region count must be at least 1, got " + std::to_string(count));  // before the tour's work
    return cutRegions(instance, count, regionOrder(instance));
}

std::vector<Region> cutRegions(const Instance& instance, int count, const std::vector<int>& order) {
    if (count < 1) throw InputError("regions: the region count must be at least 1, got " + std::to_string(count));
    const long long startNails = firstPieceNails(instance);
    const long long owed = std::max(0LL, instance.totalDemand() - startNails);  // after the start's magazine
    const long long tours = (owed + instance.capacity() - 1) / instance.capacity();
    const long long magazines = std::max(1LL, (tours + count - 1) / count);

    std::vector<Region> regions;
    cutIntoPieces(instance, order, startNails, magazines * instance.capacity(),
                  [&](int task, int nails, bool startsRegion) {
                      if (startsRegion) {
                          regions.emplace_back();
                          regions.back().continuesStart = startNails > 0 && regions.size() == 1;
                      }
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
    Instance part = Instance::fromMatrix(instance.name() + "/region-" + std::to_string(index + 1), std::move(matrix), region.nails,
                                         instance.capacity(), std::move(coordinates), instance.dimensions(), instance.costSource());
    if (!region.continuesStart) return part;
    StartState start = instance.start();
    std::vector<double> costs;
    for (const int node : nodes) costs.push_back(instance.startCost(node));
    start.costToNodeMetres = std::move(costs);
    return part.withStart(std::move(start));
}

Solution liftRegionSolution(const Region& region, const Solution& regionSolution) {
    Solution lifted = regionSolution;
    for (Tour& tour : lifted.tours)
        for (Visit& visit : tour.visits) visit.task = region.tasks.at(static_cast<size_t>(visit.task) - 1);
    return lifted;
}

}  // namespace gantryplan
