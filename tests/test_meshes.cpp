// Triangle-mesh obstacles (STL, OBJ): reading them, the separating-axis test, voxelisation
// (surface and the inside of a closed mesh), the exact checker's FCL tests and conservative
// advancement against the same solid as a box, the descent check and path costs around a mesh.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "ExactCells.h"
#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/environments/TriangleMesh.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"

using namespace gantryplan;
namespace fs = std::filesystem;

namespace {
// The box [lo, hi] (meshOfBox's 12 outward-facing triangles) as ASCII STL text scaled by 1 / unit.
std::string boxStl(const Point3& lo, const Point3& hi, double unit = 1.0) {
    std::ostringstream s;
    s.precision(17);
    s << "solid box\n";
    for (const Triangle& t : meshOfBox({lo, hi, "box"}).triangles) {
        s << " facet normal 0 0 0\n  outer loop\n";
        for (const Point3& p : {t.a, t.b, t.c}) s << "   vertex " << p.x / unit << " " << p.y / unit << " " << p.z / unit << "\n";
        s << "  endloop\n endfacet\n";
    }
    s << "endsolid box\n";
    return s.str();
}

fs::path writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
    return path;
}

// The exact cell (tests/ExactCells.h) with a third task, in either geometry.
Workcell cell(ObstacleGeometry geometry) {
    Workcell w = test::exactCell();
    w.name = "mesh";
    w.geometry = geometry;
    w.tasks.push_back({{2.0, 0.3, 0.2}, 3});
    return w;
}

// The solid [lo, hi] once as a box and once as a mesh read from an STL file in millimetres.
std::pair<Workcell, Workcell> boxAndMesh(ObstacleGeometry geometry, const Point3& lo, const Point3& hi, const std::string& tag) {
    const fs::path dir = test::freshTempDir(tag);
    const fs::path stl = writeText(dir / "solid.stl", boxStl(lo, hi, 0.001));
    Workcell box = cell(geometry), mesh = cell(geometry);
    box.boxes.push_back({lo, hi, "solid"});
    mesh.meshes.push_back(readMeshObstacle(stl, 0.001, {}, "solid"));
    return {box, mesh};
}

std::set<std::tuple<long, long, long>> occupiedCells(const octomap::OcTree& tree) {
    std::set<std::tuple<long, long, long>> out;
    const double res = tree.getResolution();
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
        if (!tree.isNodeOccupied(*it)) continue;
        const int n = static_cast<int>(std::lround(it.getSize() / res));
        const double half = 0.5 * it.getSize();
        const long i0 = std::lround((it.getX() - half) / res), j0 = std::lround((it.getY() - half) / res),
                   k0 = std::lround((it.getZ() - half) / res);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) out.insert({i0 + i, j0 + j, k0 + k});
    }
    return out;
}
}  // namespace

TEST(Meshes, StlAndObjAreReadScaledAndOffset) {
    const fs::path dir = test::freshTempDir("mesh-read");
    const fs::path stl = writeText(dir / "cube.stl", boxStl({100, 200, 0}, {300, 500, 400}));
    const MeshObstacle m = readMeshObstacle(stl, 0.001, {1, 0, 0.5}, "cube");
    EXPECT_EQ(m.triangles.size(), 12u);
    EXPECT_NEAR(m.min.x, 1.1, 1e-12);
    EXPECT_NEAR(m.min.y, 0.2, 1e-12);
    EXPECT_NEAR(m.min.z, 0.5, 1e-12);
    EXPECT_NEAR(m.max.x, 1.3, 1e-12);
    EXPECT_NEAR(m.max.y, 0.5, 1e-12);
    EXPECT_NEAR(m.max.z, 0.9, 1e-12);
    // The same cube as OBJ: eight vertices, six quads (triangulated on reading).
    const fs::path obj = writeText(dir / "cube.obj",
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                   "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 4 1 5 8\n");
    const MeshObstacle o = readMeshObstacle(obj, 0.5, {}, "cube");
    EXPECT_EQ(o.triangles.size(), 12u);
    EXPECT_NEAR(o.max.x, 0.5, 1e-12);
    EXPECT_NEAR(o.max.z, 0.5, 1e-12);
    // The digest follows the geometry.
    EXPECT_NE(meshFingerprint(m), meshFingerprint(readMeshObstacle(stl, 0.001, {1, 0, 0.6}, "cube")));
    EXPECT_EQ(meshFingerprint(m), meshFingerprint(readMeshObstacle(stl, 0.001, {1, 0, 0.5}, "other name")));
}

TEST(Meshes, BadMeshesAreRefusedNamingTheWorkcellTheFieldAndTheMesh) {
    const fs::path dir = test::freshTempDir("mesh-bad");
    writeText(dir / "garbage.stl", "this is not a mesh\n");
    writeText(dir / "garbage.obj", "this is not a mesh\n");
    writeText(dir / "empty.obj", "# nothing\nv 0 0 0\n");
    nlohmann::json doc = nlohmann::json::parse(workcellToJsonText(cell(ObstacleGeometry::Voxels)));
    for (const auto& [mesh, words] : std::vector<std::pair<nlohmann::json, std::string>>{
             {{{"type", "mesh"}, {"file", "missing.stl"}}, "no such mesh file"},
             {{{"type", "mesh"}, {"file", "garbage.stl"}}, "a binary STL of 19 bytes, shorter than its 84-byte header"},
             {{{"type", "mesh"}, {"file", "garbage.obj"}}, ""},
             {{{"type", "mesh"}, {"file", "empty.obj"}}, ""},
             {{{"type", "mesh"}, {"file", "garbage.stl"}, {"scale", -1}}, "scale"},
             {{{"type", "mesh"}}, "file"}}) {
        doc["obstacles"] = nlohmann::json::array({mesh});
        const fs::path file = writeText(dir / "w.json", doc.dump());
        try {
            readWorkcellFile(file);
            ADD_FAILURE() << mesh.dump() << " was accepted";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(file.string()), std::string::npos) << what;
            EXPECT_NE(what.find("obstacles[0]"), std::string::npos) << what;
            EXPECT_NE(what.find(words), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
}

TEST(Meshes, ACutShortOrOverDeclaredMeshIsRefusedBeforeItIsRead) {
    const fs::path dir = test::freshTempDir("mesh-cut");
    const std::string stl = boxStl({0, 0, 0}, {1, 1, 1});
    // An ASCII STL cut at 60 %: refused, not read in part.
    const fs::path cut = writeText(dir / "cut.stl", stl.substr(0, stl.size() * 6 / 10));
    EXPECT_THROW(
        try { readMeshObstacle(cut, 1.0, {}, "cut"); } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("without its closing 'endsolid'"), std::string::npos) << e.what();
            throw;
        },
        InputError);
    EXPECT_EQ(readMeshObstacle(writeText(dir / "whole.stl", stl), 1.0, {}, "whole").triangles.size(), 12u);
    // A binary STL that declares more triangles than it holds.
    std::string binary(84 + 50 * 2, '\0');
    const std::uint32_t declared = 12;
    std::memcpy(binary.data() + 80, &declared, 4);
    EXPECT_THROW(readMeshObstacle(writeText(dir / "short.stl", binary), 1.0, {}, "short"), InputError);
    // A PLY header that declares four billion vertices over a few random bytes: refused at once.
    const fs::path ply = writeText(dir / "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                                     "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                                     "end_header\n\x01\x02\x03\x04\x05\x06\x07\x08");
    const auto start = std::chrono::steady_clock::now();
    EXPECT_THROW(readMeshObstacle(ply, 1.0, {}, "huge"), InputError);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(Meshes, TriangleBoxTestSeparatesOnEveryAxisAndTouchingIsNotMeeting) {
    const Point3 lo{0, 0, 0}, hi{1, 1, 1};
    EXPECT_TRUE(triangleMeetsBox({{0.5, 0.5, -1}, {0.5, 0.5, 2}, {3, 0.5, 0.5}}, lo, hi));  // pierces it
    EXPECT_TRUE(triangleMeetsBox({{-5, -5, 0.5}, {5, -5, 0.5}, {0, 5, 0.5}}, lo, hi));     // a big slab through it
    EXPECT_FALSE(triangleMeetsBox({{-5, -5, 1}, {5, -5, 1}, {0, 5, 1}}, lo, hi));          // lies on its top face
    EXPECT_FALSE(triangleMeetsBox({{2, 0, 0}, {3, 0, 0}, {2, 1, 1}}, lo, hi));             // beside it
    // Only an edge cross product separates this one: it passes by the box's (1, 1) edge.
    EXPECT_FALSE(triangleMeetsBox({{1.6, 0.5, -1}, {0.5, 1.6, -1}, {1.05, 1.05, 3}}, lo, hi));
    EXPECT_TRUE(triangleMeetsBox({{1.4, 0.5, -1}, {0.5, 1.4, -1}, {0.95, 0.95, 3}}, lo, hi));
}

TEST(Meshes, AClosedMeshIsVoxelisedAsTheSameSolidBox) {
    // Off the 5 cm grid, a box and its mesh touch the same cells; the mesh's inside is filled. (On
    // a grid plane the mesh also takes the cells its face touches: a sheet there must not vanish.)
    const auto [box, mesh] = boxAndMesh(ObstacleGeometry::Voxels, {1.62, 1.13, 0.02}, {2.38, 1.87, 0.73}, "mesh-voxels");
    const auto boxCells = occupiedCells(*buildOccupancyMap(box));
    const auto meshCells = occupiedCells(*buildOccupancyMap(mesh));
    EXPECT_GT(boxCells.size(), 1000u);
    EXPECT_EQ(meshCells, boxCells);
}

TEST(Meshes, ExactCheckerGivesTheBoxsAnswersOnRandomTipsAndMoves) {
    for (const ToolShape::Kind kind : {ToolShape::Kind::Box, ToolShape::Kind::Cylinder}) {
        auto [box, mesh] = boxAndMesh(ObstacleGeometry::Exact, {1.6, 1.1, 0.0}, {2.4, 1.9, 0.7}, "mesh-exact");
        for (Workcell* w : {&box, &mesh}) w->tool.kind = kind, w->tool.radius = 0.06;
        const ToolCollisionChecker a(buildOccupancyMap(box), box, 0.0), b(buildOccupancyMap(mesh), mesh, 0.0);
        Rng rng(7, static_cast<std::uint64_t>(kind));
        auto tip = [&] { return Point3{rng.uniformReal(1.2, 2.8), rng.uniformReal(0.7, 2.3), rng.uniformReal(0.0, 1.0)}; };
        int blockedTips = 0, blockedMoves = 0, differentMoves = 0;
        for (int k = 0; k < 3000; ++k) {
            const Point3 p = tip();
            EXPECT_EQ(a.isFree(p), b.isFree(p)) << p.x << " " << p.y << " " << p.z;
            blockedTips += !a.isFree(p);
        }
        for (int k = 0; k < 1000; ++k) {
            Point3 p = tip(), q = tip();
            if (k % 2 == 0) q.z = p.z;  // level moves too (the exact box test is tight for them)
            const bool boxFree = a.isSegmentFree(p, q, 0.01), meshFree = b.isSegmentFree(p, q, 0.01);
            EXPECT_FALSE(meshFree && !boxFree) << "a move through the mesh passed";
            blockedMoves += !boxFree;
            // The box's slanted-move test is conservative; level moves must agree exactly.
            if (k % 2 == 0) {
                EXPECT_EQ(boxFree, meshFree);
            }
            differentMoves += boxFree != meshFree;
        }
        EXPECT_GT(blockedTips, 300);
        EXPECT_GT(blockedMoves, 300);
        EXPECT_LT(differentMoves, 20);
    }
}

TEST(Meshes, TasksUnderAMeshAreRefusedNamingIt) {
    const fs::path dir = test::freshTempDir("mesh-descent");
    const fs::path stl = writeText(dir / "shelf.stl", boxStl({0.7, 1.2, 0.4}, {1.3, 1.8, 0.45}));
    for (const ToolShape::Kind kind : {ToolShape::Kind::Box, ToolShape::Kind::Cylinder}) {
        Workcell w = cell(ObstacleGeometry::Voxels);
        w.tool.kind = kind;
        w.tool.radius = 0.05;
        w.meshes.push_back(readMeshObstacle(stl, 1.0, {}, "shelf"));
        try {
            w.validate();
            ADD_FAILURE() << "a task under the shelf was accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("mesh 'shelf' blocks task 1"), std::string::npos) << e.what();
        }
        // Beside it by 1 mm more than the tool's half width: free.
        w.meshes = {readMeshObstacle(stl, 1.0, {0.351, 0, 0}, "shelf")};  // its near edge at x = 1.051
        EXPECT_NO_THROW(w.validate());
    }
}

TEST(Meshes, PathCostsAroundAMeshMatchTheOracleAroundTheSameBox) {
    // A wall across the table between tasks 1 and 2: every path between them goes round it.
    const auto [box, mesh] = boxAndMesh(ObstacleGeometry::Exact, {1.9, 0.6, 0.0}, {2.1, 2.6, 1.2}, "mesh-costs");
    const PathCostMatrix oracle = OracleCostBuilder().build(box, {});
    EXPECT_THROW(OracleCostBuilder().build(mesh, {}), InputError);
    CostMapOptions options;
    options.seed = 3;
    const PathCostMatrix rrt = RrtStarCostBuilder().build(mesh, options);
    const int n = static_cast<int>(mesh.tasks.size()) + 1;
    const Instance straight = mesh.euclideanInstance();
    EXPECT_GT(oracle.cost(1, 2), straight.cost(1, 2) + 0.5);  // the detour is real
    const ToolCollisionChecker checker(buildOccupancyMap(mesh), mesh, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            EXPECT_GE(rrt.cost(i, j), oracle.cost(i, j) - 1e-6) << i << "-" << j << ": shorter than the geodesic";
            EXPECT_LE(rrt.cost(i, j), oracle.cost(i, j) * 1.01) << i << "-" << j;
            EXPECT_TRUE(checker.isPathFree(rrt.path(i, j), 0.005)) << i << "-" << j;
        }
}

TEST(Meshes, AWorkcellWithAMeshIsWrittenReadAndKeyedByItsGeometry) {
    const fs::path dir = test::freshTempDir("mesh-roundtrip");
    fs::create_directories(dir / "parts");
    const fs::path stl = writeText(dir / "parts" / "block.stl", boxStl({1.6, 1.1, 0}, {2.4, 1.9, 0.7}));
    Workcell w = cell(ObstacleGeometry::Voxels);
    w.meshes.push_back(readMeshObstacle(stl, 1.0, {}, "block"));
    writeWorkcellFile(dir / "w.json", w);
    EXPECT_NE(readTextFile(dir / "w.json").find("\"parts/block.stl\""), std::string::npos);  // relative to the file
    const Workcell back = readWorkcellFile(dir / "w.json");
    ASSERT_EQ(back.meshes.size(), 1u);
    EXPECT_EQ(back.meshes[0].label, "block");
    EXPECT_EQ(meshFingerprint(back.meshes[0]), meshFingerprint(w.meshes[0]));
    // Another solid in the same file: another key.
    const std::string key = workcellToJsonText(back);
    writeText(stl, boxStl({1.6, 1.1, 0}, {2.4, 1.9, 0.8}));
    EXPECT_NE(workcellToJsonText(readWorkcellFile(dir / "w.json")), key);
}
