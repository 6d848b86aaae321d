// Hostile input, in-process: every bad value is refused by the library that reads it, as an
// InputError naming the file and the field (or the setting), before any unbounded work.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/BenchmarkReaders.h"
#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/lowlevel/TrajectoryValidator.h"
#include "gantryplan/lowlevel/TravelPlanner.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Plan.h"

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

// Found by the hostile corpus and the fuzzer (docs/robustness.md); each fixed in the reader.

TEST(HostileRegressions, ASecondDimensionInAVrpFileIsRefusedNotAnOutOfRangeCrash) {
    // Ids read against DIMENSION 4, then DIMENSION 3: node 4 had coordinates but no demand, and
    // the lookup threw std::out_of_range (exit 4, "internal error") instead of an input error.
    const std::string text =
        "NAME : t\nDIMENSION : 4\nCAPACITY : 10\nNODE_COORD_SECTION\n1 0 0\n2 1 1\n4 2 2\nDIMENSION : 3\n"
        "DEMAND_SECTION\n1 0\n2 1\n3 1\nDEPOT_SECTION\n1\n-1\nEOF\n";
    expectMentions(inputErrorOf([&] { parseTsplibCvrp(text, "two.vrp"); }), {"two.vrp", "line 8", "DIMENSION is given twice"});
    const std::string twoCapacities =
        "NAME : t\nDIMENSION : 3\nCAPACITY : 10\nCAPACITY : 5\nNODE_COORD_SECTION\n1 0 0\n2 1 1\n3 2 2\n"
        "DEMAND_SECTION\n1 0\n2 1\n3 1\nDEPOT_SECTION\n1\n-1\nEOF\n";
    expectMentions(inputErrorOf([&] { parseTsplibCvrp(twoCapacities, "cap.vrp"); }), {"cap.vrp", "line 4", "CAPACITY is given twice"});
    // A word missing from one line of a .vrp is missing from that line, not "the file ends early".
    const std::string shortLine = "NAME : t\nDIMENSION : 3\nCAPACITY : 10\nNODE_COORD_SECTION\n1 0\n";
    expectMentions(inputErrorOf([&] { parseTsplibCvrp(shortLine, "short.vrp"); }), {"short.vrp", "line 5", "y of node 1", "the line ends early"});
}

TEST(HostileRegressions, DimensionsThatWrapThroughAnIntAreRefused) {
    // 4294967298 = 2^32 + 2 was cast to int before the check and read as a 2D instance.
    nlohmann::json doc = instanceToJson(Instance::fromCoordinates("d", {Point3{0, 0, 0}, Point3{1, 0, 0}}, {1}, 10));
    for (long long bad : {4294967298LL, 4294967299LL, -4294967294LL}) {
        doc["dimensions"] = bad;
        expectMentions(inputErrorOf([&] { instanceFromJson(doc, "dims.json"); }), {"dims.json", "dimensions", "must be 2 or 3"});
    }
    doc["dimensions"] = 3;
    EXPECT_EQ(instanceFromJson(doc, "dims.json").dimensions(), 3);
}

TEST(HostileRegressions, AWorkcellWhoseDemandNoInstanceHoldsIsRefusedWhenRead) {
    // readWorkcellFile accepted a task of 1e9 nails (total above 1e9, 1e7 tours of Q 100); only the
    // instance built later refused it, naming neither the file nor the field.
    const std::filesystem::path dir = test::freshTempDir("cell-demand");
    nlohmann::json doc = nlohmann::json::parse(readTextFile(defaultScenarioFile()));
    doc["tasks"][0]["demand_nails"] = 1000000000;
    writeFileAtomically(dir / "big.json", doc.dump());
    expectMentions(inputErrorOf([&] { readWorkcellFile(dir / "big.json"); }), {"big.json", "total demand_nails", "at most 1000000000"});
    doc["tasks"][0]["demand_nails"] = 1000000;  // total about 1e6, Q 100: 10 000 tours and more
    writeFileAtomically(dir / "tours.json", doc.dump());
    expectMentions(inputErrorOf([&] { readWorkcellFile(dir / "tours.json"); }), {"tours.json", "tours", "capacity_nails 100", "at most 10000"});
    doc["tasks"][0]["demand_nails"] = 900000;  // 9 000 tours and some: inside the bound
    writeFileAtomically(dir / "ok.json", doc.dump());
    EXPECT_NO_THROW(readWorkcellFile(dir / "ok.json").euclideanInstance());
}

TEST(HostileRegressions, ADamagedCostCacheEntryIsAnInputErrorNamingTheField) {
    // A cache entry whose path no longer starts at its node was an InternalError ("a bug") from
    // PathCostMatrix::finish; one with a waypoint at 1e300 had an infinite length, was treated
    // as a missing pair and silently replaced by a detour.
    const Workcell w = readWorkcellFile(std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "environments/scenarios/mixed-s123-000.json");
    const std::filesystem::path seed = test::testDataDir() / "hostile" / "seeds" / "cost-cache-entry.json";
    const nlohmann::json entry = nlohmann::json::parse(readTextFile(seed));
    const std::string key = entry.at("key").get<std::string>();
    const PathCostMatrix good = readCostMatrixCacheEntry(seed, key, "oracle", w);
    EXPECT_TRUE(good.fromCache);
    const std::filesystem::path dir = test::freshTempDir("cache-entry");
    nlohmann::json moved = entry;
    moved["paths"][4]["waypoints_m"][0][0] = moved["paths"][4]["waypoints_m"][0][0].get<double>() + 0.5;
    writeFileAtomically(dir / "moved.json", moved.dump());
    expectMentions(inputErrorOf([&] { readCostMatrixCacheEntry(dir / "moved.json", key, "oracle", w); }),
                   {"moved.json", "paths[4].waypoints_m", "does not run from the point above node"});
    nlohmann::json far = entry;
    auto& points = far["paths"][7]["waypoints_m"];
    points.insert(points.begin() + 1, nlohmann::json::array({1e300, 0.0, 0.6}));
    writeFileAtomically(dir / "far.json", far.dump());
    expectMentions(inputErrorOf([&] { readCostMatrixCacheEntry(dir / "far.json", key, "oracle", w); }),
                   {"far.json", "paths[7].waypoints_m[1]", "outside the workspace"});
    nlohmann::json single = entry;
    single["paths"][2]["waypoints_m"] = nlohmann::json::array({single["paths"][2]["waypoints_m"][0]});
    writeFileAtomically(dir / "single.json", single.dump());
    expectMentions(inputErrorOf([&] { readCostMatrixCacheEntry(dir / "single.json", key, "oracle", w); }),
                   {"single.json", "paths[2].waypoints_m", "at least 2 points"});
}

}  // namespace
}  // namespace gantryplan
