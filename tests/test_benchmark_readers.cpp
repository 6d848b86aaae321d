#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/BenchmarkReaders.h"
#include "gantryplan/highlevel/InstanceJson.h"

using namespace gantryplan;
namespace fs = std::filesystem;

namespace {
std::vector<fs::path> filesWithExtension(const fs::path& dir, const std::string& ext) {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().extension() == ext) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}
}  // namespace

TEST(BenchmarkReaders, EveryDimacsFileParsesWithFileTotals) {
    const auto files = filesWithExtension(test::testDataDir() / "benchmarks" / "sdvrp", ".sd");
    ASSERT_EQ(files.size(), 25u);
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        std::ifstream in(file);
        long long n, q, total = 0, d;
        in >> n >> q;
        for (long long i = 0; i < n; ++i) {
            in >> d;
            total += d;
        }
        double depotX, depotY, lastX = 0, lastY = 0;
        in >> depotX >> depotY;
        for (long long i = 0; i < n; ++i) in >> lastX >> lastY;
        const Instance inst = readInstanceFile(file);
        EXPECT_EQ(inst.numTasks(), n);
        EXPECT_EQ(inst.capacity(), q);
        EXPECT_EQ(inst.totalDemand(), total);
        EXPECT_EQ(inst.rounding(), DistanceRounding::Nearest);
        EXPECT_DOUBLE_EQ(inst.coordinates()[0].x, depotX);
        EXPECT_DOUBLE_EQ(inst.coordinates()[n].y, lastY);
        EXPECT_DOUBLE_EQ(inst.cost(0, n), std::round(std::hypot(lastX - depotX, lastY - depotY)));
    }
}

TEST(BenchmarkReaders, EveryCvrpFileMatchesOptimaTable) {
    const fs::path dir = test::testDataDir() / "benchmarks" / "cvrp";
    const auto rows = test::readCsvByFirstColumn(dir / "optima.csv");
    const auto files = filesWithExtension(dir, ".vrp");
    ASSERT_EQ(files.size(), rows.size());
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        const auto& row = rows.at(file.stem().string());
        const Instance inst = readInstanceFile(file);
        EXPECT_EQ(inst.numTasks(), std::stoi(row[1]));
        EXPECT_EQ(inst.capacity(), std::stoi(row[2]));
        EXPECT_EQ(inst.totalDemand(), std::stoi(row[3]));
        EXPECT_EQ(inst.demand(0), 0);
    }
}

TEST(BenchmarkReaders, BadFilesGiveErrorsNamingTheFile) {
    const fs::path dir = test::freshTempDir("readers");
    auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return dir / name;
    };
    auto expectError = [](const fs::path& file, const std::string& fragment) {
        try {
            readInstanceFile(file);
            FAIL() << "expected an InputError for " << file;
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
            EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
        }
    };
    expectError(write("short.sd", "3 10\n1 2\n"), "line 2: the demand of customer 3 is missing");
    expectError(write("coords.sd", "2 10\n1 2\n0 0\n1 1\n"), "x of customer 2 is missing");
    expectError(write("cap.sd", "1 0\n1\n0 0\n1 1\n"), "capacity");
    expectError(write("extra.sd", "1 5\n1\n0 0\n1 1\n7\n"), "unexpected data");
    expectError(write("geo.vrp", "DIMENSION : 2\nCAPACITY : 5\nEDGE_WEIGHT_TYPE : GEO\n"), "EUC_2D");
    expectError(write("dim.vrp", "DIMENSION : 3\nCAPACITY : 5\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1 1\n"
                                 "DEMAND_SECTION\n1 0\n2 1\nDEPOT_SECTION\n1\n-1\nEOF\n"),
                "DIMENSION is 3");
    expectError(dir / "missing.sd", "no such file");
}
