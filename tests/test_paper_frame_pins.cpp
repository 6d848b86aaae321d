// The paper's frame must not move while the generators grow: its seed-123 instances, the
// workcells around it and the shipped scenarios are pinned to what the generator produced before
// other frame kinds existed (tests/data/*.csv, written by that generator; see tests/data/README.md).
// The shipped wall and multi-frame scenarios must regenerate too.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>

#include "TestHelpers.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/highlevel/InstanceJson.h"

using namespace gantryplan;

namespace {
std::uint64_t fnv1a64(const std::string& text) {
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) {
        hash ^= c;
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

std::string hex(std::uint64_t v) {
    std::ostringstream os;
    os.width(16);
    os.fill('0');
    os << std::hex << v;
    return os.str();
}

std::filesystem::path dataDir() { return std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "tests" / "data"; }
}  // namespace

TEST(PaperFramePins, TheHundredSeed123InstancesAreUnchanged) {
    const auto pinned = test::readCsvByFirstColumn(dataDir() / "paper-frame-s123-instances.csv");
    ASSERT_EQ(pinned.size(), 100u);
    const FloorFrameGenerator generator;
    for (int i = 0; i < 100; ++i) {
        const Instance inst = generator.instance(123, i);
        const auto& row = pinned.at(std::to_string(i));
        EXPECT_EQ(std::to_string(inst.totalDemand()), row.at(2)) << inst.name();
        EXPECT_EQ(hex(fnv1a64(instanceToJson(inst).dump())), row.at(1)) << inst.name();
    }
}

TEST(PaperFramePins, WorkcellsAroundThePaperFrameAreUnchanged) {
    const auto pinned = test::readCsvByFirstColumn(dataDir() / "paper-frame-workcells.csv");
    ASSERT_EQ(pinned.size(), 120u);
    const WorkcellGenerator generator;
    for (std::uint64_t seed : {123u, 7u})
        for (WorkcellFamily family : allWorkcellFamilies())
            for (int i = 0; i < 10; ++i) {
                const Workcell w = generator.generate(family, seed, i);
                const auto& row = pinned.at(w.name);
                EXPECT_EQ(std::to_string(w.boxes.size() + w.cylinders.size()), row.at(2)) << w.name;
                EXPECT_EQ(hex(fnv1a64(workcellToJsonText(w))), row.at(1)) << w.name;
            }
}

TEST(PaperFramePins, ShippedScenariosRegenerateByteForByte) {
    const auto scenarios = std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "environments" / "scenarios";
    auto expectShipped = [&](const Workcell& w) {
        std::ifstream in(scenarios / (w.name + ".json"));
        ASSERT_TRUE(in) << w.name;
        std::stringstream shipped;
        shipped << in.rdbuf();
        EXPECT_EQ(workcellToJsonText(w) + "\n", shipped.str()) << w.name;  // what writeWorkcellFile writes
    };
    const WorkcellGenerator generator;
    for (WorkcellFamily family : allWorkcellFamilies()) expectShipped(generator.generate(family, 123, 0));
    // The two shipped around frames beyond the paper's.
    for (const auto& [kind, family] : {std::pair{FrameKind::Wall, WorkcellFamily::Mixed}, std::pair{FrameKind::Multi, WorkcellFamily::Beams}}) {
        WorkcellRules rules;
        rules.frame.kind = kind;
        expectShipped(WorkcellGenerator(rules).generate(family, 123, 0));
    }
}
