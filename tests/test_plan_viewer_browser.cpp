// plan.html in a real browser: headless Chromium (software WebGL) opens the page from file://,
// runs it for a few seconds of virtual time, and we read back its DOM and a screenshot. The page
// records script errors in data-viewer-errors and sets data-viewer-state="ready" after its first
// frame (viewer/plan-page.html). Chromium is a project dependency (scripts/setup.sh): without it
// these tests fail, they do not skip.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <zlib.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>

#include "PlanFixture.h"
#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/PlanPicture.h"
#include "gantryplan/pipeline/PlanViewer.h"

using namespace gantryplan;

namespace {
struct Page {
    std::map<std::string, std::string> root;     // attributes of <html>
    std::map<std::string, std::string> readout;  // attributes of the time readout
    std::string readoutText;
    std::filesystem::path screenshot;
};

std::map<std::string, std::string> attributes(const std::string& tag) {
    std::map<std::string, std::string> out;
    const std::regex attribute("([a-zA-Z-]+)=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attribute); it != std::sregex_iterator(); ++it) out[(*it)[1]] = (*it)[2];
    return out;
}

// Loads the page (with `hash`, e.g. "t=12.5") and returns what its DOM says after it ran.
Page openInChromium(const std::filesystem::path& html, const std::string& hash, const std::filesystem::path& work) {
    const std::string chromium = GANTRYPLAN_CHROMIUM;
    if (chromium.empty() || !std::filesystem::exists(chromium))
        throw std::runtime_error("chromium not found (scripts/setup.sh installs it; configure found '" + chromium + "')");
    Page page;
    page.screenshot = work / "screenshot.png";
    const std::string command = "timeout 90 '" + chromium + "' --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
                                "--disable-quic --no-first-run --disable-background-networking --disable-component-update "
                                "--disable-sync --user-data-dir='" + (work / "profile").string() + "' --virtual-time-budget=8000 "
                                "--window-size=1200,800 --hide-scrollbars --screenshot='" + page.screenshot.string() + "' "
                                "--dump-dom 'file://" + std::filesystem::absolute(html).string() + "#" + hash + "' 2>'" +
                                (work / "chromium.log").string() + "'";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot start chromium");
    std::string dom;
    std::array<char, 1 << 16> buffer{};
    for (size_t got; (got = fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) dom.append(buffer.data(), got);
    const int status = pclose(pipe);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("chromium failed (status " + std::to_string(status) + "), see " + (work / "chromium.log").string());
    std::smatch m;
    if (std::regex_search(dom, m, std::regex("<html[^>]*>"))) page.root = attributes(m[0]);
    if (std::regex_search(dom, m, std::regex("<output id=\"readout\"([^>]*)>([^<]*)</output>"))) {
        page.readout = attributes(m[1]);
        page.readoutText = m[2];
    }
    return page;
}

struct Image {
    int width = 0, height = 0;
    std::vector<std::array<std::uint8_t, 3>> pixels;  // RGB, row by row
};

std::uint32_t bigEndian(const std::string& bytes, size_t at) {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
}

// 8-bit RGB or RGBA, non-interlaced PNG (what Chromium writes): chunks, inflate, undo the filters.
Image readPng(const std::filesystem::path& file) {
    const std::string bytes = readTextFile(file);
    if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw std::runtime_error(file.string() + ": not a PNG");
    Image image;
    int channels = 0;
    std::string compressed;
    for (size_t at = 8; at + 8 <= bytes.size();) {
        const std::uint32_t length = bigEndian(bytes, at);
        const std::string type = bytes.substr(at + 4, 4), data = bytes.substr(at + 8, length);
        if (type == "IHDR") {
            image.width = static_cast<int>(bigEndian(data, 0));
            image.height = static_cast<int>(bigEndian(data, 4));
            if (data[8] != 8 || data[12] != 0 || (data[9] != 2 && data[9] != 6))
                throw std::runtime_error("unsupported PNG: depth " + std::to_string(int(data[8])) + " colour " + std::to_string(int(data[9])));
            channels = data[9] == 6 ? 4 : 3;
        } else if (type == "IDAT") {
            compressed += data;
        }
        at += 12 + length;
    }
    const size_t stride = static_cast<size_t>(image.width) * channels;
    std::vector<std::uint8_t> raw((stride + 1) * image.height);
    uLongf rawSize = raw.size();
    if (uncompress(raw.data(), &rawSize, reinterpret_cast<const Bytef*>(compressed.data()), compressed.size()) != Z_OK || rawSize != raw.size())
        throw std::runtime_error(file.string() + ": bad PNG data");
    std::vector<std::uint8_t> previous(stride, 0), row(stride);
    for (int y = 0; y < image.height; ++y) {
        const std::uint8_t filter = raw[y * (stride + 1)];
        const std::uint8_t* in = &raw[y * (stride + 1) + 1];
        for (size_t i = 0; i < stride; ++i) {
            const int a = i >= static_cast<size_t>(channels) ? row[i - channels] : 0, b = previous[i],
                      c = i >= static_cast<size_t>(channels) ? previous[i - channels] : 0;
            int predictor = 0;
            if (filter == 1) predictor = a;
            else if (filter == 2) predictor = b;
            else if (filter == 3) predictor = (a + b) / 2;
            else if (filter == 4) {
                const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
                predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
            }
            row[i] = static_cast<std::uint8_t>(in[i] + predictor);
        }
        for (int x = 0; x < image.width; ++x)
            image.pixels.push_back({row[x * channels], row[x * channels + 1], row[x * channels + 2]});
        previous = row;
    }
    return image;
}

// Pixels that are neither the page's background nor the panels' white: what WebGL drew, mostly.
double drawnShare(const Image& image) {
    int n = 0;
    for (const auto& p : image.pixels) {
        const bool background = std::abs(p[0] - 0xf3) <= 3 && std::abs(p[1] - 0xf4) <= 3 && std::abs(p[2] - 0xf6) <= 3;
        n += !background && !(p[0] >= 250 && p[1] >= 250 && p[2] >= 250);
    }
    return n / static_cast<double>(image.pixels.size());
}

int countNear(const Image& image, std::array<int, 3> colour, int tolerance) {
    int n = 0;
    for (const auto& p : image.pixels)
        n += std::abs(p[0] - colour[0]) <= tolerance && std::abs(p[1] - colour[1]) <= tolerance && std::abs(p[2] - colour[2]) <= tolerance;
    return n;
}

std::filesystem::path writePage(const PlanViewScene& scene, const std::filesystem::path& dir) {
    const auto file = dir / "plan.html";
    writeFileAtomically(file, planHtml(scene));
    return file;
}
}  // namespace

TEST(PlanViewerBrowser, DefaultScenarioRendersWithoutErrorsAndTheToolFollowsTheSlider) {
    const Plan p = test::planScenario("beams-s123-000.json", "oracle");
    const PlanViewScene scene =
        planViewScene(p.workcell, *p.map, tourPaths(p.matrix, p.result.solution), p.result.solution, p.trajectory, "beams test", {"travel", "execution"});
    // A time in the middle of a travel move of the second tour, away from any sample.
    size_t probe = 0;
    for (size_t i = 0; i + 1 < scene.samples.size() && !probe; ++i)
        if (scene.samples[i].segmentKind == "travel" && scene.samples[i].tour == 1 && scene.samples[i + 1].segmentKind == "travel" &&
            scene.samples[i + 1].time - scene.samples[i].time > 0.02)
            probe = i;
    ASSERT_GT(probe, 0u);
    const double t = 0.5 * (scene.samples[probe].time + scene.samples[probe + 1].time);
    const auto dir = test::freshTempDir("browser");
    const Page page = openInChromium(writePage(scene, dir), "t=" + std::to_string(t), dir);

    EXPECT_EQ(page.root.count("data-viewer-errors"), 0u) << page.root.at("data-viewer-errors");
    ASSERT_EQ(page.root.count("data-viewer-state"), 1u);
    ASSERT_EQ(page.root.at("data-viewer-state"), "ready") << "the page never drew its first frame";
    EXPECT_EQ(page.root.at("data-tours"), std::to_string(scene.tours.size()));
    EXPECT_EQ(page.root.at("data-samples"), std::to_string(scene.samples.size()));
    EXPECT_EQ(page.root.at("data-obstacles"), std::to_string(scene.boxes.size() + scene.cylinders.size()));
    // The readout names the segment the trajectory is in at t.
    EXPECT_EQ(page.readout.at("data-segment"), "travel");
    EXPECT_EQ(page.readout.at("data-task"), std::to_string(scene.samples[probe].task));
    EXPECT_EQ(page.readout.at("data-tour"), "1");
    char expectedTime[64];
    std::snprintf(expectedTime, sizeof expectedTime, "t %.1f / %.1f s", t, scene.duration);
    EXPECT_EQ(page.readoutText.rfind(expectedTime, 0), 0u) << page.readoutText;

    // Not blank: much of the picture is neither background nor panel, the first tours' paths show
    // in their colours (far more pixels than the legend's colour chips hold), and so does the tool.
    const Image shot = readPng(page.screenshot);
    ASSERT_EQ(shot.width, 1200);
    ASSERT_EQ(shot.height, 800);
    EXPECT_GT(drawnShare(shot), 0.15) << "mostly background";
    EXPECT_GT(countNear(shot, {0x1f, 0x77, 0xb4}, 24), 400) << "tour 1's path is missing";
    EXPECT_GT(countNear(shot, {0xd6, 0x27, 0x28}, 24), 400) << "tour 2's path is missing";
    int toolPixels = 0;  // the tool is lit orange: red high, blue low, green between
    for (const auto& px : shot.pixels) toolPixels += px[0] > 150 && px[2] < 90 && px[1] > px[2] + 30 && px[1] < px[0] - 30;
    EXPECT_GT(toolPixels, 150) << "the tool is missing";
}

TEST(PlanViewerBrowser, MapCellsAndACylinderToolRender) {
    // The shipped map scenario with a cylinder tool (no shipped scenario has one).
    const Plan p = test::planScenario("map-geb079-s123-000.json", "rrtstar", [](Workcell& w) {
        w.tool.kind = ToolShape::Kind::Cylinder;
        w.tool.radius = 0.07;
    });
    const PlanViewScene scene = planViewScene(p.workcell, *p.map, tourPaths(p.matrix, p.result.solution), p.result.solution, p.trajectory, "map test", {});
    ASSERT_GT(scene.voxels.size(), 1000u);
    const auto dir = test::freshTempDir("browser-map");
    const Page page = openInChromium(writePage(scene, dir), "t=30", dir);
    EXPECT_EQ(page.root.count("data-viewer-errors"), 0u) << page.root.at("data-viewer-errors");
    ASSERT_EQ(page.root.count("data-viewer-state"), 1u);
    EXPECT_EQ(page.root.at("data-viewer-state"), "ready");
    EXPECT_EQ(page.root.at("data-voxels"), std::to_string(scene.voxels.size()));
    const Image shot = readPng(page.screenshot);
    EXPECT_GT(drawnShare(shot), 0.15) << "mostly background";
}

TEST(PlanViewerBrowser, AnElementPhaseShowsItsBoardsLinesAndTheNailsSetByThen) {
    PlanSettings settings;
    settings.costs = "euclidean";
    settings.seed = 3;
    const ElementPlan plan = planElementFile(test::testDataDir() / "wup" / "wall-latin1-crlf.wup", defaultMachine(), settings);
    const PhasePlan& phase = plan.phases.at(1);  // PLI1: boards on the frame
    ASSERT_EQ(phase.name, "PLI1");
    const auto dir = test::freshTempDir("browser-element");
    writeElementPlanFiles(plan, dir);
    // Halfway: the nails whose shot is done by then are set, the others remain.
    const double t = 0.5 * phase.trajectory.duration();
    int setByThen = 0, nails = 0;
    for (const PhaseShot& shot : phaseShots(phase)) {
        const TrajectorySegment& s = phase.trajectory.segments()[shot.segment];
        setByThen += s.startTime + s.duration <= t;
        ++nails;
    }
    ASSERT_GT(setByThen, 0);
    ASSERT_LT(setByThen, nails);
    const Page page = openInChromium(dir / "PLI1.html", "t=" + std::to_string(t), dir);
    EXPECT_EQ(page.root.count("data-viewer-errors"), 0u) << page.root.at("data-viewer-errors");
    ASSERT_EQ(page.root.count("data-viewer-state"), 1u);
    ASSERT_EQ(page.root.at("data-viewer-state"), "ready");
    EXPECT_EQ(page.root.at("data-solids"), std::to_string(phase.laid.size()));
    EXPECT_EQ(page.root.at("data-lines"), std::to_string(phase.tasks.size()));
    EXPECT_EQ(page.root.at("data-nails"), std::to_string(nails));
    EXPECT_EQ(page.readout.at("data-nails-set"), std::to_string(setByThen));
    const Image shot = readPng(page.screenshot);
    EXPECT_GT(drawnShare(shot), 0.15) << "mostly background";
}
