// The WUP reader and writer (formats/), the element model and its work phase by phase
// (environments/Element.h, ElementWork.h), and generated frames as elements.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "TestHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/ElementWork.h"
#include "gantryplan/environments/FrameElement.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/formats/WupReader.h"
#include "gantryplan/formats/WupWriter.h"

namespace gantryplan {
namespace {

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string wallBytes() { return slurp(test::testDataDir() / "wup" / "wall-latin1-crlf.wup"); }

// Latin-1 bytes as UTF-16LE (every Latin-1 byte is its own code point).
std::string utf16le(const std::string& latin1, bool bom) {
    std::string out = bom ? std::string("\xFF\xFE", 2) : "";
    for (char c : latin1) out += c, out += '\0';
    return out;
}

std::string latin1ToUtf8(const std::string& latin1) {
    std::string out;
    for (char c : latin1) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x80) out += c;
        else out += static_cast<char>(0xC0 | (u >> 6)), out += static_cast<char>(0x80 | (u & 0x3F));
    }
    return out;
}

std::string withoutCarriageReturns(std::string s) {
    s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
    return s;
}

int layerNails(const Element& e, const std::string& layer) {
    int n = 0;
    for (const NailLine& l : e.nailLines)
        if (l.layer.name() == layer) n += static_cast<int>(l.nails.size());
    return n;
}

const ElementPhase& phaseNamed(const ElementWork& w, const std::string& name) {
    for (const ElementPhase& p : w.phases)
        if (p.name == name) return p;
    throw std::runtime_error("no phase " + name);
}

// The InputError message of reading `text`, or "" when it reads.
std::string readError(const std::string& text) {
    try {
        parseWup(text, "bad.wup");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

constexpr const char* kHeader = "VERSION 3.4;\nELB WAND;\nELM 2000,2000,100,1;\nUG 2000,45,90,0,0,0,plate,0;\nPLI1 2000,2000,10,0,0,40,board,90;\n";

TEST(WupReader, ReadsACadworkStyleWallAsWritten) {
    const Element e = parseWup(wallBytes(), "wall.wup");
    EXPECT_EQ(e.version, "3.4");
    EXPECT_EQ(e.type, "WAND");
    EXPECT_EQ(e.name, "Pr\xC3\xBC" "fwand-1");  // Latin-1 ü as UTF-8
    EXPECT_EQ(e.cad, "cadwork 3d 30.0.704,2025-03-04");
    EXPECT_DOUBLE_EQ(e.length, 2.4);
    EXPECT_DOUBLE_EQ(e.width, 2.6);
    EXPECT_DOUBLE_EQ(e.thickness, 0.117);
    ASSERT_EQ(e.members.size(), 8u);
    EXPECT_EQ(e.members[0].kind, ElementMemberKind::BottomPlate);
    EXPECT_EQ(e.members[0].name, "Schwelle-m\xC3\xBAltiple");
    EXPECT_EQ(e.members[1].kind, ElementMemberKind::TopPlate);
    // QS: length along y, width along x; a module's members placed relative to the module.
    const PlanBox stud = boundsOf(e.members[2].outline);
    EXPECT_NEAR(stud.maxX - stud.minX, 0.045, 1e-12);
    EXPECT_NEAR(stud.maxY - stud.minY, 2.51, 1e-12);
    const PlanBox moduleStud = boundsOf(e.members[5].outline), sill = boundsOf(e.members[4].outline);
    EXPECT_NEAR(boundsOf(e.members[3].outline).minX, 0.6, 1e-12);
    EXPECT_NEAR(moduleStud.minX, 1.2, 1e-12);
    EXPECT_NEAR(moduleStud.minY, 0.045, 1e-12);
    EXPECT_EQ(e.members[4].module, "Fenster");
    EXPECT_EQ(e.members[4].kind, ElementMemberKind::Longitudinal);
    EXPECT_NEAR(sill.minX, 0.645, 1e-12);
    EXPECT_NEAR(sill.minY, 0.845, 1e-12);
    EXPECT_EQ(e.members[6].module, "");
    EXPECT_DOUBLE_EQ(e.members[0].zMax, 0.09);
    // Boards: a PP outline, a rectangle whose missing z stacks it on the frame; the layers in order.
    ASSERT_EQ(e.boards.size(), 3u);
    EXPECT_EQ(e.boards[0].outline.size(), 4u);
    EXPECT_NEAR(e.boards[1].z, 0.09, 1e-12);
    EXPECT_NEAR(e.boards[2].z, -0.015, 1e-12);
    const std::vector<LayerId> layers = e.layers();
    ASSERT_EQ(layers.size(), 2u);
    EXPECT_EQ(layers[0].name(), "PLI1");
    EXPECT_EQ(layers[1].name(), "PLA1");
    EXPECT_NEAR(e.nailingFace(layers[0]), 0.102, 1e-12);
    EXPECT_NEAR(e.nailingFace(layers[1]), -0.015, 1e-12);
    // Nails as counted by hand in tests/data/wup/README.md.
    ASSERT_EQ(e.nailLines.size(), 7u);
    EXPECT_EQ(layerNails(e, "PLI1"), 17 + 17 + 8 + 17 + 1);
    EXPECT_EQ(layerNails(e, "PLA1"), 13 + 13);
    EXPECT_EQ(e.nailLines[4].nails.size(), 1u);  // the single nail, spacing 0
    EXPECT_EQ(e.nailLines[5].unit, 20);
    EXPECT_NEAR(e.nailLines[0].nails.back().position.y, 2.58, 1e-9);
    EXPECT_NEAR(e.nailLines[0].nails[1].position.z, 0.102, 1e-12);
    // Zones and what is counted, not planned.
    ASSERT_EQ(e.zones.size(), 2u);
    EXPECT_EQ(e.zones[0].kind, ZoneKind::BlockedSurface);
    EXPECT_EQ(e.zones[0].layer.name(), "PLI1");
    EXPECT_EQ(e.zones[1].kind, ZoneKind::Protection);
    EXPECT_EQ(e.zones[1].layer.name(), "PLA1");
    EXPECT_NEAR(polygonArea(e.zones[1].outline), 3.14159 * 0.04 * 0.04, 1e-4);
    EXPECT_EQ(e.unplanned.at("BOY").count, 1);
    EXPECT_EQ(e.unplanned.at("PAF").count, 1);
    EXPECT_EQ(e.unplanned.at("PAF").firstLine, 34);
    EXPECT_TRUE(e.unknown.empty());
    EXPECT_TRUE(e.warnings.empty()) << e.warnings.front();
}

TEST(WupReader, ReadsEveryEncodingAndLineEndRealFilesUse) {
    const std::string latin1 = wallBytes();
    const Element reference = parseWup(latin1, "wall.wup");
    const std::vector<std::pair<std::string, std::string>> variants{
        {"LF", withoutCarriageReturns(latin1)},
        {"UTF-8", latin1ToUtf8(latin1)},
        {"UTF-8 BOM", "\xEF\xBB\xBF" + latin1ToUtf8(latin1)},
        {"UTF-16LE BOM", utf16le(latin1, true)},
        {"UTF-16LE", utf16le(latin1, false)},
    };
    for (const auto& [label, bytes] : variants) {
        const Element e = parseWup(bytes, label);
        EXPECT_EQ(e.name, reference.name) << label;
        EXPECT_EQ(e.members.size(), reference.members.size()) << label;
        EXPECT_EQ(e.members[0].name, reference.members[0].name) << label;
        EXPECT_EQ(e.nailCount(), reference.nailCount()) << label;
        EXPECT_EQ(e.unplanned.at("PAF").firstLine, 34) << label;
    }
}

TEST(WupReader, CompletesMissingTrailingParametersWithTheSpecsDefaults) {
    // OG without z or name (2.x), ELM with three values, PP with x, y alone, PLI without z, a
    // panel of layer 2 stacked on layer 1.
    const Element e = parseWup(
        "VERSION 2.4;\nELM 1000,2000,120;\nOG 1000,45,90,0,0;\nQS 1955,45,90,0,45;\nPLI1 1000,2000,12,0,0,40,a;\nPP 0,0;\nPP 1000,0;\n"
        "PP 1000,2000;\nPP 0,2000;\nPP 0,0;\nPLI2 1000,2000,18,0,0,40,b;\n",
        "old.wup");
    EXPECT_EQ(e.quantity, 1);
    EXPECT_DOUBLE_EQ(e.members[0].zMin, 0);
    EXPECT_EQ(e.members[0].name, "");
    EXPECT_NEAR(e.boards[0].z, 0.09, 1e-12);
    EXPECT_NEAR(e.boards[1].z, 0.102, 1e-12);
    EXPECT_NEAR(e.nailingFace(LayerId{ElementSide::Inside, 2}), 0.12, 1e-12);
}

TEST(WupReader, AppliesNailPatternsToEveryNailOfTheLineBefore) {
    const Element e = parseWup(std::string(kHeader) + "NR 100,100,100,400,150,10;\nNBR 20,0,10;\nNBR -20,0,2;\n", "nbr.wup");
    ASSERT_EQ(e.nailLines.size(), 1u);
    const NailLine& l = e.nailLines[0];
    ASSERT_EQ(l.nails.size(), 9u);  // 3 nails, each with its two pattern nails
    EXPECT_NEAR(l.nails[1].position.x, 0.12, 1e-12);
    EXPECT_NEAR(l.nails[2].position.x, 0.08, 1e-12);
    EXPECT_NEAR(l.nails[5].position.y, 0.25, 1e-12);
    EXPECT_EQ(l.nails[2].unit, 2);
    EXPECT_EQ(l.nails[3].unit, 10);
}

TEST(WupReader, FillsALineExactlyAtItsSpacingOrEvenlyAtMostAtItAsTheMachineSays) {
    const std::string text = std::string(kHeader) + "NR 0,100,1000,100,300,10;\n";
    const Element exact = parseWup(text, "e.wup");
    WupReadOptions atMost;
    atMost.nailSpacing = NailSpacingRule::AtMost;
    const Element even = parseWup(text, "e.wup", atMost);
    ASSERT_EQ(exact.nailLines[0].nails.size(), 4u);  // 0, 300, 600, 900: the last gap falls short
    EXPECT_NEAR(exact.nailLines[0].nails[3].position.x, 0.9, 1e-12);
    ASSERT_EQ(even.nailLines[0].nails.size(), 5u);   // 0, 250, ..., 1000
    EXPECT_NEAR(even.nailLines[0].nails[1].position.x, 0.25, 1e-12);
    EXPECT_NEAR(even.nailLines[0].nails[4].position.x, 1.0, 1e-12);
    // A whole number of spacings in mm keeps its last nail under either rule.
    EXPECT_EQ(nailPositions({0, 0, 0}, {0.597, 0, 0}, 0.049, NailSpacingRule::Exact).size(), 13u);
    EXPECT_EQ(nailCount(0.384, 0.048, NailSpacingRule::Exact), 9);
    EXPECT_EQ(nailCount(0.384, 0.048, NailSpacingRule::AtMost), 9);
}

TEST(WupReader, WarnsOncePerUnknownKeywordAndReadsOn) {
    const Element e = parseWup(std::string(kHeader) + "XYZ 1,2;\nPP 1,2;\nXYZ 3;\nQQQ;\nNR 100,100,100,100,0,10;\n", "u.wup");
    EXPECT_EQ(e.unknown.at("XYZ").count, 2);
    EXPECT_EQ(e.unknown.at("XYZ").firstLine, 6);
    EXPECT_EQ(e.unknown.at("QQQ").count, 1);
    ASSERT_EQ(e.warnings.size(), 2u);
    EXPECT_EQ(e.warnings[0], "u.wup:9: unknown keyword 'QQQ' (1 statement), not read");
    EXPECT_EQ(e.warnings[1], "u.wup:6: unknown keyword 'XYZ' (2 statements), not read");
    EXPECT_EQ(e.nailCount(), 1);
}

TEST(WupReader, ClosesAnOpenOutlineWithAWarning) {
    const Element e = parseWup(std::string(kHeader) + "PSF;\nPP 0,0;\nPP 100,0;\nPP 100,100;\n", "o.wup");
    ASSERT_EQ(e.zones.size(), 1u);
    EXPECT_EQ(e.zones[0].outline.size(), 3u);
    ASSERT_EQ(e.warnings.size(), 1u);
    EXPECT_NE(e.warnings[0].find("o.wup:6: PSF: outline not closed"), std::string::npos) << e.warnings[0];
}

TEST(WupReader, RefusesEachHostileFileOnOneLineNamingFileLineKeywordAndParameter) {
    const std::string h = kHeader;  // 5 lines
    std::string manyStatements = h;
    for (int i = 0; i < 1000000; ++i) manyStatements += "TXT x;\n";
    const std::vector<std::pair<std::string, std::string>> cases{
        {h + "NR 100,100,500,100,150,10", "bad.wup:6: NR: no ';' ends the statement (is the file cut short?)"},
        {h + "MODUL 100,100,90,0,0,m,0;\nQS 10,10,10,0,0,0,s,0;\n", "bad.wup:6: MODUL: not closed by ENDMODUL"},
        {h + "ENDMODUL;\n", "bad.wup:6: ENDMODUL: no MODUL is open"},
        {manyStatements, "bad.wup:200001: more than 200000 statements"},
        {h + "NR 1e12,100,500,100,150,10;\n", "bad.wup:6: NR: parameter 1 (xa): 1e12 is beyond +-1000000"},
        {h + "NR nan,100,500,100,150,10;\n", "bad.wup:6: NR: parameter 1 (xa): 'nan' is not a number"},
        {h + "NR 100,100,500,100,0x10,10;\n", "bad.wup:6: NR: parameter 5 (a, spacing): '0x10' is not a number"},
        {h + "NR 100,100,500,100,-150,10;\n", "bad.wup:6: NR: parameter 5 (a, spacing): must not be negative"},
        {h + "NR 100,100,500,100,0,10;\n", "bad.wup:6: NR: parameter 5 (a, spacing): is 0 on a line of 400 mm"},
        {h + "NR 100,100,500,100,0.01,10;\n", "bad.wup:6: NR: parameter 5 (a, spacing): is under 1 mm"},
        {h + "NR 100,100,500,100,150;\n", "bad.wup:6: NR: parameter 6 (i, unit): is missing"},
        {h + "NR 100,100,500,100,150,1.5;\n", "bad.wup:6: NR: parameter 6 (i, unit): 1.5 is not a whole number"},
        {h + "NR 100,100,5000,100,150,10;\n", "bad.wup:6: NR: nail at (2050, 100) mm lies outside the element"},
        {h + "NR 0,0,1000000,0,1,10;\n", "bad.wup:6: NR: the file's nail lines hold more than 1000000 nails"},
        {h + "NBR 1,1,10;\n", "bad.wup:6: NBR: must follow an NR"},
        {h + "PSZ;\nPP 0,0;\nPP 10,0;\nPP 0,0;\n", "bad.wup:6: PSZ: outline of 2 points encloses no area"},
        {h + "PSZ;\n", "bad.wup:6: PSZ: outline of 0 points encloses no area"},
        {"VERSION 3.4;\nPP 0,0;\n", "bad.wup:2: PP: no polygon is open here"},
        {h + "QS -10,45,90,0,0,0,s,0;\n", "bad.wup:6: QS: parameter 1 (ly): must not be negative"},
        {h + "QS 10,45,90;\n", "bad.wup:6: QS: parameter 4 (x): is missing"},
        {h + "QS 10,,90,0,0;\n", "bad.wup:6: QS: parameter 2 (bx): is empty"},
        {h + "ELA SIDEWAYS;\n", "bad.wup:6: ELA: parameter 1 (view): 'SIDEWAYS' is not INNEN"},
        {h + "PAF;\nKB 10,10,5,Acw,0,0,0,0;\n", "bad.wup:7: KB: an arc needs a PP point before it"},
        {std::string("\xFF\xFEV\0E\0R", 7), "bad.wup: UTF-16 text of an odd number of bytes (is the file cut short?)"},
        {std::string("VERSION 3.4;\nELB W\0AND;\n", 25), "bad.wup: a NUL byte in the text"},
    };
    for (const auto& [text, expected] : cases) {
        const std::string message = readError(text);
        EXPECT_EQ(message.rfind(expected, 0), 0u) << "expected: " << expected << "\n     got: " << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(WupReader, ReadsKeywordsOfLaterVersionsAndCountsProcessingItDoesNotPlan) {
    // 3.8: references, tilted nails; processing planes and units are counted, not planned.
    const Element e = parseWup(std::string("TXT written by hand;\n") + kHeader +
                                   "ELEMENTID b1a2;\nMODELLREF x;\nNR 100,100,100,100,1,10,0,10,0;\nUNIT group;\nPAF 2,0,1;\nPP 0,0;\nPP 10,0;\n"
                                   "ENDUNIT;\nRBE2 1,0,0,0,0,0,0;\nENDRBE2;\nSLI1 1,2,3;\nBT4 100,45,90,0,500,100,500,100,545,0,545,0,part,0;\n"
                                   "SZ 10,200;\n",
                               "v38.wup");
    EXPECT_EQ(e.nailCount(), 1);
    EXPECT_EQ(e.unplanned.at("UNIT").count, 1);
    EXPECT_EQ(e.unplanned.at("ENDUNIT").count, 1);
    EXPECT_EQ(e.unplanned.at("RBE2").count, 1);
    EXPECT_EQ(e.unplanned.at("SLI1").count, 1);
    EXPECT_TRUE(e.unknown.empty());
    ASSERT_EQ(e.warnings.size(), 1u) << e.warnings.front() << " / " << e.warnings.back();
    EXPECT_NE(e.warnings[0].find("tilted nails"), std::string::npos);
    ASSERT_EQ(e.members.size(), 2u);
    EXPECT_EQ(e.members[1].kind, ElementMemberKind::Part);
    EXPECT_NEAR(polygonArea(e.members[1].outline), 0.1 * 0.045, 1e-12);
    ASSERT_EQ(e.zones.size(), 1u);
    EXPECT_EQ(e.zones[0].kind, ZoneKind::BlockedPlate);
    EXPECT_EQ(e.zones[0].member, 1);
}

TEST(WupReader, ReadsTheLineEndsCommentsAndEncodingsOfOddFilesAsWritten) {
    // Lone CR line ends (old Mac files) are lines too.
    const Element cr = parseWup(std::string(kHeader).replace(0, 0, "").c_str() == nullptr ? "" : [] {
        std::string t = kHeader;
        std::replace(t.begin(), t.end(), '\n', '\r');
        return t + "NR 100,100,100,400,150,10;\r";
    }(), "cr.wup");
    EXPECT_EQ(cr.members.size(), 1u);
    EXPECT_EQ(cr.nailCount(), 3);
    // A second statement after a ';' is a comment, with a warning.
    const Element two = parseWup(std::string(kHeader) + "NR 100,100,100,100,0,10; NR 200,200,200,200,0,10;\n", "two.wup");
    EXPECT_EQ(two.nailCount(), 1);
    ASSERT_EQ(two.warnings.size(), 1u);
    EXPECT_NE(two.warnings[0].find("two.wup:6: text after ';' ('NR 200,200"), std::string::npos) << two.warnings[0];
    // Not valid UTF-8 (an encoded surrogate, an overlong '/'): read as Latin-1, never passed on.
    const Element latin = parseWup("VERSION 3.4;\nELN bad\xED\xA0\x80name\xC0\xAF;\n" + std::string(kHeader).substr(13), "l.wup");
    EXPECT_EQ(latin.name, "bad\xC3\xAD\xC2\xA0\xC2\x80name\xC3\x80\xC2\xAF");
    // UTF-16BE without a BOM; a lone surrogate in UTF-16 is refused.
    std::string be;
    for (char c : std::string(kHeader)) be += '\0', be += c;
    EXPECT_EQ(parseWup(be, "be.wup").members.size(), 1u);
    EXPECT_EQ(readError(std::string("\xFF\xFE" "V\0" "\x00\xD8" "E\0", 8)).rfind("bad.wup: a lone UTF-16 surrogate", 0), 0u);
    // ELA without a value is the default view; a TXT between NR and NBR keeps them together.
    const Element view = parseWup(std::string(kHeader) + "ELA;\nNR 100,100,100,100,0,10;\nTXT pattern;\nNBR 10,0,10;\n", "v.wup");
    EXPECT_EQ(view.viewedFrom, ElementSide::Inside);
    EXPECT_EQ(view.nailCount(), 2);
    EXPECT_NE(readError(std::string(kHeader) + "NR +-5,100,100,100,0,10;\n").find("'+-5' is not a number"), std::string::npos);
    EXPECT_EQ(parseWup(std::string(kHeader) + "PLI01 1,1,1,0,0;\n", "p.wup").unknown.count("PLI01"), 1u);
}

TEST(WupReader, ReadsCornerPartsOutlinesArcsAndCircles) {
    // BT4 and BT6 as the specification writes them: P1.1..P1.n, then P2.1..P2.n.
    const Element parts = parseWup(std::string(kHeader) +
                                       "BT4 2440,165,80,1375,80,1540,80,1540,1339,1375,1520,0,stud-S,0;\n"
                                       "BT6 100,100,90,0,0,50,0,100,0,100,100,50,100,0,100,0,hex,0;\n"
                                       "BTn 100,100,90,500,500,0,0,shaped;\nPP 500,500;\nPP 600,500;\nKB 600,600,50,Acc;\nPP 500,600;\nPP 500,500;\n",
                                   "parts.wup");
    ASSERT_EQ(parts.members.size(), 4u);
    // The trapezoid of the specification's example: (165 + 181) / 2 * 1440 ... in m^2.
    const double trapezoid = 0.5 * ((1.540 - 1.375) * (1.339 - 0.08) + (1.540 - 1.375) * (1.520 - 0.08));
    EXPECT_NEAR(polygonArea(parts.members[1].outline), trapezoid, 1e-9);
    EXPECT_NEAR(polygonArea(parts.members[2].outline), 0.1 * 0.1, 1e-12);
    // A half-turn arc of radius 50 mm bulging out of the 100 x 100 mm square's right side, drawn
    // with 16 chords a half turn.
    const double square = 0.1 * 0.1, halfDisc = 0.5 * 0.05 * 0.05 * 16 * std::sin(3.14159265358979 / 16);
    EXPECT_NEAR(polygonArea(parts.members[3].outline), square + halfDisc, 1e-9);
    EXPECT_GT(boundsOf(parts.members[3].outline).maxX, 0.649);
    // A radius 1 mm short of half its chord (exports round to the mm) is a half turn.
    EXPECT_EQ(readError(std::string(kHeader) + "PSF;\nPP 0,0;\nKB 17,17,11.5,Acc;\nPP 0,17;\nPP 0,0;\n"), "");
    EXPECT_NE(readError(std::string(kHeader) + "PSF;\nPP 0,0;\nKB 17,17,10,Acc;\nPP 0,17;\nPP 0,0;\n").find("shorter than half the chord"),
              std::string::npos);
}

TEST(WupReader, HostileSizesAreReadOrRefusedInBoundedTime) {
    auto seconds = [](const std::function<void()>& f) {
        const auto start = std::chrono::steady_clock::now();
        f();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    // A megabyte of blank lines between statements.
    EXPECT_LT(seconds([] { parseWup(std::string(kHeader) + std::string(1 << 20, '\n') + "TXT end;\n", "blank.wup"); }), 5.0);
    // A million nails under a PSF of 8000 points.
    std::string zone = "VERSION 3.4;\nELM 999999,1000,100;\nPLI1 999999,1000,10,0,0,40,b,90;\nNR 0,500,999999,500,1,10;\nPSF;\n";
    for (int k = 0; k <= 8000; ++k) {
        const double a = 2 * 3.14159265358979 * (k % 8000) / 8000;
        zone += "PP " + std::to_string(500000 + 499000 * std::cos(a)) + "," + std::to_string(500 + 400 * std::sin(a)) + ";\n";
    }
    EXPECT_LT(seconds([&] {
                  try {
                      elementWork(parseWup(zone, "zone.wup"));
                  } catch (const InputError& e) {
                      EXPECT_NE(std::string(e.what()).find("zone.wup: taking the nails of its blocked zones out asks for more than"),
                                std::string::npos) << e.what();
                  }
              }),
              10.0);
    // 40 000 members side by side, each touching its neighbours.
    std::string members = "VERSION 3.4;\nELM 1000000,3000,100;\n";
    for (int k = 0; k < 20000; ++k)
        members += "QS 2000,10,90," + std::to_string(20 * k) + ",0,0,s,0;\nLS 10,10,90," + std::to_string(20 * k + 10) + ",500,0,n,0;\n";
    EXPECT_LT(seconds([&] { elementWork(parseWup(members, "members.wup")); }), 10.0);
}

TEST(ElementWork, APsfBlocksNailsOnlyWithControlCodeZero) {
    const std::string lines = std::string(kHeader) + "NR 100,100,100,400,150,10;\n";
    for (const auto& [code, blocked] : std::vector<std::pair<int, int>>{{0, 1}, {1, 0}, {2, 0}}) {
        const Element e = parseWup(lines + "PSF;\nPP 50,200,0," + std::to_string(code) + ";\nPP 150,200;\nPP 150,300;\nPP 50,300;\nPP 50,200;\n", "psf.wup");
        ASSERT_EQ(e.zones.size(), 1u);
        EXPECT_EQ(e.zones[0].code, code);
        EXPECT_EQ(elementWork(e).nailsBlocked(), blocked) << "code " << code;
        EXPECT_EQ(parseWup(writeWupText(e), "w.wup").zones[0].code, code);
    }
}

TEST(ElementWork, AnElementViewedFromOutsideHasItsFrameNailedFromOutside) {
    const Element e = parseWup("VERSION 3.4;\nELA AUSSEN;\nELM 1000,1000,100;\nUG 1000,45,90,0,0,0,p,0;\nQS 955,45,90,0,45,0,s,0;\n"
                               "PLA1 1000,1000,10,0,0,40,b,-10;\nNR 22,100,22,900,200,10;\nPLI1 1000,1000,10,0,0,40,c,90;\nNR 22,100,22,900,200,10;\n",
                               "out.wup");
    const ElementWork w = elementWork(e);
    ASSERT_EQ(w.phases.size(), 3u);
    EXPECT_TRUE(w.phases[0].turned);
    EXPECT_DOUBLE_EQ(w.phases[0].workPlane, 0);
    EXPECT_EQ(w.phases[0].joints.size(), 1u);
    EXPECT_EQ(w.phases[1].name, "PLA1");
    EXPECT_EQ(w.phases[2].name, "PLI1");
}

TEST(ElementWork, PhasesFollowTheLayersBlockedSurfacesTakeTheirNailsAndProtectionZonesStand) {
    const Element e = parseWup(wallBytes(), "wall.wup");
    const ElementWork w = elementWork(e);
    ASSERT_EQ(w.phases.size(), 3u);
    EXPECT_EQ(w.phases[0].name, "frame");
    EXPECT_EQ(w.phases[1].name, "PLI1");
    EXPECT_EQ(w.phases[2].name, "PLA1");
    EXPECT_TRUE(w.phases[2].turned);
    // Five studs on two plates, the sill between two studs: 12 joints of 2 nails.
    EXPECT_EQ(w.phases[0].joints.size(), 12u);
    EXPECT_EQ(w.phases[0].nails(), 24);
    // The PSF over (600..700, 1200..1400) mm holds the nail at y 1300 of the line at x 622.
    const ElementPhase& inside = phaseNamed(w, "PLI1");
    EXPECT_EQ(inside.nailsBlocked, 1);
    EXPECT_EQ(inside.nails(), 59);
    for (const NailLine& l : inside.lines)
        for (const Nail& n : l.nails) EXPECT_FALSE(std::abs(n.position.x - 0.622) < 1e-9 && std::abs(n.position.y - 1.3) < 1e-9);
    EXPECT_EQ(w.nails(), 24 + 59 + 26);
    EXPECT_EQ(w.nailsBlocked(), 1);
    // The PSZ of PLA1 stands in its phase, not before.
    auto protection = [](const ElementPhase& p) {
        return std::count_if(p.obstacles.begin(), p.obstacles.end(), [](const PhaseObstacle& o) { return o.protectionZone; });
    };
    EXPECT_EQ(protection(inside), 0);
    EXPECT_EQ(protection(phaseNamed(w, "PLA1")), 1);
    // Framing rules: a machine that does not nail framing has no frame phase.
    ElementWorkRules noFraming;
    noFraming.nailsFraming = false;
    EXPECT_EQ(elementWork(e, noFraming).phases.front().name, "PLI1");
}

TEST(ElementWork, WhatStandsProudOfTheWorkPlaneIsAnObstacle) {
    // A 60 mm block on the boards of PLI1 (a built-in part standing above them).
    const Element e = parseWup(std::string(kHeader) + "NR 100,100,100,100,0,10;\nEBT 200,200,60,500,500,0,block,100;\n", "proud.wup");
    const ElementWork w = elementWork(e);
    const ElementPhase& layer = phaseNamed(w, "PLI1");
    ASSERT_EQ(layer.obstacles.size(), 1u);
    EXPECT_NEAR(layer.obstacles[0].zMin, 0, 1e-12);
    EXPECT_NEAR(layer.obstacles[0].zMax, 0.06, 1e-12);
    EXPECT_EQ(layer.obstacles[0].label, "EBT line 7");
}

// Members, boards, nail lines and zones of two elements agree to the writer's 1e-6 m.
void expectSameElement(const Element& a, const Element& b) {
    auto samePolygon = [](const Polygon& p, const Polygon& q) {
        if (p.size() != q.size()) return false;
        for (size_t i = 0; i < p.size(); ++i)
            if (std::abs(p[i].x - q[i].x) > 1e-6 || std::abs(p[i].y - q[i].y) > 1e-6) return false;
        return true;
    };
    ASSERT_EQ(a.members.size(), b.members.size());
    for (size_t i = 0; i < a.members.size(); ++i) {
        EXPECT_EQ(a.members[i].kind, b.members[i].kind) << i;
        EXPECT_EQ(a.members[i].name, b.members[i].name) << i;
        EXPECT_TRUE(samePolygon(a.members[i].outline, b.members[i].outline)) << i;
        EXPECT_NEAR(a.members[i].zMin, b.members[i].zMin, 1e-6);
        EXPECT_NEAR(a.members[i].zMax, b.members[i].zMax, 1e-6);
    }
    ASSERT_EQ(a.boards.size(), b.boards.size());
    for (size_t i = 0; i < a.boards.size(); ++i) {
        EXPECT_EQ(a.boards[i].layer, b.boards[i].layer);
        EXPECT_TRUE(samePolygon(a.boards[i].outline, b.boards[i].outline)) << i;
        EXPECT_NEAR(a.boards[i].z, b.boards[i].z, 1e-6);
        EXPECT_NEAR(a.boards[i].thickness, b.boards[i].thickness, 1e-6);
    }
    ASSERT_EQ(a.nailLines.size(), b.nailLines.size());
    for (size_t i = 0; i < a.nailLines.size(); ++i) {
        const NailLine &l = a.nailLines[i], &m = b.nailLines[i];
        EXPECT_EQ(l.layer, m.layer);
        EXPECT_EQ(l.unit, m.unit);
        ASSERT_EQ(l.nails.size(), m.nails.size()) << "line " << i;
        for (size_t k = 0; k < l.nails.size(); ++k) {
            EXPECT_NEAR(l.nails[k].position.x, m.nails[k].position.x, 1e-6);
            EXPECT_NEAR(l.nails[k].position.y, m.nails[k].position.y, 1e-6);
            EXPECT_NEAR(l.nails[k].position.z, m.nails[k].position.z, 1e-6);
            EXPECT_EQ(l.nails[k].unit, m.nails[k].unit);
        }
    }
    ASSERT_EQ(a.zones.size(), b.zones.size());
    for (size_t i = 0; i < a.zones.size(); ++i) {
        EXPECT_EQ(a.zones[i].kind, b.zones[i].kind);
        EXPECT_EQ(a.zones[i].member, b.zones[i].member);
        EXPECT_TRUE(samePolygon(a.zones[i].outline, b.zones[i].outline)) << i;
    }
}

TEST(WupWriter, ReadingWhatItWroteGivesTheSameElement) {
    const Element read = parseWup(wallBytes(), "wall.wup");
    expectSameElement(read, parseWup(writeWupText(read), "written.wup"));
    for (const FrameKind kind : {FrameKind::Wall, FrameKind::Floor, FrameKind::Multi}) {
        FrameRules rules;
        rules.kind = kind;
        const Frame frame = FrameGenerator(rules).frame(123, 0);
        const Element generated = elementFromFrame(frame, toString(kind));
        ASSERT_GT(generated.nailLines.size(), 10u) << toString(kind);
        expectSameElement(generated, parseWup(writeWupText(generated), "generated.wup"));
    }
}

TEST(FrameElement, EveryNailOfAGeneratedElementIsOnABoardAndOverAMember) {
    FrameRules rules;
    rules.kind = FrameKind::Wall;
    const Frame frame = FrameGenerator(rules).frame(7, 3);
    const Element e = elementFromFrame(frame, "wall");
    ASSERT_GT(e.nailCount(), 100);
    for (const NailLine& l : e.nailLines)
        for (const Nail& n : l.nails) {
            const bool onBoard = std::any_of(e.boards.begin(), e.boards.end(),
                                             [&](const ElementBoard& b) { return containsPoint(b.outline, n.position.x, n.position.y); });
            const bool overMember = std::any_of(e.members.begin(), e.members.end(),
                                                [&](const ElementMember& m) { return containsPoint(m.outline, n.position.x, n.position.y); });
            EXPECT_TRUE(onBoard && overMember) << n.position.x << ", " << n.position.y;
        }
    // Every stud stands on both plates: the frame phase finds two joints a stud.
    int studs = 0;
    for (const ElementMember& m : e.members) studs += m.kind == ElementMemberKind::Stud;
    EXPECT_GE(static_cast<int>(elementWork(e).phases.front().joints.size()), studs);
}

}  // namespace
}  // namespace gantryplan
