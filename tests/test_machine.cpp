// The machine file (pipeline/Machine.h) and what `inspect` shows of an element
// (pipeline/ElementInspection.h).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/formats/WupReader.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementInspection.h"
#include "gantryplan/pipeline/Machine.h"
#include "gantryplan/pipeline/Plan.h"

namespace gantryplan {
namespace {

std::filesystem::path wallFile() { return test::testDataDir() / "wup" / "wall-latin1-crlf.wup"; }

std::string machineError(const std::string& text) {
    const std::filesystem::path file = test::freshTempDir("machine") / "m.json";
    std::ofstream(file) << text;
    try {
        readMachineFile(file);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(Machine, TheShippedDefaultMachineIsTheBuiltInOneAndChangesNoDefault) {
    const Machine shipped = readMachineFile(defaultMachineFile());
    EXPECT_EQ(machineToJsonText(shipped), machineToJsonText(defaultMachine()));
    // Applied to the defaults, it leaves them as they are: the scattered defaults it replaces.
    const Workcell defaults;
    const PlanSettings defaultSettings;
    Workcell w;
    PlanSettings s;
    applyMachine(shipped, w, s);
    EXPECT_EQ(workcellToJsonText(w), workcellToJsonText(defaults));
    EXPECT_DOUBLE_EQ(s.stitch.nailSeconds, defaultSettings.stitch.nailSeconds);
    EXPECT_DOUBLE_EQ(s.stitch.refillSeconds, defaultSettings.stitch.refillSeconds);
    EXPECT_DOUBLE_EQ(s.stitch.approachSpeed, defaultSettings.stitch.approachSpeed);
    EXPECT_DOUBLE_EQ(s.stitch.approachStandoff, defaultSettings.stitch.approachStandoff);
    const AxisLimits &got = s.stitch.limits, &want = defaultSettings.stitch.limits;
    for (const auto& [a, b] : {std::pair{got.maxVelocity, want.maxVelocity}, std::pair{got.maxAcceleration, want.maxAcceleration}}) {
        EXPECT_DOUBLE_EQ(a.x, b.x);
        EXPECT_DOUBLE_EQ(a.y, b.y);
        EXPECT_DOUBLE_EQ(a.z, b.z);
    }
}

TEST(Machine, AMachineSetsTheWorkcellsToolMagazineAndTheStitchTimes) {
    Machine m = defaultMachine();
    m.units.front().magazineNails = 250;
    m.units.front().shotSeconds = 0.7;
    m.units.front().tool.sizeX = 0.2;
    m.travelHeight = 0.8;
    m.refillSeconds = 9;
    Workcell w;
    w.workspaceMin.z = 0.1;
    PlanSettings s;
    applyMachine(m, w, s);
    EXPECT_EQ(w.capacityNails, 250);
    EXPECT_DOUBLE_EQ(w.tool.sizeX, 0.2);
    EXPECT_DOUBLE_EQ(w.travelHeight, 0.9);
    EXPECT_DOUBLE_EQ(s.stitch.nailSeconds, 0.7);
    EXPECT_DOUBLE_EQ(s.stitch.refillSeconds, 9);
    EXPECT_DOUBLE_EQ(s.clearance, PlanSettings::kDefaultClearance);  // the file gives none: the plan's default stands
    m.clearance = 0.02;
    const std::filesystem::path file = test::freshTempDir("machine-clearance") / "m.json";
    std::ofstream(file) << machineToJsonText(m);
    applyMachine(readMachineFile(file), w, s);
    EXPECT_DOUBLE_EQ(s.clearance, 0.02);
}

TEST(Machine, RefusesABadFileByField) {
    const std::string shipped = [] {
        std::ifstream in(defaultMachineFile());
        return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    auto edited = [&](const std::string& from, const std::string& to) {
        std::string s = shipped;
        const size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return s.replace(at, from.size(), to);
    };
    for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
             {edited("\"magazine_nails\": 100", "\"magazine_nails\": 0"), "field 'units[0].magazine_nails'"},
             {edited("\"code\": 20", "\"code\": 10"), "unit code 10 appears twice"},
             {edited("\"nail_spacing\": \"exact\"", "\"nail_spacing\": \"sometimes\""), "field 'nail_spacing'"},
             {edited("\"travel_height_m\": 0.5", "\"travel_height_m\": 5"), "travel_height_m must be in"},
             {edited("\"max_velocity_m_s\": [1.0, 1.0, 0.5]", "\"max_velocity_m_s\": [1.0, -1.0, 0.5]"),
              "field 'axes.max_velocity_m_s'"},
             {edited("\"shape\": \"box\"", "\"shape\": \"sphere\""), "field 'units[0].tool.shape'"},
             {edited("\"units\": [", "\"unitz\": ["), "units"},
             {edited("\"nails_framing\": true", "\"nails_framing\": true, \"clearance_m\": 0.9"), "clearance_m"},
         }) {
        const std::string message = machineError(text);
        EXPECT_NE(message.find(expected), std::string::npos) << "expected " << expected << ", got: " << message;
        EXPECT_NE(message.find("m.json"), std::string::npos) << message;
    }
}

TEST(ElementInspection, ReadsByTheMachinesRuleAndRefusesAUnitTheMachineLacks) {
    const InspectedElement byDefault = inspectElementFile(wallFile(), defaultMachine());
    EXPECT_EQ(byDefault.element.nailCount(), 86);
    Machine evenly = defaultMachine();
    evenly.nailSpacing = NailSpacingRule::AtMost;
    // At most `a` apart: 17 + 17 + 9 + 17 + 1 and 14 + 14 (the lines of 1160 and 2560 mm gain one).
    EXPECT_EQ(inspectElementFile(wallFile(), evenly).element.nailCount(), 89);
    Machine noFraming = defaultMachine();
    noFraming.nailsFraming = false;
    EXPECT_EQ(inspectElementFile(wallFile(), noFraming).work.phases.size(), 2u);
    Machine nailerOnly = defaultMachine();
    nailerOnly.units.pop_back();
    try {
        inspectElementFile(wallFile(), nailerOnly);
        FAIL() << "unit 20 accepted";
    } catch (const InputError& e) {
        EXPECT_TRUE(std::regex_search(std::string(e.what()),
                                      std::regex("wall-latin1-crlf\\.wup:43: NR: unit 20 is not a unit of the default machine \\(units: 10\\)")))
            << e.what();
    }
}

TEST(ElementInspection, SummaryJsonAndPictureShowWhatWasRead) {
    const InspectedElement in = inspectElementFile(wallFile(), defaultMachine());
    const std::string summary = elementSummary(in);
    for (const char* line : {"2400 x 2600 x 117 mm", "members: 8 (1 bottom-plate, 1 longitudinal, 5 stud, 1 top-plate)",
                             "phase frame: 12 framing joints, 24 nails", "phase PLI1: 2 boards 12 mm, 5 nail lines, 59 nails (59 by unit 10)",
                             "1 nails blocked by PSF/SZ", "phase PLA1: 1 boards 15 mm, 2 nail lines, 26 nails (26 by unit 20)",
                             "zones: 1 PSZ, 1 PSF, 0 SZ", "total: 7 nail lines, 86 nails in lines, 109 nails to set, 1 blocked",
                             "read, not planned: BOY 1 PAF 1"})
        EXPECT_NE(summary.find(line), std::string::npos) << line << "\n" << summary;
    const nlohmann::json j = parseJsonText(elementJsonText(in), "element.json");
    EXPECT_EQ(j.at("schema"), "gantryplan.element");
    EXPECT_EQ(j.at("members").size(), 8u);
    EXPECT_EQ(j.at("nail_lines").size(), 7u);
    EXPECT_EQ(j.at("phases").size(), 3u);
    EXPECT_EQ(j.at("phases").at(1).at("nails"), 59);
    const std::string svg = elementSvg(in);
    auto count = [&](const std::string& what) {
        size_t n = 0;
        for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("<polygon"), 8u + 3u + 2u);  // members, boards, zones
    EXPECT_EQ(count("class=\"nail-line\""), 7u);
    EXPECT_EQ(count("class=\"first-nail\""), 7u);
    EXPECT_EQ(count("class=\"joint\""), 12u);
    EXPECT_EQ(count("url(#hatch-psz)\" stroke=\"#333\" stroke-width"), 1u);
    const std::filesystem::path out = test::freshTempDir("inspect");
    writeElementFiles(in, out / "x");
    EXPECT_TRUE(std::filesystem::exists(out / "x" / "element.svg"));
    EXPECT_TRUE(std::filesystem::exists(out / "x" / "element.json"));
}

}  // namespace
}  // namespace gantryplan
