// Decode plans (highlevel/policy/DecodePlan.h): what the shipped policy solvers read of a frame,
// planned without torch. That the policy library runs a plan as written is test_policy.cpp's.
#include <gtest/gtest.h>

#include <algorithm>

#include "FrameHelpers.h"
#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/SolverRegistry.h"
#include "gantryplan/highlevel/policy/DecodePlan.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"

using namespace gantryplan;

namespace {
std::vector<int> modelsOf(const DecodeReading& r) { return r.models; }

int countOf(const DecodePlan& plan, DecodeReading::Kind kind) {
    return static_cast<int>(
        std::count_if(plan.readings.begin(), plan.readings.end(), [&](const DecodeReading& r) { return r.kind == kind; }));
}

// Every nail of the frame in exactly one region of the cut.
bool coversEveryNail(const Instance& frame, const DecodeReading& cut) {
    std::vector<int> nails(static_cast<size_t>(frame.numNodes()), 0);
    for (const Region& region : cut.regions)
        for (size_t k = 0; k < region.tasks.size(); ++k) nails[static_cast<size_t>(region.tasks[k])] += region.nails[k];
    for (int i = 1; i <= frame.numTasks(); ++i)
        if (nails[static_cast<size_t>(i)] != frame.demand(i)) return false;
    return true;
}
}  // namespace

TEST(DecodePlan, APaperFrameIsReadWholeAndInRegionsByTheFirstTwoRegionModels) {
    const Instance paper = FloorFrameGenerator().instance(123, 0);
    const DecodePlan plan = planDecode(paper, policyPreset("policy").rules, 4);
    ASSERT_EQ(plan.readings.size(), 2u);
    EXPECT_EQ(plan.readings[0].kind, DecodeReading::Kind::Whole);
    EXPECT_EQ(plan.readings[0].symmetries, 1);  // a Euclidean frame below 20 tasks: one reading
    EXPECT_EQ(plan.readings[1].kind, DecodeReading::Kind::TourCut);
    EXPECT_EQ(modelsOf(plan.readings[1]), (std::vector<int>{0, 1}));  // kPolicyRegionModelsBelow
    EXPECT_TRUE(coversEveryNail(paper, plan.readings[1]));
    EXPECT_FALSE(plan.readings[1].padded);  // also decoded whole: its regions are not padded
    EXPECT_FALSE(plan.turned);
    // Two lines of readings under the heading line.
    const std::string text = plan.describe();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3) << text;
    EXPECT_NE(text.find("the whole frame by the frame model under 1 symmetry"), std::string::npos) << text;
    EXPECT_NE(text.find("cut 1 of the closed tour"), std::string::npos) << text;
}

TEST(DecodePlan, LargeFramesAreCutTwoWaysTheSecondByFewerModelsAndFromOneFiftyAlongStrips) {
    const DecodeOptions rules = policyPreset("policy").rules;
    const Instance hundred = test::frameOfAbout(FrameKind::Wall, 100, 7, 0);
    // `policy` takes the first kPolicyGreedyRegionModels of the region models (makePolicySolver).
    ASSERT_EQ(policyPreset("policy").regionModels, 2);
    const DecodePlan plan = planDecode(hundred, rules, 2);
    EXPECT_EQ(countOf(plan, DecodeReading::Kind::Whole), 0);  // regions alone from 50 tasks
    ASSERT_EQ(countOf(plan, DecodeReading::Kind::TourCut), 2);
    EXPECT_EQ(countOf(plan, DecodeReading::Kind::StripCut), 0);  // strips from 150 tasks
    EXPECT_EQ(modelsOf(plan.readings[0]), (std::vector<int>{0, 1}));
    EXPECT_EQ(modelsOf(plan.readings[1]), (std::vector<int>{0}));  // kPolicyFurtherCutModels
    for (const DecodeReading& r : plan.readings) {
        EXPECT_EQ(r.symmetries, 2);  // as given and mirrored
        EXPECT_TRUE(r.padded);
        EXPECT_TRUE(coversEveryNail(hundred, r));
    }
    const Instance twoHundred = test::frameOfAbout(FrameKind::Floor, 200, 7, 0);
    ASSERT_GE(twoHundred.numTasks(), 150);
    const DecodePlan large = planDecode(twoHundred, rules, 2);
    ASSERT_GT(countOf(large, DecodeReading::Kind::StripCut), 0);
    for (const DecodeReading& r : large.readings) {
        if (r.kind == DecodeReading::Kind::StripCut) {
            EXPECT_EQ(modelsOf(r), (std::vector<int>{0}));  // kPolicyStripCutModels
        }
    }
    // The multistart preset: every cut by its regions' models, up to 12 starts a region, never padded.
    const DecodePlan multistart = planDecode(twoHundred, policyPreset("policy-multistart").rules, 2);
    for (const DecodeReading& r : multistart.readings) {
        EXPECT_EQ(r.maxStarts, 12);
        EXPECT_FALSE(r.padded);
        EXPECT_EQ(r.symmetries, 8);
    }
}

TEST(DecodePlan, APathCostFrameIsReadFullyEveryCutByEveryModelUnderFourSymmetries) {
    const Instance open = test::frameOfAbout(FrameKind::Floor, 100, 7, 1);
    ASSERT_GE(open.numTasks(), 50);
    ASSERT_LT(open.numTasks(), 150);
    // The same frame with a detour on every move from the storage: no longer its Euclidean distances.
    std::vector<std::vector<double>> matrix = open.matrixRows();
    for (size_t j = 1; j < matrix.size(); ++j) matrix[0][j] += 0.5, matrix[j][0] += 0.5;
    const Instance paths = open.withCostMatrix(matrix, "test detours");
    ASSERT_FALSE(paths.isEuclideanFromCoordinates());
    const DecodePlan plan = planDecode(paths, policyPreset("policy").rules, 2);
    ASSERT_GT(countOf(plan, DecodeReading::Kind::StripCut), 0);  // strips from 50 tasks
    for (const DecodeReading& r : plan.readings) {
        EXPECT_EQ(modelsOf(r), (std::vector<int>{0, 1}));
        EXPECT_EQ(r.symmetries, 4);
    }
    EXPECT_EQ(countOf(planDecode(open, policyPreset("policy").rules, 2), DecodeReading::Kind::StripCut), 0);
}

TEST(DecodePlan, AFrameWhoseRowsRunAlongYIsReadTurnedAndItsRegionsAreOfTheTurnedFrame) {
    const Instance frame = test::frameOfAbout(FrameKind::Wall, 60, 7, 2);
    const Instance turned = frame.withAxesSwapped();
    const DecodeOptions rules = policyPreset("policy-greedy8").rules;
    const DecodePlan asGiven = planDecode(frame, rules, 1), ofTurned = planDecode(turned, rules, 1);
    ASSERT_NE(asGiven.turned, ofTurned.turned);  // one of the two reads the other's orientation
    const DecodePlan& read = ofTurned.turned ? ofTurned : asGiven;
    const DecodePlan& other = ofTurned.turned ? asGiven : ofTurned;
    ASSERT_EQ(read.readings.size(), other.readings.size());
    for (size_t k = 0; k < read.readings.size(); ++k)
        EXPECT_EQ(read.readings[k].regions.size(), other.readings[k].regions.size());
    EXPECT_NE(read.describe().find("read turned a quarter"), std::string::npos);
    DecodeOptions asIs = rules;
    asIs.turnRowsAlongX = false;
    EXPECT_FALSE(planDecode(ofTurned.turned ? turned : frame, asIs, 1).turned);
}

TEST(DecodePlan, TheEstimateGrowsWithWhatIsRead) {
    const Instance frame = test::frameOfAbout(FrameKind::Floor, 100, 7, 3);
    const double greedy = planDecode(frame, policyPreset("policy").rules, 2).estimatedSeconds();
    const double greedy8 = planDecode(frame, policyPreset("policy-greedy8").rules, 2).estimatedSeconds();
    const double multistart = planDecode(frame, policyPreset("policy-multistart").rules, 2).estimatedSeconds();
    EXPECT_GT(greedy, 0);
    EXPECT_GT(greedy8, greedy);
    EXPECT_GT(multistart, greedy8);
    // Twice the models on every cut: about twice the estimate.
    const double fourModels = planDecode(frame, policyPreset("policy-greedy8").rules, 4).estimatedSeconds();
    EXPECT_NEAR(fourModels / greedy8, 2.0, 1e-9);
}

TEST(DecodePlan, EveryShippedSolverIsOnePresetAndTheRegistryNamesEach) {
    std::vector<std::string> names;
    for (const PolicyPreset& p : policyPresets()) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"policy", "policy-multistart", "policy-greedy8", "policy-sample"}));
    EXPECT_THROW(policyPreset("policy-teleport"), InternalError);
    SolverRegistry registry;
    registerPolicySolvers(registry, "policy.pt");
    std::sort(names.begin(), names.end());
    EXPECT_EQ(registry.names(), names);
}
