// A continued plan's SDVRP (StartState.h): the model, the one validator and the one cost
// evaluation with a start state, its file format and its metric closure.
#include <gtest/gtest.h>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/DeliveryFlow.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/ShortestPaths.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

namespace {
// Depot at the origin, tasks at x = 1, 2, 3 (demands 4, 6, 5, Q = 10); the tool rests at x = 2.5
// with 7 nails.
Instance lineFromStart(int magazine = 7) {
    const Instance line = Instance::fromCoordinates("line", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {4, 6, 5}, 10);
    return line.withStart(StartState{magazine, {2.5, 1.5, 0.5, 0.5}, Point3{2.5, 0, 0}});
}
bool mentions(const ValidationReport& r, const std::string& fragment) { return r.summary().find(fragment) != std::string::npos; }
}  // namespace

TEST(StartState, TheFirstTourLeavesFromTheStartWithTheMagazine) {
    const Instance inst = lineFromStart();
    // From the start: 3 (5 nails) and 2 (2 nails) = 7, home; then 2 (4) and 1 (4).
    const Solution ok{{Tour{{Visit::delivery(3, 5), Visit::delivery(2, 2)}}, Tour{{Visit::delivery(2, 4), Visit::delivery(1, 4)}}}};
    EXPECT_TRUE(validateSolution(inst, ok).valid()) << validateSolution(inst, ok).summary();
    EXPECT_DOUBLE_EQ(firstTourCost(inst, ok.tours[0]), 0.5 + 1 + 2);
    EXPECT_DOUBLE_EQ(tourCost(inst, ok, 0), 0.5 + 1 + 2);
    EXPECT_DOUBLE_EQ(tourCost(inst, ok, 1), 2 + 1 + 1);
    EXPECT_DOUBLE_EQ(solutionCost(inst, ok), 3.5 + 4);
    // Refilling first is a first tour with no visits: straight to the storage.
    const Solution home{{Tour{}, Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6)}}, Tour{{Visit::delivery(3, 5)}}}};
    EXPECT_TRUE(validateSolution(inst, home).valid()) << validateSolution(inst, home).summary();
    EXPECT_DOUBLE_EQ(solutionCost(inst, home), 2.5 + 4 + 6);
    // The start's magazine bounds the first tour; later tours carry Q; only the first may be empty.
    const Solution over{{Tour{{Visit::delivery(3, 5), Visit::delivery(2, 3)}}, Tour{{Visit::delivery(2, 3), Visit::delivery(1, 4)}}}};
    EXPECT_TRUE(mentions(validateSolution(inst, over), "tour 1 carries 8 nails, above the start's magazine 7"));
    const Solution emptyLater{{Tour{}, Tour{}, Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6)}}, Tour{{Visit::delivery(3, 5)}}}};
    EXPECT_TRUE(mentions(validateSolution(inst, emptyLater), "tour 2 delivers nothing"));
    // Without a first tour the tool never gets home.
    const Instance done = Instance::fromCoordinates("done", {{0, 0, 0}, {1, 0, 0}}, {0}, 10).withStart(StartState{3, {2, 1}, std::nullopt});
    EXPECT_TRUE(mentions(validateSolution(done, Solution{}), "no tour from the start"));
    EXPECT_TRUE(validateSolution(done, Solution{{Tour{}}}).valid());
    EXPECT_DOUBLE_EQ(solutionCost(done, Solution{{Tour{}}}), 2.0);
}

TEST(StartState, ABadStartIsRefusedByTheInstance) {
    const Instance line = Instance::fromCoordinates("line", {{0, 0, 0}, {1, 0, 0}}, {4}, 10);
    EXPECT_THROW(line.withStart(StartState{11, {1, 1}, std::nullopt}), InputError);  // more than Q
    EXPECT_THROW(line.withStart(StartState{-1, {1, 1}, std::nullopt}), InputError);
    EXPECT_THROW(line.withStart(StartState{3, {1}, std::nullopt}), InputError);      // a cost per node
    EXPECT_THROW(line.withStart(StartState{3, {1, -2}, std::nullopt}), InputError);
    EXPECT_THROW(line.start(), InternalError);
    EXPECT_EQ(line.firstTourCapacity(), 10);
    EXPECT_EQ(line.withStart(StartState{3, {1, 1}, std::nullopt}).firstTourCapacity(), 3);
}

TEST(StartState, InstanceAndSolutionFilesKeepTheStart) {
    const Instance inst = lineFromStart();
    const Instance back = instanceFromJson(instanceToJson(inst), "start.json");
    ASSERT_TRUE(back.hasStart());
    EXPECT_EQ(back.start().magazineNails, 7);
    EXPECT_EQ(back.start().costToNodeMetres, inst.start().costToNodeMetres);
    ASSERT_TRUE(back.start().position.has_value());
    EXPECT_DOUBLE_EQ(back.start().position->x, 2.5);
    nlohmann::json bad = instanceToJson(inst);
    bad["start"]["magazine_nails"] = 11;
    try {
        instanceFromJson(bad, "start.json");
        FAIL() << "a magazine above Q was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("start.json: field 'start.magazine_nails'"), std::string::npos) << e.what();
    }
    bad = instanceToJson(inst);
    bad["start"]["cost_m"].erase(0);
    EXPECT_THROW(instanceFromJson(bad, "start.json"), InputError);
    SolveResult r;
    r.solution = Solution{{Tour{}, Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6)}}, Tour{{Visit::delivery(3, 5)}}}};
    const nlohmann::json sol = solutionToJson(inst, r);
    EXPECT_EQ(sol["tours"][0]["from_start"], true);
    EXPECT_DOUBLE_EQ(sol["tours"][0]["distance_m"].get<double>(), 2.5);
    EXPECT_FALSE(sol["tours"][1].contains("from_start"));
    EXPECT_EQ(solutionFromJson(sol, "sol.json"), r.solution);
}

TEST(StartState, TheClosureReachesFromTheStartThroughOtherNodes) {
    // From the start, task 1 is 10 away directly but 2 + 1 through task 2, and the storage 9
    // directly but 2 + 1 through task 2 too.
    const Instance inst =
        Instance::fromMatrix("detour", {{0, 5, 1}, {5, 0, 1}, {1, 1, 0}}, {3, 3}, 10).withStart(StartState{6, {9, 10, 2}, std::nullopt});
    const ShortestPaths paths(inst);
    ASSERT_TRUE(paths.changedAnything());
    const Instance& closed = paths.closedInstance();
    ASSERT_TRUE(closed.hasStart());
    EXPECT_DOUBLE_EQ(closed.startCost(1), 3.0);
    EXPECT_DOUBLE_EQ(closed.startCost(0), 3.0);
    EXPECT_DOUBLE_EQ(closed.cost(0, 1), 2.0);
    // Expanded on the original matrix: the pass-through appears, the cost is the same.
    const Solution onClosure{{Tour{{Visit::delivery(1, 3), Visit::delivery(2, 3)}}}};
    const Solution expanded = paths.expand(onClosure);
    EXPECT_TRUE(validateSolution(inst, expanded).valid()) << validateSolution(inst, expanded).summary();
    EXPECT_DOUBLE_EQ(solutionCost(inst, expanded), solutionCost(closed, onClosure));
    EXPECT_EQ(expanded.tours[0].visits.front(), Visit::passingThrough(2));
    // A first tour that goes home at once keeps its (pass-through) way.
    const Solution home{{Tour{}, Tour{{Visit::delivery(1, 3), Visit::delivery(2, 3)}}}};
    const Solution homeExpanded = paths.expand(home);
    ASSERT_TRUE(validateSolution(inst, homeExpanded).valid()) << validateSolution(inst, homeExpanded).summary();
    EXPECT_DOUBLE_EQ(solutionCost(inst, homeExpanded), solutionCost(closed, home));
    EXPECT_EQ(homeExpanded.tours[0].visits, (std::vector<Visit>{Visit::passingThrough(2)}));
}

TEST(StartState, TheFirstTourSplitsWhereItsWayRunsThroughTheStorage) {
    // The start reaches task 1 cheapest through the storage: the first tour goes home (empty),
    // a new tour from the storage serves task 1.
    const Instance inst = Instance::fromMatrix("via-storage", {{0, 1}, {1, 0}}, {2}, 5).withStart(StartState{4, {1, 9}, std::nullopt});
    const ShortestPaths paths(inst);
    const Solution expanded = paths.expand(Solution{{Tour{{Visit::delivery(1, 2)}}}});
    ASSERT_EQ(expanded.tours.size(), 2u) << formatSolution(expanded, true);
    EXPECT_TRUE(expanded.tours[0].visits.empty());
    EXPECT_TRUE(validateSolution(inst, expanded).valid()) << validateSolution(inst, expanded).summary();
    EXPECT_DOUBLE_EQ(solutionCost(inst, expanded), 1 + 1 + 1);
}

TEST(StartState, NearestNeighbourSpendsTheMagazineFromTheStart) {
    const SolveResult r = NearestNeighbourSolver().solve(lineFromStart(), {});
    // Nearest to the start: 2 and 3 tie (lowest index first); from 2, 1 and 3 tie again.
    const Solution expected{{Tour{{Visit::delivery(2, 6), Visit::delivery(1, 1)}}, Tour{{Visit::delivery(1, 3), Visit::delivery(3, 5)}}}};
    EXPECT_EQ(r.solution, expected) << formatSolution(r.solution, true);
    const SolveResult empty = NearestNeighbourSolver().solve(lineFromStart(0), {});
    ASSERT_FALSE(empty.solution.tours.empty());
    EXPECT_TRUE(empty.solution.tours[0].visits.empty());  // nothing left: home first
    EXPECT_TRUE(validateSolution(lineFromStart(0), empty.solution).valid());
}

TEST(StartState, DeliveriesRespectEachRoutesOwnCapacity) {
    const std::vector<int> demand{0, 5, 5};
    EXPECT_FALSE(assignDeliveries({{1, 2}, {1, 2}}, demand, std::vector<int>{2, 7}).has_value());
    const auto nails = assignDeliveries({{1, 2}, {1, 2}}, demand, std::vector<int>{3, 7});
    ASSERT_TRUE(nails.has_value());
    EXPECT_EQ((*nails)[0][0] + (*nails)[0][1], 3);
    EXPECT_EQ((*nails)[1][0] + (*nails)[1][1], 7);
}
