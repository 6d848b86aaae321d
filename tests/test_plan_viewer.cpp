// The plan viewer's scene (what plan.html shows) and the page around it, in-process. The browser
// test (test_plan_viewer_browser.cpp) loads such pages in Chromium.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "PlanFixture.h"
#include "ViewerAssets.h"
#include "gantryplan/pipeline/PlanPicture.h"
#include "gantryplan/pipeline/PlanViewer.h"

using namespace gantryplan;

namespace {
PlanViewScene sceneOf(const Plan& p, const PlanViewLimits& limits = {}) {
    return planViewScene(p.workcell, *p.map, tourPaths(p.matrix, p.result.solution), p.result.solution, p.trajectory, "title", {"legend line"}, limits);
}

double gapToTravelBand(const Workcell& w, const PlanViewVoxel& v) {
    const double half = 0.5 * v.size;
    return std::max({0.0, w.travelHeight - (v.centre.z + half), (v.centre.z - half) - (w.travelHeight + w.tool.height)});
}

bool samePoint(const Point3& a, const Point3& b, double tolerance) {
    return std::fabs(a.x - b.x) <= tolerance && std::fabs(a.y - b.y) <= tolerance && std::fabs(a.z - b.z) <= tolerance;
}

std::string slurp(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

TEST(PlanViewScene, HoldsTheWorkcellTheToursAndTheSampledTrajectory) {
    const Plan p = test::planScenario("mixed-s123-000.json", "oracle");
    const PlanViewScene scene = sceneOf(p);
    EXPECT_EQ(scene.boxes.size(), p.workcell.boxes.size());
    EXPECT_EQ(scene.cylinders.size(), p.workcell.cylinders.size());
    ASSERT_FALSE(scene.cylinders.empty());
    EXPECT_TRUE(scene.voxels.empty());  // primitives only: drawn as solids, not as map cells
    EXPECT_EQ(scene.legend, std::vector<std::string>{"legend line"});

    // Every task is served, by exactly the tours the solution sends there; tour nails add up.
    ASSERT_EQ(scene.tasks.size(), p.workcell.tasks.size());
    ASSERT_EQ(scene.tours.size(), p.result.solution.tours.size());
    int nails = 0, demand = 0;
    for (const PlanViewTour& t : scene.tours) nails += t.nails;
    for (const PlanViewTask& t : scene.tasks) {
        demand += t.demandNails;
        ASSERT_FALSE(t.tours.empty()) << "task " << t.id;
        for (int k : t.tours) {
            const auto& visits = p.result.solution.tours.at(static_cast<size_t>(k)).visits;
            EXPECT_TRUE(std::any_of(visits.begin(), visits.end(), [&](const Visit& v) { return v.task == t.id && v.nails > 0; }))
                << "task " << t.id << " tour " << k;
        }
    }
    EXPECT_EQ(nails, demand);
    const auto paths = tourPaths(p.matrix, p.result.solution);
    for (size_t k = 0; k < scene.tours.size(); ++k) {
        EXPECT_EQ(scene.tours[k].path.size(), paths[k].size());
        EXPECT_TRUE(samePoint(scene.tours[k].path.front(), p.workcell.travelPoint(0), 1e-12));
        EXPECT_TRUE(samePoint(scene.tours[k].path.back(), p.workcell.travelPoint(0), 1e-12));
    }

    // Samples: from 0 to the end, no wider apart than asked, on the trajectory, and every segment
    // starts on a sample labelled with that segment's kind, node and tour.
    ASSERT_GT(scene.samples.size(), 100u);
    EXPECT_EQ(scene.samples.front().time, 0.0);
    EXPECT_NEAR(scene.samples.back().time, p.trajectory.duration(), 1e-9);
    EXPECT_DOUBLE_EQ(scene.duration, p.trajectory.duration());
    for (size_t i = 0; i < scene.samples.size(); ++i) {
        const PlanViewSample& s = scene.samples[i];
        if (i) {
            EXPECT_LE(s.time - scene.samples[i - 1].time, 0.1 + 1e-9) << i;
            EXPECT_GE(s.time, scene.samples[i - 1].time) << i;
        }
        EXPECT_TRUE(samePoint(s.position, p.trajectory.stateAt(s.time).position, 1e-9)) << "sample " << i << " t " << s.time;
    }
    for (const TrajectorySegment& seg : p.trajectory.segments()) {
        const bool labelled = std::any_of(scene.samples.begin(), scene.samples.end(), [&](const PlanViewSample& s) {
            return s.time == seg.startTime && s.segmentKind == toString(seg.kind) && s.task == seg.node && s.tour == seg.tour;
        });
        EXPECT_TRUE(labelled) << toString(seg.kind) << " at " << seg.startTime;
    }

    // A long plan gets fewer samples: the interval widens to duration / maxSamples.
    PlanViewLimits few;
    few.maxSamples = 200;
    const PlanViewScene sparse = sceneOf(p, few);
    EXPECT_LE(sparse.samples.size(), 200 + p.trajectory.segments().size() + 1);
    EXPECT_LT(sparse.samples.size(), scene.samples.size() / 2);
    for (size_t i = 1; i < sparse.samples.size(); ++i)
        EXPECT_LE(sparse.samples[i].time - sparse.samples[i - 1].time, p.trajectory.duration() / 200 + 1e-9);
}

TEST(PlanViewScene, MapCellsAreTheWorkspacesOccupiedCellsNearestTheTravelBandFirst) {
    // The shipped map scenario plus one box: its cells are drawn as the box, not as map cells.
    const Plan p = test::planScenario("map-geb079-s123-000.json", "rrtstar", [](Workcell& w) {
        w.boxes.push_back({{2.0, 3.0, 0.1}, {2.2, 3.2, 0.8}, "test crate"});
    });
    const Workcell& w = p.workcell;
    PlanViewLimits all;
    all.maxVoxels = 1 << 30;
    const PlanViewScene full = sceneOf(p, all);
    ASSERT_GT(full.mapVoxelsInWorkspace, 1000);
    ASSERT_EQ(full.voxels.size(), static_cast<size_t>(full.mapVoxelsInWorkspace));
    for (const PlanViewVoxel& v : full.voxels) {
        const double h = 0.5 * v.size;
        ASSERT_GT(v.size, 0);
        EXPECT_TRUE(v.centre.x + h > w.workspaceMin.x && v.centre.x - h < w.workspaceMax.x && v.centre.y + h > w.workspaceMin.y &&
                    v.centre.y - h < w.workspaceMax.y && v.centre.z + h > w.workspaceMin.z && v.centre.z - h < w.workspaceMax.z);
        const BoxObstacle& b = w.boxes.back();
        EXPECT_FALSE(v.centre.x + h > b.min.x && v.centre.x - h < b.max.x && v.centre.y + h > b.min.y && v.centre.y - h < b.max.y &&
                     v.centre.z + h > b.min.z && v.centre.z - h < b.max.z)
            << "a cell of the box is drawn as a map cell at " << v.centre.x << " " << v.centre.y << " " << v.centre.z;
    }
    EXPECT_NE(full.legend.back().find(std::to_string(full.mapVoxelsInWorkspace) + " occupied cells"), std::string::npos);

    PlanViewLimits capped;
    capped.maxVoxels = 500;
    const PlanViewScene few = sceneOf(p, capped);
    EXPECT_EQ(few.mapVoxelsInWorkspace, full.mapVoxelsInWorkspace);
    ASSERT_EQ(few.voxels.size(), 500u);
    EXPECT_NE(few.legend.back().find("500 of " + std::to_string(full.mapVoxelsInWorkspace)), std::string::npos) << few.legend.back();
    double keptFarthest = 0;
    for (const PlanViewVoxel& v : few.voxels) keptFarthest = std::max(keptFarthest, gapToTravelBand(w, v));
    int nearer = 0;  // cells of the full list strictly nearer than the farthest kept one: all must be kept
    for (const PlanViewVoxel& v : full.voxels) nearer += gapToTravelBand(w, v) < keptFarthest;
    EXPECT_LE(nearer, 500);
}

TEST(PlanHtml, InlinesTheViewerAndThreeJsAroundTheSceneJson) {
    const Plan p = test::planScenario("beams-s123-000.json", "oracle");
    const PlanViewScene scene = sceneOf(p);
    const std::string html = planHtml(scene);
    EXPECT_EQ(html.rfind("<!doctype html>", 0), 0u);
    // Self-contained: nothing is loaded from a file or the network.
    EXPECT_FALSE(std::regex_search(html, std::regex("<script[^>]*\\ssrc=|<link[\\s>]|<img[\\s>]|<iframe[\\s>]")));
    // Every inlined script closes where it should: as many element ends as starts.
    const auto count = [&](const std::string& what) {
        size_t n = 0;
        for (size_t at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("<script"), count("</script>"));
    EXPECT_EQ(count("<script"), 8u);  // error capture, licence, 3 three.js modules, module loader, scene, viewer

    // The scene JSON in the page is planViewJson, rounded to 0.1 mm / 0.1 ms.
    const std::string open = "<script type=\"application/json\" id=\"plan-scene\">";
    const size_t begin = html.find(open) + open.size(), end = html.find("</script>", begin);
    ASSERT_NE(html.find(open), std::string::npos);
    const std::string sceneText = html.substr(begin, end - begin);
    EXPECT_EQ(nlohmann::json::parse(sceneText), planViewJson(scene));
    EXPECT_FALSE(std::regex_search(sceneText, std::regex("\\d\\.\\d{5,}"))) << "unrounded number in the scene";
    const nlohmann::json j = planViewJson(scene);
    EXPECT_EQ(j["tours"].size(), scene.tours.size());
    EXPECT_EQ(j["trajectory"]["samples"].size(), scene.samples.size());
    EXPECT_EQ(j["tool"]["shape"], "box");

    // The embedded files are the source tree's, byte for byte (no path of them is in the binary).
    const std::filesystem::path viewer = std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "viewer";
    for (const char* name : {"plan-page.html", "plan-viewer.js", "vendor/three/LICENSE", "vendor/three/three.core.js",
                             "vendor/three/three.module.js", "vendor/three/addons/controls/OrbitControls.js"})
        EXPECT_TRUE(viewerAsset(name) == slurp(viewer / name)) << name;
    EXPECT_THROW(viewerAsset("nope.js"), InternalError);
    EXPECT_NE(html.find("The MIT License"), std::string::npos);
    EXPECT_NE(html.find("REVISION = '187'"), std::string::npos);
}

TEST(PlanViewScene, MeshesAreDrawnAsTheirTrianglesOrAsBoundingBoxesWhenLarge) {
    const Plan p = test::planScenario("fixture-mesh.json", "rrtstar");
    ASSERT_EQ(p.workcell.meshes.size(), 1u);
    const MeshObstacle& m = p.workcell.meshes.front();
    const nlohmann::json scene = planViewJson(sceneOf(p));
    ASSERT_EQ(scene.at("meshes").size(), 1u);
    const auto& coordinates = scene.at("meshes")[0].at("triangles");
    ASSERT_EQ(coordinates.size(), 9 * m.triangles.size());
    EXPECT_NEAR(coordinates[0].get<double>(), m.triangles[0].a.x, 1e-6);
    EXPECT_NEAR(coordinates[8].get<double>(), m.triangles[0].c.z, 1e-6);
    EXPECT_NEAR(scene.at("meshes")[0].at("top").get<double>(), 1.3, 1e-6);
    EXPECT_TRUE(scene.at("boxes").empty());
    PlanViewLimits few;
    few.maxMeshTriangles = 11;
    const PlanViewScene boxed = sceneOf(p, few);
    EXPECT_TRUE(boxed.meshes.empty());
    ASSERT_EQ(boxed.boxes.size(), 1u);
    EXPECT_NEAR(boxed.boxes[0].max.z, m.max.z, 1e-12);
    EXPECT_NE(boxed.boxes[0].label.find("bounding box"), std::string::npos);
}
