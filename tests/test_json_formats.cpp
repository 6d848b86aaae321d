#include <gtest/gtest.h>

#include <fstream>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/SolutionJson.h"

using namespace gantryplan;
namespace fs = std::filesystem;

TEST(InstanceJson, RoundTripsCoordinateAndMatrixInstances) {
    const fs::path dir = test::freshTempDir("json");
    const Instance frame = FloorFrameGenerator().instance(123, 0);
    writeInstanceFile(dir / "a.json", frame);
    const Instance back = readInstanceFile(dir / "a.json");
    EXPECT_EQ(back.flatMatrix(), frame.flatMatrix());  // exact: same coordinates, same formula
    EXPECT_EQ(back.demands(), frame.demands());
    EXPECT_EQ(back.metadata(), frame.metadata());
    EXPECT_EQ(instanceToJson(back), instanceToJson(frame));

    const Instance matrix = frame.withCostMatrix(frame.matrixRows(), "test-builder");
    writeInstanceFile(dir / "b.json", matrix);
    const Instance backMatrix = readInstanceFile(dir / "b.json");
    EXPECT_EQ(backMatrix.flatMatrix(), matrix.flatMatrix());
    EXPECT_EQ(backMatrix.costSource(), "test-builder");
    EXPECT_FALSE(backMatrix.isEuclideanFromCoordinates());
}

TEST(SolutionJson, RoundTripsTours) {
    const fs::path dir = test::freshTempDir("sol");
    const Instance inst = FloorFrameGenerator().instance(123, 1);
    SolveResult r = NearestNeighbourSolver().solve(inst, {});
    r.solution.tours[0].visits.push_back(Visit::passingThrough(3));
    writeSolutionFile(dir / "s.json", inst, r);
    EXPECT_EQ(readSolutionFile(dir / "s.json"), r.solution);
}

TEST(InstanceJson, BadDocumentsNameFileAndField) {
    const fs::path dir = test::freshTempDir("badjson");
    const nlohmann::json good = instanceToJson(FloorFrameGenerator().instance(123, 0));
    auto expectError = [&](const std::string& tag, const std::function<void(nlohmann::json&)>& breakIt,
                           const std::string& fragment) {
        nlohmann::json doc = good;
        breakIt(doc);
        const fs::path file = dir / (tag + ".json");
        std::ofstream(file) << doc.dump();
        try {
            readInstanceFile(file);
            FAIL() << tag << ": expected an error";
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
            EXPECT_NE(msg.find(fragment), std::string::npos) << tag << ": " << msg;
        }
    };
    expectError("schema", [](auto& d) { d["schema"] = "other"; }, "field 'schema'");
    expectError("version", [](auto& d) { d["version"] = 99; }, "field 'version'");
    expectError("capacity", [](auto& d) { d["capacity_nails"] = 0; }, "field 'capacity_nails'");
    expectError("capstr", [](auto& d) { d["capacity_nails"] = "a"; }, "must be an integer");
    expectError("demand", [](auto& d) { d["tasks"][3]["demand_nails"] = -1; }, "field 'tasks[3].demand_nails'");
    expectError("demandfrac", [](auto& d) { d["tasks"][2]["demand_nails"] = 2.5; }, "tasks[2].demand_nails");
    expectError("x", [](auto& d) { d["tasks"][0].erase("x"); }, "field 'tasks[0].x' is missing");
    expectError("type", [](auto& d) { d["cost"]["type"] = "manhattan"; }, "field 'cost.type'");
    expectError("matrix", [](auto& d) {
        d["cost"] = {{"type", "matrix"}, {"matrix_m", {{0, 1}, {1, 0}}}};
    }, "cost matrix has 2 rows");
    expectError("negmatrix", [&](auto& d) {
        auto rows = FloorFrameGenerator().instance(123, 0).matrixRows();
        rows[1][2] = -3;
        d["cost"] = {{"type", "matrix"}, {"matrix_m", rows}};
    }, "cost(1,2) is -3, must be finite, >= 0");
    std::ofstream(dir / "syntax.json") << "{ not json";
    EXPECT_THROW(readInstanceFile(dir / "syntax.json"), InputError);
}
