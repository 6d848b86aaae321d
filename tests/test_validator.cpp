#include <gtest/gtest.h>

#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Validator.h"

using namespace gantryplan;

namespace {
// Depot at the origin, tasks on a line at x = 1, 2, 3; demands 4, 6, 5; Q = 10.
Instance lineInstance() {
    return Instance::fromCoordinates("line", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {4, 6, 5}, 10);
}
Solution validSplit() {
    // Task 2 split 4 + 2 over the two tours.
    return Solution{{Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6)}}, Tour{{Visit::delivery(3, 5)}}}};
}
bool mentions(const ValidationReport& r, const std::string& fragment) {
    return r.summary().find(fragment) != std::string::npos;
}
}  // namespace

TEST(Validator, AcceptsValidSolutions) {
    const Instance inst = lineInstance();
    EXPECT_TRUE(validateSolution(inst, validSplit()).valid());
    const Solution split{{Tour{{Visit::delivery(1, 4), Visit::delivery(2, 4)}},
                          Tour{{Visit::delivery(3, 5), Visit::delivery(2, 2)}}}};
    EXPECT_TRUE(validateSolution(inst, split).valid()) << validateSolution(inst, split).summary();
    const Solution withPass{{Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6)}},
                             Tour{{Visit::passingThrough(1), Visit::delivery(3, 5)}}}};
    EXPECT_TRUE(validateSolution(inst, withPass).valid());
}

TEST(Validator, RejectsUnderAndOverDelivery) {
    const Instance inst = lineInstance();
    Solution under = validSplit();
    under.tours[1].visits[0].nails = 4;
    const auto r1 = validateSolution(inst, under);
    EXPECT_FALSE(r1.valid());
    EXPECT_TRUE(mentions(r1, "task 3 receives 4 nails, demand is 5"));
    Solution over = validSplit();
    over.tours[1].visits.push_back(Visit::delivery(1, 1));
    EXPECT_TRUE(mentions(validateSolution(inst, over), "task 1 receives 5 nails"));
    Solution missing{{Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6)}}}};
    EXPECT_TRUE(mentions(validateSolution(inst, missing), "task 3 receives 0 nails"));
}

TEST(Validator, RejectsNonPositiveDeliveries) {
    const Instance inst = lineInstance();
    Solution zero = validSplit();
    zero.tours[1].visits.push_back(Visit::delivery(1, 0));
    EXPECT_TRUE(mentions(validateSolution(inst, zero), "a delivery must be > 0"));
    Solution negative{{Tour{{Visit::delivery(1, 5), Visit::delivery(2, 6), Visit::delivery(1, -1)}},
                       Tour{{Visit::delivery(3, 5)}}}};
    EXPECT_FALSE(validateSolution(inst, negative).valid());
    Solution badPass = validSplit();
    badPass.tours[1].visits.insert(badPass.tours[1].visits.begin(), Visit{1, 2, true});
    EXPECT_TRUE(mentions(validateSolution(inst, badPass), "pass-through but delivers"));
}

TEST(Validator, RejectsOverCapacity) {
    const Instance inst = lineInstance();
    const Solution one{{Tour{{Visit::delivery(1, 4), Visit::delivery(2, 6), Visit::delivery(3, 5)}}}};
    EXPECT_TRUE(mentions(validateSolution(inst, one), "carries 15 nails, above the capacity 10"));
}

TEST(Validator, RejectsDepotInsideTourBadIdsAndEmptyTours) {
    const Instance inst = lineInstance();
    Solution depot = validSplit();
    depot.tours[0].visits.insert(depot.tours[0].visits.begin() + 1, Visit::delivery(0, 1));
    EXPECT_TRUE(mentions(validateSolution(inst, depot), "is the depot"));
    Solution outside = validSplit();
    outside.tours[1].visits.push_back(Visit::delivery(4, 1));
    EXPECT_TRUE(mentions(validateSolution(inst, outside), "outside 1..3"));
    Solution empty = validSplit();
    empty.tours.push_back(Tour{});
    EXPECT_TRUE(mentions(validateSolution(inst, empty), "tour 3 delivers nothing"));
    Solution onlyPass = validSplit();
    onlyPass.tours.push_back(Tour{{Visit::passingThrough(2)}});
    EXPECT_TRUE(mentions(validateSolution(inst, onlyPass), "tour 3 delivers nothing"));
}

TEST(CostEvaluator, SumsDepotToDepotLegs) {
    const Instance inst = lineInstance();
    // Tour 1: 0-1-2-0 = 1 + 1 + 2; tour 2: 0-3-0 = 6.
    EXPECT_DOUBLE_EQ(tourCost(inst, validSplit().tours[0]), 4.0);
    EXPECT_DOUBLE_EQ(solutionCost(inst, validSplit()), 10.0);
    EXPECT_DOUBLE_EQ(tourCost(inst, Tour{}), 0.0);
}
