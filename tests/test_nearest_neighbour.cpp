#include <gtest/gtest.h>

#include <cmath>

#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

// Depot (0,0); tasks 1 (1,0) demand 6, 2 (2,0) demand 6, 3 (0,3) demand 3; Q = 8.
// By hand: at depot the nearest is task 1 (1 m): deliver 6, magazine 2. Nearest with demand is
// task 2 (1 m): deliver 2, magazine empty, return (2 m). Tour 1 = 1 + 1 + 2 = 4 m.
// Tour 2 from depot: task 2 (2 m, remaining 4) beats task 3 (3 m): deliver 4, magazine 4; then
// task 3 (sqrt(13) m): deliver 3; return 3 m. Tour 2 = 2 + sqrt(13) + 3.
TEST(NearestNeighbour, HandComputedTinyInstance) {
    const Instance inst = Instance::fromCoordinates("tiny", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 3, 0}}, {6, 6, 3}, 8);
    const SolveResult r = NearestNeighbourSolver().solve(inst, {});
    const Solution expected{{Tour{{Visit::delivery(1, 6), Visit::delivery(2, 2)}},
                             Tour{{Visit::delivery(2, 4), Visit::delivery(3, 3)}}}};
    EXPECT_EQ(r.solution, expected) << formatSolution(r.solution);
    EXPECT_NEAR(r.cost, 4.0 + 2.0 + std::sqrt(13.0) + 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(r.cost, solutionCost(inst, r.solution));
    EXPECT_TRUE(validateSolution(inst, r.solution).valid());
    EXPECT_EQ(r.stats.status, SolveStatus::Feasible);
}

TEST(NearestNeighbour, TiesGoToLowestIndexAndZeroDemandIsSkipped) {
    // Tasks 1 and 2 are both 1 m from the depot; task 3 has no demand.
    const Instance inst = Instance::fromCoordinates("tie", {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {5, 5, 0}}, {2, 2, 0}, 10);
    const SolveResult r = NearestNeighbourSolver().solve(inst, {});
    ASSERT_EQ(r.solution.tours.size(), 1u);
    ASSERT_EQ(r.solution.tours[0].visits.size(), 2u);
    EXPECT_EQ(r.solution.tours[0].visits[0].task, 1);
    EXPECT_EQ(r.solution.tours[0].visits[1].task, 2);
}

TEST(NearestNeighbour, DemandAboveCapacityIsSplitAcrossTours) {
    const Instance inst = Instance::fromCoordinates("big", {{0, 0, 0}, {1, 0, 0}}, {25}, 10);
    const SolveResult r = NearestNeighbourSolver().solve(inst, {});
    ASSERT_EQ(r.solution.tours.size(), 3u);
    EXPECT_EQ(r.solution.tours[2].visits[0].nails, 5);
    EXPECT_TRUE(validateSolution(inst, r.solution).valid());
}
