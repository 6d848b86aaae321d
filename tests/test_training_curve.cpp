// Training logs (`train` writes PREFIX.log.csv) and their curve picture (`gantryplan report`).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/pipeline/TrainingCurve.h"

using namespace gantryplan;

namespace {
const char* kHeader = "step,instances,elapsed_s,instances_per_s,train_cost,baseline_cost,val_greedy_cost,val_gap\n";

std::filesystem::path writeLog(const std::string& name, const std::string& text) {
    const auto file = test::freshTempDir("curve") / name;
    std::ofstream(file) << text;
    return file;
}

// Points of the <polyline class="series NAME">, or -1 when there is none.
int polylinePoints(const std::string& svg, const std::string& name) {
    std::smatch m;
    if (!std::regex_search(svg, m, std::regex("<polyline class=\"series " + name + "\"[^>]* points=\"([^\"]*)\""))) return -1;
    const std::string points = m[1];
    const std::regex pair("-?[0-9.]+,-?[0-9.]+");
    return static_cast<int>(std::distance(std::sregex_iterator(points.begin(), points.end(), pair), std::sregex_iterator()));
}

std::string errorOf(const std::filesystem::path& file) {
    try {
        readTrainingLog(file);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}
}  // namespace

TEST(TrainingLog, ReadsAShippedLog) {
    const TrainingLog log = readTrainingLog(std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "models" / "paper-q100.log.csv");
    ASSERT_GT(log.rows.size(), 100u);
    EXPECT_EQ(log.rows.front().step, 10);
    EXPECT_EQ(log.rows.front().instances, 5120);
    EXPECT_NEAR(log.rows.front().trainCost, 41.6903, 1e-9);
    EXPECT_NEAR(log.rows.front().validationGap, 0.914288, 1e-9);
    for (size_t i = 1; i < log.rows.size(); ++i) EXPECT_GT(log.rows[i].step, log.rows[i - 1].step);
    const std::string svg = trainingCurveSvg(log, "paper");
    EXPECT_EQ(polylinePoints(svg, "train"), static_cast<int>(log.rows.size()));
    EXPECT_EQ(polylinePoints(svg, "validation"), static_cast<int>(log.rows.size()));
    EXPECT_NE(svg.find("validation gap (%)"), std::string::npos);
}

TEST(TrainingLog, NanCellsLeaveTheirSeriesAndColumnsAreFoundByName) {
    // Columns shuffled, one extra; row 2 has no gap, row 3 no validation at all.
    const auto file = writeLog("mixed.log.csv",
                               "val_gap,step,note,train_cost,instances,elapsed_s,instances_per_s,baseline_cost,val_greedy_cost\n"
                               "0.5,10,a,30.0,512,1.0,512,31.0,25.0\n"
                               "nan,20,b,28.0,1024,2.0,512,29.0,24.0\r\n"
                               "NaN,30,c,27.5,1536,3.0,512,28.0,nan\n"
                               "0.25,40,d,27.0,2048,4.0,512,27.5,23.0\n\n");
    const TrainingLog log = readTrainingLog(file);
    ASSERT_EQ(log.rows.size(), 4u);
    EXPECT_EQ(log.rows[1].step, 20);
    EXPECT_TRUE(std::isnan(log.rows[1].validationGap));
    EXPECT_DOUBLE_EQ(log.rows[1].validationCost, 24.0);
    EXPECT_DOUBLE_EQ(log.rows[3].validationGap, 0.25);
    const std::string svg = trainingCurveSvg(log, "mixed");
    EXPECT_EQ(polylinePoints(svg, "train"), 4);
    EXPECT_EQ(polylinePoints(svg, "validation"), 2);  // the rows with a gap
    EXPECT_NE(svg.find("lowest 25.0 at step 40"), std::string::npos) << svg;  // 100 * 0.25 %

    // No gap anywhere (trained without a reference): the validation cost is drawn instead.
    const auto costs = writeLog("noref.log.csv", std::string(kHeader) + "10,512,1,512,30,31,25,nan\n20,1024,2,512,28,29,nan,nan\n"
                                                                         "30,1536,3,512,27,28,23.5,nan\n");
    const std::string costSvg = trainingCurveSvg(readTrainingLog(costs), "no reference");
    EXPECT_NE(costSvg.find("validation cost (m)"), std::string::npos);
    EXPECT_EQ(polylinePoints(costSvg, "validation"), 2);
    EXPECT_EQ(polylinePoints(costSvg, "train"), 3);

    // Nothing validated: no validation line, a note instead.
    const auto none = writeLog("none.log.csv", std::string(kHeader) + "1,4,0.5,8,30,31,nan,nan\n2,8,1,8,29,30,nan,nan\n");
    const std::string noneSvg = trainingCurveSvg(readTrainingLog(none), "none");
    EXPECT_EQ(polylinePoints(noneSvg, "validation"), -1);
    EXPECT_NE(noneSvg.find("no validation in this log"), std::string::npos);
}

TEST(TrainingLog, AxesHaveTicksAndLabels) {
    const auto file = writeLog("ticks.log.csv", std::string(kHeader) + "100,1,1,1,40,40,38,0.9\n2900,2,2,2,21,21,20.7,0.018\n");
    const std::string svg = trainingCurveSvg(readTrainingLog(file), "ticks");
    for (const char* label : {">step<", ">train cost (m)<", ">validation gap (%)<", ">0<", ">1000<", ">2000<", ">3000<"})
        EXPECT_NE(svg.find(label), std::string::npos) << label;
    EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(TrainingLog, BadFilesNameTheFileLineAndColumn) {
    EXPECT_NE(errorOf("/nonexistent/run.log.csv").find("/nonexistent/run.log.csv: no such file"), std::string::npos);
    const auto missing = writeLog("missing.log.csv", "step,instances,elapsed_s,instances_per_s,train_cost,baseline_cost,val_greedy_cost\n1,2,3,4,5,6,7\n");
    EXPECT_NE(errorOf(missing).find("missing.log.csv: no column 'val_gap'"), std::string::npos) << errorOf(missing);
    const auto word = writeLog("word.log.csv", std::string(kHeader) + "10,512,1,512,30,31,25,0.1\n20,1024,2,512,abc,29,24,0.1\n");
    EXPECT_NE(errorOf(word).find("word.log.csv: line 3, column 'train_cost': 'abc' is not a number"), std::string::npos) << errorOf(word);
    const auto partial = writeLog("partial.log.csv", std::string(kHeader) + "10,512,1,512,30.5x,31,25,0.1\n");
    EXPECT_NE(errorOf(partial).find("line 2, column 'train_cost': '30.5x'"), std::string::npos) << errorOf(partial);
    const auto infinite = writeLog("inf.log.csv", std::string(kHeader) + "10,512,1,512,inf,31,25,0.1\n");
    EXPECT_NE(errorOf(infinite).find("'inf' is not a number"), std::string::npos) << errorOf(infinite);
    const auto step = writeLog("step.log.csv", std::string(kHeader) + "1.5,512,1,512,30,31,25,0.1\n");
    EXPECT_NE(errorOf(step).find("column 'step': '1.5' is not a count"), std::string::npos) << errorOf(step);
    const auto shortRow = writeLog("short.log.csv", std::string(kHeader) + "10,512,1,512,30,31,25\n");
    EXPECT_NE(errorOf(shortRow).find("short.log.csv: line 2 has 7 cells, the header has 8"), std::string::npos) << errorOf(shortRow);
    const auto empty = writeLog("empty.log.csv", kHeader);
    EXPECT_NE(errorOf(empty).find("empty.log.csv: no data rows"), std::string::npos) << errorOf(empty);
}
