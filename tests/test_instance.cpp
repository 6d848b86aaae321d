#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/Instance.h"

using namespace gantryplan;

namespace {
std::vector<Point3> square() { return {{0, 0, 0}, {3, 0, 0}, {3, 4, 0}, {0, 4, 0}}; }

void expectRejected(const std::function<void()>& build, const std::string& fragment) {
    try {
        build();
        FAIL() << "expected rejection mentioning '" << fragment << "'";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}
}  // namespace

TEST(Instance, EuclideanMatrixFromCoordinates) {
    const Instance inst = Instance::fromCoordinates("sq", square(), {1, 2, 3}, 10);
    EXPECT_EQ(inst.numTasks(), 3);
    EXPECT_EQ(inst.numNodes(), 4);
    EXPECT_EQ(inst.totalDemand(), 6);
    EXPECT_EQ(inst.demand(0), 0);
    EXPECT_DOUBLE_EQ(inst.cost(0, 2), 5.0);
    EXPECT_DOUBLE_EQ(inst.cost(2, 0), 5.0);
    EXPECT_DOUBLE_EQ(inst.cost(1, 1), 0.0);
    EXPECT_EQ(inst.minimumTours(), 1);
    EXPECT_TRUE(inst.satisfiesTriangleInequality());
    EXPECT_EQ(inst.costSource(), "euclidean");
}

TEST(Instance, ThreeDimensionalAndRoundedDistances) {
    const Instance flat = Instance::fromCoordinates("a", {{0, 0, 0}, {1, 1, 5}}, {1}, 1, 2);
    EXPECT_DOUBLE_EQ(flat.cost(0, 1), std::sqrt(2.0));
    const Instance space = Instance::fromCoordinates("b", {{0, 0, 0}, {1, 1, 5}}, {1}, 1, 3);
    EXPECT_DOUBLE_EQ(space.cost(0, 1), std::sqrt(27.0));
    const Instance rounded = Instance::fromCoordinates("c", {{0, 0, 0}, {2.5, 0, 0}}, {1}, 1, 2, DistanceRounding::Nearest);
    EXPECT_DOUBLE_EQ(rounded.cost(0, 1), 3.0);  // half away from zero
}

TEST(Instance, ExplicitMatrix) {
    const Instance inst = Instance::fromMatrix("m", {{0, 1, 2}, {1, 0, 9}, {2, 9, 0}}, {4, 5}, 7);
    EXPECT_DOUBLE_EQ(inst.cost(1, 2), 9.0);
    EXPECT_FALSE(inst.satisfiesTriangleInequality());
    EXPECT_FALSE(inst.hasCoordinates());
    EXPECT_EQ(inst.minimumTours(), 2);
    const Instance other = inst.withCostMatrix({{0, 1, 2}, {1, 0, 3}, {2, 3, 0}}, "rrtstar");
    EXPECT_DOUBLE_EQ(other.cost(1, 2), 3.0);
    EXPECT_EQ(other.costSource(), "rrtstar");
}

TEST(Instance, RejectsBadData) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    expectRejected([] { Instance::fromCoordinates("q0", square(), {1, 2, 3}, 0); }, "capacity");
    expectRejected([] { Instance::fromCoordinates("qneg", square(), {1, 2, 3}, -5); }, "capacity");
    expectRejected([] { Instance::fromCoordinates("d", square(), {1, -2, 3}, 10); }, "negative demand");
    expectRejected([] { Instance::fromCoordinates("size", square(), {1, 2}, 10); }, "expected 3 node coordinates");
    expectRejected([&] { Instance::fromCoordinates("nan", {{0, 0, 0}, {nan, 0, 0}}, {1}, 10); }, "coordinate of node 1 is nan, must be finite");
    expectRejected([] { Instance::fromMatrix("ns", {{0, 1}, {1}}, {1}, 10); }, "not square");
    expectRejected([] { Instance::fromMatrix("rows", {{0, 1}, {1, 0}}, {1, 1}, 10); }, "rows");
    expectRejected([] { Instance::fromMatrix("neg", {{0, -1}, {1, 0}}, {1}, 10); }, "cost(0,1) is -1, must be finite, >= 0");
    expectRejected([&] { Instance::fromMatrix("inf", {{0, inf}, {1, 0}}, {1}, 10); }, "cost(0,1) is inf, must be finite");
    expectRejected([&] { Instance::fromMatrix("nanm", {{0, nan}, {1, 0}}, {1}, 10); }, "cost(0,1) is nan, must be finite");
    expectRejected([] { Instance::fromMatrix("empty", {{0}}, {}, 10); }, "at least one task");
}

TEST(Instance, WithAxesSwappedSwapsEveryCoordinateAndTheStartsPositionAndKeepsTheMatrix) {
    const Instance inst = Instance::fromCoordinates("sq", {{0, 0, 0}, {3, 1, 2}, {3, 4, 0}, {-1, 4, 0}}, {1, 2, 3}, 10);
    StartState start;
    start.magazineNails = 4;
    start.costToNodeMetres = {1, 2, 3, 4};
    start.position = Point3{5, 6, 7};
    const Instance started = inst.withStart(start);
    const Instance swapped = started.withAxesSwapped();
    ASSERT_EQ(swapped.numNodes(), inst.numNodes());
    for (int i = 0; i < inst.numNodes(); ++i) {
        EXPECT_EQ(swapped.coordinates()[i].x, inst.coordinates()[i].y);
        EXPECT_EQ(swapped.coordinates()[i].y, inst.coordinates()[i].x);
        EXPECT_EQ(swapped.coordinates()[i].z, inst.coordinates()[i].z);
        EXPECT_EQ(swapped.demand(i), inst.demand(i));
        for (int j = 0; j < inst.numNodes(); ++j) EXPECT_EQ(swapped.cost(i, j), inst.cost(i, j));
    }
    ASSERT_TRUE(swapped.hasStart() && swapped.start().position);
    EXPECT_EQ(swapped.start().position->x, 6);
    EXPECT_EQ(swapped.start().position->y, 5);
    EXPECT_EQ(swapped.start().costToNodeMetres, start.costToNodeMetres);
    EXPECT_EQ(swapped.firstTourCapacity(), 4);
    // Swapped twice: the instance again.
    EXPECT_EQ(swapped.withAxesSwapped().coordinates()[1].x, 3);
}
