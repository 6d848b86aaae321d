#pragma once
// Triangle-mesh obstacles: reading them (assimp) and the geometric tests the map builder, the
// workcell's own checks, the collision checker's samples and the pictures share. Metres.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "gantryplan/environments/Workcell.h"

namespace gantryplan {

// Every triangle of every mesh in `file`, triangulated, scaled, then offset: the mesh of a
// workcell's "mesh" obstacle with its bounding box set. InputError naming `file` when it is
// missing, unreadable, holds no triangle, a vertex that is not finite or more triangles than
// WorkcellBounds allows.
MeshObstacle readMeshObstacle(const std::filesystem::path& file, double scale, const Point3& offset, std::string label);

// The box as a closed mesh of 12 outward-facing triangles (checks of the mesh code against the
// box code on the same solid).
MeshObstacle meshOfBox(const BoxObstacle& box);

// Does the triangle meet the axis-aligned box [lo, hi] in more than a touch? Separating axes
// (the box's three, the triangle's normal, the nine edge cross products); the box is shrunk by
// 1e-9 m so that touching is not meeting, as for the other obstacles. Pass a box grown by a hair
// for the conservative voxel rule (a touched cell is occupied).
bool triangleMeetsBox(const Triangle& t, const Point3& lo, const Point3& hi);

// Does the tool's body, its tip at (x, y) anywhere from zLow up to zHigh minus its height (the
// column [zLow, zHigh] of its footprint), meet a triangle more than a touch? Exact for both tool
// shapes: the footprint against each triangle's part within the column (sweptToolMeetsPolygon).
bool meshMeetsToolColumn(const MeshObstacle& mesh, const ToolShape& tool, double x, double y, double zLow, double zHigh);

// Heights where the vertical line through (x, y) crosses the mesh's triangles, sorted; an even
// count with the mesh closed means the line is inside between consecutive pairs.
std::vector<double> verticalCrossings(const MeshObstacle& mesh, double x, double y);

// Is `p` inside the closed mesh (an odd count of crossings above it on its vertical line, out
// of an even count)? False for an open surface's line.
bool insideClosedMesh(const MeshObstacle& mesh, const Point3& p);

// Plan-view convex hull (counter-clockwise) of the part of the mesh within [zLow, zHigh]: the
// triangles clipped to the slab and projected. Empty when no triangle reaches into the slab.
std::vector<std::array<double, 2>> planViewHull(const MeshObstacle& mesh, double zLow, double zHigh);

// Each triangle's part within [zLow, zHigh], projected to plan view (convex; two or one point
// when the part is an edge or a vertex): what a tool body spanning that slab can meet.
std::vector<std::vector<std::array<double, 2>>> slabPolygons(const MeshObstacle& mesh, double zLow, double zHigh);

// Does the tool's footprint (box or disc), its centre moving straight from a to b in plan view,
// meet the convex plan-view polygon more than a touch? Separating axes for the box tool's swept
// hexagon; the segment's distance to the polygon for the disc.
bool sweptToolMeetsPolygon(const ToolShape& tool, const Point3& a, const Point3& b,
                           const std::vector<std::array<double, 2>>& polygon);

// Convex hull of plan-view points, counter-clockwise (Andrew's monotone chain); fewer than three
// distinct points come back as they are.
std::vector<std::array<double, 2>> convexHull(std::vector<std::array<double, 2>> points);

// Hex digest of the triangles (FNV-1a over their coordinates): the cache key of a workcell with
// a mesh changes with the file's geometry, not with its name.
std::string meshFingerprint(const MeshObstacle& mesh);

}  // namespace gantryplan
