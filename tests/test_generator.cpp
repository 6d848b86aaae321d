#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/highlevel/InstanceJson.h"

using namespace gantryplan;

namespace {
constexpr double kEps = 1e-9;

bool onBoundary(const Frame& f, const Point3& p) {
    const bool inside = p.x >= -kEps && p.x <= f.workspaceWidth + kEps && p.y >= -kEps && p.y <= f.workspaceDepth + kEps;
    const bool onEdge = std::fabs(p.x) < kEps || std::fabs(p.x - f.workspaceWidth) < kEps || std::fabs(p.y) < kEps ||
                        std::fabs(p.y - f.workspaceDepth) < kEps;
    return inside && onEdge;
}

std::vector<double> joistXs(const Frame& f) {
    std::vector<double> xs;
    for (const FrameMember& m : f.members)
        if (m.kind == MemberKind::Joist) xs.push_back(m.start.x);
    return xs;
}

void checkPaperRules(const Frame& f, const FloorFrameRules& rules) {
    ASSERT_EQ(f.tasks.size(), 18u);
    ASSERT_EQ(f.frames.size(), 1u);
    const std::vector<double> joistX = joistXs(f);
    ASSERT_EQ(joistX.size(), 9u);
    const FrameBox box = f.bounds();
    EXPECT_GE(box.depth, 1.0);
    EXPECT_LE(box.depth, 2.0);
    for (size_t j = 1; j < joistX.size(); ++j) {
        const double spacing = joistX[j] - joistX[j - 1];
        EXPECT_GE(spacing, 0.3 - kEps);
        EXPECT_LE(spacing, 0.5 + kEps);
    }
    EXPECT_GE(box.width, 2.4 - kEps);
    EXPECT_LE(box.width, 4.0 + kEps);
    EXPECT_NEAR(box.width, joistX.back() - joistX.front(), kEps);
    EXPECT_GE(f.workspaceWidth, 4.0);
    EXPECT_LE(f.workspaceWidth, 8.0);
    EXPECT_GE(f.workspaceDepth, 2.0);
    EXPECT_LE(f.workspaceDepth, 6.0);
    // Frame inside the workspace.
    EXPECT_GE(box.min.x, -kEps);
    EXPECT_GE(box.min.y, -kEps);
    EXPECT_LE(box.maxX(), f.workspaceWidth + kEps);
    EXPECT_LE(box.maxY(), f.workspaceDepth + kEps);
    // Storage on the workspace boundary and outside the frame's range.
    EXPECT_TRUE(onBoundary(f, f.storage)) << f.storage.x << "," << f.storage.y;
    const double fx0 = box.min.x, fx1 = box.maxX(), fy0 = box.min.y, fy1 = box.maxY();
    const bool insideBox = f.storage.x > fx0 + kEps && f.storage.x < fx1 - kEps && f.storage.y > fy0 + kEps &&
                           f.storage.y < fy1 - kEps;
    EXPECT_FALSE(insideBox);
    if (rules.storagePlacement == StoragePlacement::PerimeterOutsideSpan) {
        const bool onHorizontalEdge = std::fabs(f.storage.y) < kEps || std::fabs(f.storage.y - f.workspaceDepth) < kEps;
        const bool facesX = f.storage.x > fx0 + kEps && f.storage.x < fx1 - kEps;
        const bool facesY = f.storage.y > fy0 + kEps && f.storage.y < fy1 - kEps;
        EXPECT_FALSE(onHorizontalEdge ? facesX : facesY) << "storage faces the frame";
    }
    // Tasks at both ends of every cross joist (bottom header left to right, then the top header);
    // strengthened = 4 corners + 2 mid-span.
    int strengthened = 0;
    std::set<int> standardDemands;
    for (size_t i = 0; i < f.tasks.size(); ++i) {
        const FrameConnection& t = f.tasks[i];
        const size_t joist = i % 9;
        const bool top = i >= 9;
        EXPECT_DOUBLE_EQ(t.position.x, joistX[joist]);
        EXPECT_DOUBLE_EQ(t.position.y, top ? fy1 : fy0);
        EXPECT_EQ(f.members.at(t.members[0]).kind, MemberKind::HeaderJoist);
        EXPECT_EQ(f.members.at(t.members[1]).kind, MemberKind::Joist);
        const bool shouldBe = joist == 0 || joist == 8 || joist == 4;
        EXPECT_EQ(t.strengthened(), shouldBe);
        EXPECT_EQ(t.type, shouldBe ? ConnectionType::StrongJoistToHeader : ConnectionType::JoistToHeader);
        strengthened += t.strengthened();
        const int standard = t.strengthened() ? t.demandNails / 2 : t.demandNails;
        if (t.strengthened()) {
            EXPECT_EQ(t.demandNails % 2, 0);
        }
        EXPECT_GE(standard, 5);
        EXPECT_LE(standard, 11);
        standardDemands.insert(standard);
    }
    EXPECT_EQ(strengthened, 6);
    if (rules.demandDraw == DemandDraw::PerInstance) {
        EXPECT_EQ(standardDemands.size(), 1u);
    }
    EXPECT_EQ(f.capacityNails, rules.capacityNails);
}
}  // namespace

TEST(FloorFrameGenerator, SameSeedSameInstancesDifferentSeedDifferent) {
    const FloorFrameGenerator gen;
    const auto a = gen.batch(123, 5), b = gen.batch(123, 5), c = gen.batch(124, 5);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(instanceToJson(a[i]), instanceToJson(b[i]));
        EXPECT_NE(a[i].flatMatrix(), c[i].flatMatrix());
    }
    EXPECT_NE(a[0].flatMatrix(), a[1].flatMatrix());
    // Instance k does not depend on how many were generated before it.
    EXPECT_EQ(instanceToJson(gen.instance(123, 3)), instanceToJson(a[3]));
}

TEST(FloorFrameGenerator, EveryPaperRuleHoldsOnThousandInstances) {
    for (auto storage : {StoragePlacement::PerimeterOutsideSpan, StoragePlacement::PerimeterAny, StoragePlacement::SideEdges})
        for (auto placement : {FramePlacement::Centered, FramePlacement::Random})
            for (auto draw : {DemandDraw::PerInstance, DemandDraw::PerTask}) {
                FloorFrameRules rules;
                rules.storagePlacement = storage;
                rules.framePlacement = placement;
                rules.demandDraw = draw;
                const FloorFrameGenerator gen(rules);
                const int count = storage == StoragePlacement::PerimeterOutsideSpan && placement == FramePlacement::Centered &&
                                          draw == DemandDraw::PerInstance ? 1000 : 100;
                for (int i = 0; i < count; ++i) {
                    SCOPED_TRACE(toString(storage) + " " + toString(placement) + " " + toString(draw) + " #" +
                                 std::to_string(i));
                    checkPaperRules(gen.frame(123, i), rules);
                    if (HasFatalFailure()) return;
                }
            }
}

TEST(FloorFrameGenerator, InstanceMirrorsFrame) {
    const FloorFrameGenerator gen;
    const Frame f = gen.frame(123, 0);
    const Instance inst = gen.instance(123, 0);
    ASSERT_EQ(inst.numTasks(), 18);
    EXPECT_EQ(inst.capacity(), 100);
    EXPECT_DOUBLE_EQ(inst.coordinates()[0].x, f.storage.x);
    int total = 0;
    for (int i = 1; i <= 18; ++i) {
        EXPECT_EQ(inst.demand(i), f.tasks[i - 1].demandNails);
        total += f.tasks[i - 1].demandNails;
    }
    EXPECT_EQ(inst.totalDemand(), total);
    EXPECT_EQ(inst.metadata().at("strengthened_tasks"), "1,5,9,10,14,18");
    EXPECT_EQ(inst.name(), "frame-s123-000");
}

TEST(FloorFrameGenerator, CapacityOptionAndBadRules) {
    FloorFrameRules rules;
    rules.capacityNails = 60;
    EXPECT_EQ(FloorFrameGenerator(rules).instance(1, 0).capacity(), 60);
    rules.capacityNails = 0;
    EXPECT_THROW(FloorFrameGenerator{rules}, InputError);
    FloorFrameRules wide;
    wide.spacingMax = 0.9;  // 8 x 0.9 m no longer fits the paper's 4 m workspace
    wide.workspaceSizing = WorkspaceSizing::Ranges;
    EXPECT_THROW(FloorFrameGenerator{wide}, InputError);
    wide.workspaceSizing = WorkspaceSizing::Auto;  // a workspace around the frame instead
    const Frame f = FloorFrameGenerator(wide).frame(1, 0);
    EXPECT_GT(f.workspaceWidth, f.bounds().width + 2 * 0.5 - kEps);
    EXPECT_THROW(parseStoragePlacement("middle"), InputError);
}
