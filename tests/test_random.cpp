#include <gtest/gtest.h>

#include <set>

#include "gantryplan/core/Random.h"

using namespace gantryplan;

TEST(Rng, SameSeedSameSequenceDifferentStreamsDiffer) {
    Rng a(42), b(42), c(42, 1), d(43);
    std::vector<std::uint64_t> sa, sb, sc, sd;
    for (int i = 0; i < 8; ++i) {
        sa.push_back(a.nextU64());
        sb.push_back(b.nextU64());
        sc.push_back(c.nextU64());
        sd.push_back(d.nextU64());
    }
    EXPECT_EQ(sa, sb);
    EXPECT_NE(sa, sc);
    EXPECT_NE(sa, sd);
}

TEST(Rng, RangesAreRespectedAndCovered) {
    Rng rng(7);
    std::set<int> seen;
    for (int i = 0; i < 10000; ++i) {
        const int v = rng.uniformInt(5, 11);
        ASSERT_GE(v, 5);
        ASSERT_LE(v, 11);
        seen.insert(v);
        const double r = rng.uniformReal(0.3, 0.5);
        ASSERT_GE(r, 0.3);
        ASSERT_LT(r, 0.5);
    }
    EXPECT_EQ(seen.size(), 7u);
    double sum = 0;
    for (int i = 0; i < 100000; ++i) sum += rng.uniform01();
    EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}
