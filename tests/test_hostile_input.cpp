// Hostile input, in-process: every bad value is refused by the library that reads it, as an
// InputError naming the file and the field (or the setting), before any unbounded work.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "TestHelpers.h"
#include "core/Error.h"
#include "core/JsonView.h"
#include "environments/Workcell.h"
#include "environments/WorkcellMap.h"
#include "highlevel/BenchmarkReaders.h"
#include "highlevel/Instance.h"
#include "highlevel/SolutionJson.h"
#include "lowlevel/TrajectoryValidator.h"
#include "lowlevel/TravelPlanner.h"
#include "pipeline/DataPaths.h"
#include "pipeline/Plan.h"

namespace gantryplan {
namespace {

// The message of the InputError `f` throws ("" and a test failure when it throws none or another kind).
template <typename F>
std::string inputErrorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.category(), ErrorCategory::Input) << e.what();
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not a gantryplan::Error: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
}

void expectMentions(const std::string& message, const std::vector<std::string>& words) {
    for (const std::string& w : words) EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
}

TEST(HostileJson, ANumberTooLargeForADoubleNamesFileLineAndField) {
    const std::string text = "{\n \"tasks\": [\n  {\"x\": 1},\n  {\"x\": 1e400}\n ]\n}\n";
    expectMentions(inputErrorOf([&] { parseJsonText(text, "cell.json"); }), {"cell.json", "line 4", "tasks[1].x", "too large"});
}

TEST(HostileJson, NestingDeeperThanAnySchemaIsRefused) {
    const std::string deep = std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']');
    expectMentions(inputErrorOf([&] { parseJsonText(deep, "deep.json"); }), {"deep.json", "nested deeper"});
    const std::string fine = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
    EXPECT_NO_THROW(parseJsonText(fine, "fine.json"));
}

TEST(HostileJson, AnIntegerBeyond64BitsIsOutOfRangeNotWrapped) {
    const nlohmann::json doc = parseJsonText("{\"capacity_nails\": 18446744073709551615}", "q.json");
    const JsonView root(doc, "q.json");
    expectMentions(inputErrorOf([&] { root.integer("capacity_nails"); }), {"q.json", "capacity_nails", "out of range"});
}

std::vector<std::vector<double>> square(int n, double value) {
    std::vector<std::vector<double>> m(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(n), value));
    for (int i = 0; i < n; ++i) m[static_cast<size_t>(i)][static_cast<size_t>(i)] = 0;
    return m;
}

TEST(HostileInstance, WorkBeyondTheBoundsIsRefusedBeforeAnySolverSeesIt) {
    // Demand 1e9 with Q 1: 1e9 tours (the nearest-neighbour solver grew to 4 GB on it).
    expectMentions(inputErrorOf([] { Instance::fromMatrix("huge", square(2, 1.0), {1000000000}, 1); }),
                   {"huge", "tours", "at most 10000"});
    // Costs CBC cannot handle (1e30 aborted CLP) and coordinates that overflow its objective.
    expectMentions(inputErrorOf([] { Instance::fromMatrix("far", square(3, 1e30), {1, 1}, 10); }), {"far", "cost(0,1)", "1e+30"});
    expectMentions(inputErrorOf([] {
                       Instance::fromCoordinates("wide", {Point3{0, 0, 0}, Point3{1e150, 0, 0}}, {1}, 10);
                   }),
                   {"wide", "coordinate of node 1"});
    expectMentions(inputErrorOf([] { Instance::fromMatrix("q0", square(2, 1.0), {1}, 0); }), {"q0", "capacity"});
    // Inside the bounds: accepted.
    EXPECT_NO_THROW(Instance::fromMatrix("ok", square(3, 1e8), {5, 5}, 10));
}

TEST(HostileBenchmarkFiles, WrappingDemandsAndAMissingDepotSectionAreRefusedByLine) {
    // 4294967301 = 2^32 + 5 used to become 5.
    const std::string sd = "2 100\n10 4294967301\n0 0\n1 1\n2 2\n";
    expectMentions(inputErrorOf([&] { parseDimacsSdvrp(sd, "wrap.sd"); }), {"wrap.sd", "line 2", "4294967301"});
    const std::string noDepot =
        "NAME : x\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 10\nNODE_COORD_SECTION\n1 0 0\n2 1 1\n3 2 "
        "2\nDEMAND_SECTION\n1 0\n2 3\n3 4\nEOF\n";
    expectMentions(inputErrorOf([&] { parseTsplibCvrp(noDepot, "nodepot.vrp"); }), {"nodepot.vrp", "DEPOT_SECTION"});
    const std::string withDepot = noDepot.substr(0, noDepot.find("EOF")) + "DEPOT_SECTION\n1\n-1\nEOF\n";
    const Instance ok = parseTsplibCvrp(withDepot, "depot.vrp");
    EXPECT_EQ(ok.numTasks(), 2);
    EXPECT_EQ(ok.capacity(), 10);
}

TEST(HostileSolutions, AWarmStartOfAnotherInstanceIsRefusedNamingBoth) {
    const std::filesystem::path dir = test::freshTempDir("warm");
    const Instance a = Instance::fromMatrix("frame-a", square(3, 1.0), {2, 2}, 10);
    const Instance b = Instance::fromMatrix("frame-b", square(3, 1.0), {2, 2}, 10);
    SolveResult r;
    r.solution.tours.push_back(Tour{{Visit::delivery(1, 2), Visit::delivery(2, 2)}});
    r.cost = 3;
    writeSolutionFile(dir / "a.json", a, r);
    EXPECT_EQ(readWarmStartFile(dir / "a.json", a).tours.size(), 1u);
    expectMentions(inputErrorOf([&] { readWarmStartFile(dir / "a.json", b); }), {"a.json", "frame-a", "frame-b"});
    // Feasible for its own instance only: a warm start that leaves a task unserved is refused.
    const Instance bigger = Instance::fromMatrix("frame-a", square(3, 1.0), {2, 3}, 10);
    expectMentions(inputErrorOf([&] { readWarmStartFile(dir / "a.json", bigger); }), {"a.json", "not a feasible solution"});
}

Workcell defaultCell() { return readWorkcellFile(defaultScenarioFile()); }

TEST(HostileWorkcells, ErrorsNameTheFileNotTheWorkcellsInnerName) {
    Workcell w = defaultCell();
    ASSERT_FALSE(w.file.empty());
    w.resolution = 1e-300;
    expectMentions(inputErrorOf([&] { w.validate(); }), {w.file.filename().string(), "resolution_m"});
}

TEST(HostileWorkcells, ATaskUnderAnObstacleIsRefusedAtValidationNamingTheTask) {
    Workcell w = defaultCell();
    const Point3 t = w.tasks.front().position;
    BoxObstacle lid;
    lid.label = "lid";
    lid.min = Point3{t.x - 0.05, t.y - 0.05, t.z + 0.05};
    lid.max = Point3{t.x + 0.05, t.y + 0.05, t.z + 0.10};
    w.boxes.push_back(lid);
    expectMentions(inputErrorOf([&] { w.validate(); }), {"lid", "task 1", "descend"});
}

TEST(HostileWorkcells, HugeWorkspacesAndBoxesAreEstimatedAndRefusedBeforeAnyVoxel) {
    Workcell w = defaultCell();
    w.workspaceMax.x = w.workspaceMin.x + 1e5;  // 100 km
    expectMentions(inputErrorOf([&] { w.validate(); }), {"workspace"});
    Workcell boxed = defaultCell();
    BoxObstacle slab;
    slab.label = "slab";
    slab.min = Point3{boxed.workspaceMin.x, boxed.workspaceMin.y, -9000};
    slab.max = Point3{boxed.workspaceMax.x, boxed.workspaceMax.y, -8000};
    boxed.boxes.push_back(slab);  // far below: it can never meet the tool, so it costs no voxels
    EXPECT_NO_THROW(requireBoundedMap(boxed, boxed.resolution));
    EXPECT_THROW(requireBoundedMap(defaultCell(), 0.0001), InputError);
}

TEST(HostileMaps, AnOctomapHeaderWithAnAbsurdResolutionIsRefusedByName) {
    const std::filesystem::path dir = test::freshTempDir("bt");
    const std::filesystem::path bt = dir / "tiny.bt";
    {
        std::ofstream out(bt, std::ios::binary);
        out << "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 1e-300\ndata\n";
        out << std::string(2, '\0');
    }
    expectMentions(inputErrorOf([&] { loadOctomapFile(bt); }), {"tiny.bt", "res"});
    const std::filesystem::path notMap = dir / "text.bt";
    std::ofstream(notMap) << "hello\n";
    expectMentions(inputErrorOf([&] { loadOctomapFile(notMap); }), {"text.bt", "not an OctoMap file"});
}

TEST(HostileSettings, PlannerBudgetsAndValidationStepsAreBounded) {
    PlannerSettings s;
    s.iterations = -1;
    expectMentions(inputErrorOf([&] { s.validate(); }), {"iterations"});
    s = PlannerSettings{};
    s.range = -1;
    expectMentions(inputErrorOf([&] { s.validate(); }), {"steering range"});
    EXPECT_NO_THROW(PlannerSettings{}.validate());
    PlanSettings p;
    p.validationStep = 1e-9;
    expectMentions(inputErrorOf([&] { p.validate(); }), {"validation step"});
    p = PlanSettings{};
    p.timeLimitSeconds = -1;
    expectMentions(inputErrorOf([&] { p.validate(); }), {"time limit"});
    p = PlanSettings{};
    p.threads = 0;
    expectMentions(inputErrorOf([&] { p.validate(); }), {"threads"});
}

}  // namespace
}  // namespace gantryplan
