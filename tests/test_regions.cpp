// Regions (highlevel/Regions.h, GiantTour.h): how a large frame is cut for region-by-region decoding.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "FrameHelpers.h"
#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/GiantTour.h"
#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

TEST(Regions, EveryNailFallsInExactlyOneRegionOfWholeMagazines) {
    Rng rng(4);
    std::vector<Instance> instances{test::frameOfAbout(FrameKind::Floor, 200, 123, 0),
                                    test::frameOfAbout(FrameKind::Wall, 100, 123, 1),
                                    test::frameOfAbout(FrameKind::Multi, 150, 123, 2), test::randomInstance(rng, 60, 7, 15)};
    for (const Instance& instance : instances) {
        for (const int count : {1, 2, 3, 7}) {
            SCOPED_TRACE(instance.name() + ", " + std::to_string(count) + " regions");
            const auto regions = cutRegions(instance, count);
            ASSERT_FALSE(regions.empty());
            EXPECT_LE(static_cast<int>(regions.size()), count);
            const int magazines = (instance.minimumTours() + count - 1) / count;
            std::map<int, int> served;
            for (size_t r = 0; r < regions.size(); ++r) {
                ASSERT_EQ(regions[r].tasks.size(), regions[r].nails.size());
                int load = 0;
                for (size_t k = 0; k < regions[r].tasks.size(); ++k) {
                    EXPECT_GT(regions[r].nails[k], 0);
                    served[regions[r].tasks[k]] += regions[r].nails[k];
                    load += regions[r].nails[k];
                }
                // Whole magazines but for the last region, which carries what is left.
                if (r + 1 < regions.size()) EXPECT_EQ(load, magazines * instance.capacity());
                else EXPECT_LE(load, magazines * instance.capacity());
            }
            for (int task = 1; task <= instance.numTasks(); ++task) EXPECT_EQ(served[task], instance.demand(task)) << "task " << task;
            EXPECT_EQ(cutRegions(instance, count).size(), regions.size());  // deterministic
        }
    }
}

TEST(GiantTour, IsEveryTaskOnceAndNoTwoOptOrSingleTaskMoveShortensIt) {
    Rng rng(12);
    for (const Instance& instance : {test::randomInstance(rng, 60, 7, 15), test::frameOfAbout(FrameKind::Wall, 100, 123, 3)}) {
        SCOPED_TRACE(instance.name());
        std::vector<int> tour = giantTour(instance);
        std::vector<int> sorted = tour;
        std::sort(sorted.begin(), sorted.end());
        std::vector<int> all(static_cast<size_t>(instance.numTasks()));
        std::iota(all.begin(), all.end(), 1);
        ASSERT_EQ(sorted, all);
        EXPECT_EQ(giantTour(instance), tour);  // deterministic
        tour.insert(tour.begin(), 0);
        const double cost = giantTourCost(instance, {tour.begin() + 1, tour.end()});
        const auto costOf = [&](const std::vector<int>& cycle) { return giantTourCost(instance, {cycle.begin() + 1, cycle.end()}); };
        for (size_t i = 1; i < tour.size(); ++i)
            for (size_t j = i + 1; j < tour.size(); ++j) {
                std::vector<int> reversed = tour;
                std::reverse(reversed.begin() + static_cast<std::ptrdiff_t>(i), reversed.begin() + static_cast<std::ptrdiff_t>(j) + 1);
                ASSERT_GE(costOf(reversed), cost - 1e-6) << "2-opt " << i << ".." << j;
                std::vector<int> moved = tour;
                const int task = moved[i];
                moved.erase(moved.begin() + static_cast<std::ptrdiff_t>(i));
                moved.insert(moved.begin() + static_cast<std::ptrdiff_t>(j), task);
                ASSERT_GE(costOf(moved), cost - 1e-6) << "move " << i << " to " << j;
            }
    }
}

TEST(GiantTour, TinyInstancesAreEveryTaskOnce) {
    Rng rng(13);
    for (const int n : {1, 2, 3, 4, 5}) {
        const Instance instance = test::randomInstance(rng, n, 10, 5);
        std::vector<int> tour = giantTour(instance);
        std::sort(tour.begin(), tour.end());
        std::vector<int> all(static_cast<size_t>(n));
        std::iota(all.begin(), all.end(), 1);
        EXPECT_EQ(tour, all) << n << " tasks";
    }
}

TEST(Regions, CutsWhereWholeMagazinesMakeTheShortestToursNotAcrossAGroupOfTasks) {
    // Two groups of three tasks on either side of the storage, each group exactly one magazine:
    // every start of the closed tour but one cuts a group in two, so each region is one group.
    const Instance instance = Instance::fromCoordinates(
        "groups", {{0, 0, 0}, {10, 0, 0}, {-10, 1, 0}, {10, 1, 0}, {-11, 0, 0}, {11, 0, 0}, {-10, 0, 0}}, {4, 4, 4, 4, 4, 4}, 12);
    const auto regions = cutRegions(instance, 2);
    ASSERT_EQ(regions.size(), 2u);
    std::vector<std::vector<int>> groups;
    for (const Region& region : regions) {
        std::vector<int> tasks = region.tasks;
        std::sort(tasks.begin(), tasks.end());
        groups.push_back(tasks);
        EXPECT_EQ(region.nails, (std::vector<int>{4, 4, 4}));
    }
    std::sort(groups.begin(), groups.end());
    EXPECT_EQ(groups, (std::vector<std::vector<int>>{{1, 3, 5}, {2, 4, 6}}));
    // With Q = 7 each region carries two magazines (14 nails): the cut falls inside a task, which is
    // split between the two regions.
    const auto split = cutRegions(instance.withCapacity(7), 2);
    ASSERT_EQ(split.size(), 2u);
    EXPECT_EQ(split[0].tasks.back(), split[1].tasks.front());
    EXPECT_EQ(split[0].nails.back() + split[1].nails.front(), 4);
}

TEST(Regions, ARegionIsAnInstanceOfItsOwnWhoseToursLiftBackValid) {
    const Instance instance = test::frameOfAbout(FrameKind::Floor, 100, 123, 0);
    const auto regions = cutRegions(instance, instance.minimumTours());
    ASSERT_EQ(static_cast<int>(regions.size()), instance.minimumTours());
    ASSERT_GT(regions.size(), 1u);
    Solution whole;
    for (size_t r = 0; r < regions.size(); ++r) {
        const Instance part = regionInstance(instance, regions[r], static_cast<int>(r));
        ASSERT_EQ(part.numTasks(), static_cast<int>(regions[r].tasks.size()));
        for (int a = 0; a < part.numNodes(); ++a)
            for (int b = 0; b < part.numNodes(); ++b) {
                const int pa = a == 0 ? 0 : regions[r].tasks[static_cast<size_t>(a) - 1];
                const int pb = b == 0 ? 0 : regions[r].tasks[static_cast<size_t>(b) - 1];
                ASSERT_EQ(part.cost(a, b), instance.cost(pa, pb));
            }
        EXPECT_EQ(part.coordinates()[1].x, instance.coordinates()[static_cast<size_t>(regions[r].tasks[0])].x);
        // One task per tour, full loads where a task has them: a valid solution of the region.
        Solution s;
        for (int t = 1; t <= part.numTasks(); ++t)
            for (int left = part.demand(t); left > 0; left -= std::min(left, part.capacity()))
                s.tours.push_back(Tour{{Visit::delivery(t, std::min(left, part.capacity()))}});
        ASSERT_TRUE(validateSolution(part, s).valid());
        for (Tour& tour : liftRegionSolution(regions[r], s).tours) whole.tours.push_back(tour);
    }
    const ValidationReport report = validateSolution(instance, whole);
    EXPECT_TRUE(report.valid()) << report.summary();
}

TEST(Regions, FurtherOrdersCutTheSameClosedTourIntoOtherRegions) {
    Rng rng(5);
    std::vector<Instance> instances{test::frameOfAbout(FrameKind::Floor, 100, 123, 0),
                                    test::frameOfAbout(FrameKind::Wall, 100, 123, 1),
                                    test::frameOfAbout(FrameKind::Multi, 150, 123, 2), test::randomInstance(rng, 60, 7, 15)};
    for (const Instance& instance : instances) {
        SCOPED_TRACE(instance.name());
        const auto orders = regionOrders(instance, 3);
        ASSERT_GE(orders.size(), 2u);
        ASSERT_LE(orders.size(), 3u);
        EXPECT_EQ(orders.front(), regionOrder(instance));
        EXPECT_EQ(regionOrders(instance, 3), orders);  // deterministic
        // Each order is the first one's closed tour, rotated and perhaps reversed.
        const std::vector<int>& first = orders.front();
        std::vector<std::set<std::set<std::pair<int, int>>>> regionsOf;  // each order's regions as sets of (task, nails)
        for (const std::vector<int>& order : orders) {
            ASSERT_EQ(order.size(), first.size());
            const size_t at = static_cast<size_t>(std::find(first.begin(), first.end(), order.front()) - first.begin());
            ASSERT_LT(at, first.size());
            const bool forward = order.size() < 2 || order[1] == first[(at + 1) % first.size()];
            for (size_t k = 0; k < order.size(); ++k)
                EXPECT_EQ(order[k], first[forward ? (at + k) % first.size() : (at + first.size() - k) % first.size()]) << k;
            // Cut along it, every nail is served once; the regions (task, nails) differ between orders.
            const auto regions = cutRegions(instance, instance.minimumTours(), order);
            std::map<int, int> served;
            std::set<std::set<std::pair<int, int>>> partition;
            for (const Region& region : regions) {
                std::set<std::pair<int, int>> pieces;
                for (size_t k = 0; k < region.tasks.size(); ++k) {
                    served[region.tasks[k]] += region.nails[k];
                    pieces.insert({region.tasks[k], region.nails[k]});
                }
                partition.insert(pieces);
            }
            for (int task = 1; task <= instance.numTasks(); ++task) EXPECT_EQ(served[task], instance.demand(task)) << task;
            regionsOf.push_back(partition);
        }
        for (size_t a = 0; a < regionsOf.size(); ++a)
            for (size_t b = a + 1; b < regionsOf.size(); ++b) EXPECT_NE(regionsOf[a], regionsOf[b]) << a << " " << b;
    }
    // A frame of one magazine is one region however it is cut: one order.
    const Instance oneMagazine = test::randomInstance(rng, 30, 1000, 15);
    EXPECT_EQ(regionOrders(oneMagazine, 3).size(), 1u);
    EXPECT_THROW(regionOrders(oneMagazine, 0), InputError);
}

TEST(Regions, StripOrdersRunAlongXInStripsOfYAndBackServingEveryOwedTaskOnce) {
    for (const Instance& instance :
         {test::frameOfAbout(FrameKind::Floor, 200, 123, 0), test::frameOfAbout(FrameKind::Wall, 200, 123, 1)}) {
        SCOPED_TRACE(instance.name());
        const auto orders = stripOrders(instance);
        ASSERT_EQ(orders.size(), 4u);  // two and three strips, each started both ways
        EXPECT_EQ(stripOrders(instance), orders);
        std::vector<int> owed;
        for (int task = 1; task <= instance.numTasks(); ++task)
            if (instance.demand(task) > 0) owed.push_back(task);
        const auto& at = instance.coordinates();
        for (size_t o = 0; o < orders.size(); ++o) {
            std::vector<int> sorted = orders[o];
            std::sort(sorted.begin(), sorted.end());
            EXPECT_EQ(sorted, owed) << o;
            // Along the order y never falls back a strip, and x runs one way within a strip and
            // the other way in the next.
            const int strips = o < 2 ? 2 : 3;
            double low = 1e300, high = -1e300;
            for (const int task : owed) low = std::min(low, at[task].y), high = std::max(high, at[task].y);
            auto stripOf = [&](int task) { return std::min(strips - 1, static_cast<int>((at[task].y - low) / (high - low) * strips)); };
            std::set<int> directions;
            for (size_t k = 1; k < orders[o].size(); ++k) {
                const int a = orders[o][k - 1], b = orders[o][k];
                ASSERT_LE(stripOf(a), stripOf(b)) << k;
                if (stripOf(a) != stripOf(b) || at[a].x == at[b].x) continue;
                const bool ascending = at[b].x > at[a].x;
                EXPECT_EQ(ascending, ((stripOf(a) % 2 == 0) == (o % 2 == 1))) << o << " " << k;
                directions.insert(ascending);
            }
            EXPECT_EQ(directions.size(), 2u) << o;
            // Cut along it, every nail is served once.
            std::map<int, int> served;
            for (const Region& region : cutRegions(instance, instance.minimumTours(), orders[o]))
                for (size_t k = 0; k < region.tasks.size(); ++k) served[region.tasks[k]] += region.nails[k];
            for (const int task : owed) EXPECT_EQ(served[task], instance.demand(task)) << task;
        }
    }
    // Without coordinates, or with every task on one row, there are no strips.
    Rng rng(9);
    const Instance instance = test::randomInstance(rng, 40, 10, 5);
    EXPECT_TRUE(stripOrders(Instance::fromMatrix("m", instance.matrixRows(),
                                                 std::vector<int>(instance.demands().begin() + 1, instance.demands().end()), instance.capacity()))
                    .empty());
    std::vector<Point3> row{{0, 0, 0}};
    for (int k = 1; k <= 6; ++k) row.push_back({static_cast<double>(k), 1, 0});
    EXPECT_TRUE(stripOrders(Instance::fromCoordinates("row", row, std::vector<int>(6, 3), 10)).empty());
}

TEST(Regions, AnInstanceWithoutCoordinatesIsCutByItsMatrixAlone) {
    Rng rng(9);
    const Instance instance = test::randomInstance(rng, 40, 10, 5);
    const Instance noCoordinates = Instance::fromMatrix("m", instance.matrixRows(), std::vector<int>(instance.demands().begin() + 1, instance.demands().end()),
                                                        instance.capacity());
    const auto regions = cutRegions(noCoordinates, 2);
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_FALSE(regionInstance(noCoordinates, regions[0], 0).hasCoordinates());
    EXPECT_EQ(regionOrder(noCoordinates), regionOrder(instance));  // the order reads the matrix only
}

TEST(Regions, RefusesWhatItCannotCut) {
    Rng rng(9);
    const Instance instance = test::randomInstance(rng, 20, 10, 5);
    EXPECT_THROW(cutRegions(instance, 0), InputError);
}

TEST(Regions, AContinuedPlansFirstRegionIsTheStartsMagazineFromTheStart) {
    const Instance frame = test::frameOfAbout(FrameKind::Floor, 100, 123, 4);
    // The tool stands over a task far along the frame with some nails left.
    const int over = frame.numTasks() / 2;
    for (const int magazine : {0, 7, frame.capacity()}) {
        SCOPED_TRACE("magazine " + std::to_string(magazine));
        const Instance continued = test::withStartAt(frame, frame.coordinates()[static_cast<size_t>(over)], magazine);
        const std::vector<Region> regions = cutRegions(continued, frame.minimumTours());
        ASSERT_FALSE(regions.empty());
        std::map<int, int> served;
        for (size_t r = 0; r < regions.size(); ++r) {
            EXPECT_EQ(regions[r].continuesStart, magazine > 0 && r == 0);
            int load = 0;
            for (size_t k = 0; k < regions[r].tasks.size(); ++k) served[regions[r].tasks[k]] += regions[r].nails[k], load += regions[r].nails[k];
            // The start's magazine first, then one full magazine each but the last.
            if (regions[r].continuesStart) {
                EXPECT_EQ(load, magazine);
            } else if (r + 1 < regions.size()) {
                EXPECT_EQ(load, frame.capacity());
            }
            const Instance part = regionInstance(continued, regions[r], static_cast<int>(r));
            EXPECT_EQ(part.hasStart(), regions[r].continuesStart);
            if (!part.hasStart()) continue;
            EXPECT_EQ(part.firstTourCapacity(), magazine);
            for (int k = 0; k < part.numNodes(); ++k)
                EXPECT_EQ(part.startCost(k), continued.startCost(k == 0 ? 0 : regions[r].tasks[static_cast<size_t>(k) - 1]));
        }
        for (int task = 1; task <= frame.numTasks(); ++task) EXPECT_EQ(served[task], frame.demand(task)) << "task " << task;
    }
    // The order reads the start: from over the frame's farthest two tasks apart, the start's
    // magazine serves different tasks.
    auto firstRegionFrom = [&](int task) {
        return cutRegions(test::withStartAt(frame, frame.coordinates()[static_cast<size_t>(task)], 20), frame.minimumTours()).front().tasks;
    };
    int a = 1, b = 1;
    for (int i = 1; i <= frame.numTasks(); ++i)
        for (int j = 1; j <= frame.numTasks(); ++j)
            if (frame.cost(i, j) > frame.cost(a, b)) a = i, b = j;
    EXPECT_NE(firstRegionFrom(a), firstRegionFrom(b));
}
