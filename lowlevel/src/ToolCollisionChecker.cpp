#include "gantryplan/lowlevel/ToolCollisionChecker.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/TriangleMesh.h"
#include "gantryplan/lowlevel/GrownFootprint.h"

namespace gantryplan {

namespace {
// Occupied voxel columns (on the octree's grid) that meet [z, z + tool height].
struct TravelPlane {
    double z = 0, res = 0;
    long i0 = 0, j0 = 0;  // grid index of the first column (column i spans [i res, (i + 1) res))
    long nx = 0, ny = 0;
    std::vector<char> occupied;
    bool at(long i, long j) const {
        return i >= i0 && j >= j0 && i < i0 + nx && j < j0 + ny && occupied[static_cast<size_t>((i - i0) * ny + (j - j0))];
    }
};
}  // namespace

// A mesh obstacle as FCL checks it (geometry "exact"): its triangles' bounding-volume tree.
struct MeshBody {
    std::shared_ptr<fcl::CollisionObject<double>> object;
    std::shared_ptr<const MeshObstacle> mesh;
    Point3 min, max;
};

struct MeshSlab;

// Geometry "exact": the primitives' footprints for point checks (tool grown by the margin) and
// for continuous segment checks (grown by the exact margin), and the meshes; all of them and
// those that meet the tool body at the travel plane.
struct Primitives {
    std::vector<GrownFootprint> point, segment;
    std::vector<std::shared_ptr<const MeshBody>> meshes;
    std::vector<std::shared_ptr<const MeshSlab>> slabs;  // at a travel plane: each mesh's part in the tool's band
};

// The plan-view parts of a mesh's triangles in one slab of heights, with their bounding boxes.
struct MeshSlab {
    std::vector<std::vector<std::array<double, 2>>> polygons;
    std::vector<std::array<double, 4>> bounds;  // x0, y0, x1, y1
    explicit MeshSlab(const MeshObstacle& m, double zLow, double zHigh) : polygons(slabPolygons(m, zLow, zHigh)) {
        for (const auto& poly : polygons) {
            std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
            for (const auto& v : poly) b = {std::min(b[0], v[0]), std::min(b[1], v[1]), std::max(b[2], v[0]), std::max(b[3], v[1])};
            bounds.push_back(b);
        }
    }
    // Does the tool (footprint `tool`), moving level from a to b, meet a part? Exact.
    bool meets(const ToolShape& tool, const Point3& a, const Point3& b) const {
        const double x0 = std::min(a.x, b.x) - tool.halfExtentX(), x1 = std::max(a.x, b.x) + tool.halfExtentX();
        const double y0 = std::min(a.y, b.y) - tool.halfExtentY(), y1 = std::max(a.y, b.y) + tool.halfExtentY();
        for (size_t k = 0; k < polygons.size(); ++k) {
            const auto& r = bounds[k];
            if (r[0] >= x1 || r[2] <= x0 || r[1] >= y1 || r[3] <= y0) continue;
            if (sweptToolMeetsPolygon(tool, a, b, polygons[k])) return true;
        }
        return false;
    }
};

namespace {
std::shared_ptr<const MeshBody> meshBody(const MeshObstacle& m) {
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
    std::vector<fcl::Vector3<double>> vertices;
    std::vector<fcl::Triangle> triangles;
    for (const Triangle& t : m.triangles) {
        const size_t k = vertices.size();
        for (const Point3& p : {t.a, t.b, t.c}) vertices.emplace_back(p.x, p.y, p.z);
        triangles.emplace_back(k, k + 1, k + 2);
    }
    model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
    model->addSubModel(vertices, triangles);
    model->endModel();
    auto body = std::make_shared<MeshBody>();
    body->object = std::make_shared<fcl::CollisionObject<double>>(model);
    body->mesh = std::make_shared<const MeshObstacle>(m);
    body->min = m.min;
    body->max = m.max;
    return body;
}

fcl::Transform3<double> toolPose(const Point3& tip, double height) {
    fcl::Transform3<double> pose = fcl::Transform3<double>::Identity();
    pose.translation() = fcl::Vector3<double>(tip.x, tip.y, tip.z + height / 2);
    return pose;
}

// Distance between the tool's bounding box at `tip` (half extents rx, ry) and the mesh's: a
// lower bound of the distance between the bodies.
double boundingDistance(const MeshBody& m, const Point3& tip, double rx, double ry, double height) {
    const double dx = std::max({m.min.x - (tip.x + rx), 0.0, (tip.x - rx) - m.max.x});
    const double dy = std::max({m.min.y - (tip.y + ry), 0.0, (tip.y - ry) - m.max.y});
    const double dz = std::max({m.min.z - (tip.z + height), 0.0, tip.z - m.max.z});
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}
}  // namespace

struct ToolCollisionChecker::Impl {
    std::shared_ptr<const TravelPlane> plane;
    bool exact = false;
    double exactMargin = 0;
    Primitives all;
    std::shared_ptr<const Primitives> atPlane;  // with a travel plane
    std::shared_ptr<const octomap::OcTree> map;
    std::shared_ptr<fcl::OcTree<double>> tree;  // null when the map has no occupied voxel
    std::shared_ptr<fcl::CollisionGeometry<double>> tool;
    std::shared_ptr<fcl::CollisionGeometry<double>> segmentTool;  // grown by the exact margin (meshes)
    ToolShape pointShape, segmentShape;                            // the tool grown by each margin
    std::unique_ptr<fcl::CollisionObject<double>> treeObject;
    double toolHeight;
    double margin = 0;
    double reachX = 0, reachY = 0;  // tool half extents plus the margin, the plane tests' reach
    Workcell workcell;  // bounds and tool (its meshes live in `all`)
    Point3 min, max;
    bool mapFree(const Point3& tip) const;
    bool meshesFree(const Primitives& primitives, bool atPlane, const Point3& tip) const;
    bool meshesClear(const Primitives& primitives, bool atPlane, const Point3& a, const Point3& b) const;
};

ToolCollisionChecker::ToolCollisionChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& w, double margin)
    : ToolCollisionChecker(std::move(map), w, margin, margin) {}

ToolCollisionChecker::ToolCollisionChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& w, double margin,
                                           double exactMargin)
    : impl_(std::make_unique<Impl>()) {
    if (margin < 0 || exactMargin < 0) throw InputError("collision margin must be >= 0");
    impl_->margin = margin;
    impl_->exactMargin = exactMargin;
    impl_->exact = w.geometry == ObstacleGeometry::Exact;
    if (impl_->exact) {
        impl_->all = Primitives{grownFootprints(w, margin), grownFootprints(w, exactMargin), {}, {}};
        for (const MeshObstacle& m : w.meshes) impl_->all.meshes.push_back(meshBody(m));
    }
    impl_->reachX = w.tool.halfExtentX() + margin;
    impl_->reachY = w.tool.halfExtentY() + margin;
    impl_->workcell = w;
    impl_->workcell.meshes.clear();
    impl_->map = std::move(map);
    impl_->min = w.workspaceMin;
    impl_->max = w.workspaceMax;
    impl_->toolHeight = w.tool.height;
    auto grownBy = [&](double m) {
        ToolShape t = w.tool;
        t.sizeX += 2 * m, t.sizeY += 2 * m, t.radius += m;
        return t;
    };
    auto fclShape = [](const ToolShape& t) -> std::shared_ptr<fcl::CollisionGeometry<double>> {
        if (t.kind == ToolShape::Kind::Box) return std::make_shared<fcl::Box<double>>(t.sizeX, t.sizeY, t.height);
        return std::make_shared<fcl::Cylinder<double>>(t.radius, t.height);
    };
    impl_->pointShape = grownBy(margin);
    impl_->segmentShape = grownBy(exactMargin);
    impl_->tool = fclShape(impl_->pointShape);
    impl_->segmentTool = fclShape(impl_->segmentShape);
    bool anyOccupied = false;
    for (auto it = impl_->map->begin_leafs(); it != impl_->map->end_leafs() && !anyOccupied; ++it)
        anyOccupied = impl_->map->isNodeOccupied(*it);
    if (anyOccupied) {
        // FCL copies the thresholds at construction: set them on the wrapper to the map's own.
        impl_->tree = std::make_shared<fcl::OcTree<double>>(impl_->map);
        impl_->tree->setOccupancyThres(impl_->map->getOccupancyThres());
        impl_->tree->setFreeThres(impl_->map->getOccupancyThres());
        impl_->treeObject = std::make_unique<fcl::CollisionObject<double>>(impl_->tree);
    }
}

ToolCollisionChecker::~ToolCollisionChecker() = default;

double ToolCollisionChecker::mapResolution() const { return impl_->map->getResolution(); }
double ToolCollisionChecker::margin() const { return impl_->margin; }

std::shared_ptr<const ToolCollisionChecker> ToolCollisionChecker::withTravelPlane(double z) const {
    auto out = std::make_shared<ToolCollisionChecker>(impl_->map, impl_->workcell, impl_->margin, impl_->exactMargin);
    out->impl_->all.meshes = impl_->all.meshes;  // the meshes' trees are shared, not built again
    if (impl_->exact) {
        auto atPlane = std::make_shared<Primitives>();
        const double zTop = z + impl_->toolHeight;
        for (size_t k = 0; k < impl_->all.point.size(); ++k)
            if (impl_->all.point[k].meetsToolBody(z, zTop)) {
                atPlane->point.push_back(impl_->all.point[k]);
                atPlane->segment.push_back(impl_->all.segment[k]);
            }
        for (const auto& m : impl_->all.meshes)
            if (m->max.z > z && m->min.z < zTop) {
                atPlane->meshes.push_back(m);
                // Touching the band's ends is not meeting the body.
                atPlane->slabs.push_back(std::make_shared<const MeshSlab>(*m->mesh, z + 1e-9, zTop - 1e-9));
            }
        out->impl_->atPlane = atPlane;
    }
    auto plane = std::make_shared<TravelPlane>();
    plane->z = z;
    if (!impl_->tree) {  // nothing sensed to grid (exact geometry, or an empty map)
        out->impl_->plane = plane;
        return out;
    }
    const double res = impl_->map->getResolution();
    plane->res = res;
    // Columns that a tool anywhere in the workspace can reach, with room for any margin up to 1 m.
    const double reach = std::max(impl_->workcell.tool.halfExtentX(), impl_->workcell.tool.halfExtentY()) + 1.0;
    plane->i0 = static_cast<long>(std::floor((impl_->min.x - reach) / res));
    plane->j0 = static_cast<long>(std::floor((impl_->min.y - reach) / res));
    plane->nx = static_cast<long>(std::ceil((impl_->max.x + reach) / res)) - plane->i0 + 1;
    plane->ny = static_cast<long>(std::ceil((impl_->max.y + reach) / res)) - plane->j0 + 1;
    plane->occupied.assign(static_cast<size_t>(plane->nx * plane->ny), 0);
    const double zTop = z + impl_->toolHeight;
    for (auto it = impl_->map->begin_leafs(), end = impl_->map->end_leafs(); it != end; ++it) {
        if (!impl_->map->isNodeOccupied(*it)) continue;
        const double half = 0.5 * it.getSize();
        // A voxel whose face lies on the body's end (a grid height: standoffs, travel heights) counts
        // as meeting it: OctoMap's float centres put that face a few 1e-9 m either side, and FCL,
        // which the independent re-validation uses, then sees an overlap.
        constexpr double face = 1e-6;
        if (it.getZ() + half <= z - face || it.getZ() - half >= zTop + face) continue;
        // A pruned leaf covers several voxel columns.
        const long ia = std::lround((it.getX() - half) / res), ib = std::lround((it.getX() + half) / res);
        const long ja = std::lround((it.getY() - half) / res), jb = std::lround((it.getY() + half) / res);
        for (long i = std::max(ia, plane->i0); i < std::min(ib, plane->i0 + plane->nx); ++i)
            for (long j = std::max(ja, plane->j0); j < std::min(jb, plane->j0 + plane->ny); ++j)
                plane->occupied[static_cast<size_t>((i - plane->i0) * plane->ny + (j - plane->j0))] = 1;
    }
    out->impl_->plane = plane;
    return out;
}

std::vector<Point3> ToolCollisionChecker::travelPlaneCorners(double push) const {
    std::vector<Point3> out;
    if (!impl_->plane) return out;
    if (impl_->atPlane) {
        const double z = impl_->plane->z;
        // Around a rounded corner every 11.25 degrees, at the radius where the chord between
        // neighbours stays `push` clear of the arc.
        constexpr int kSteps = 8;
        const double step = M_PI / 2 / kSteps;
        for (const GrownFootprint& f : impl_->atPlane->point)
            for (const int sx : {-1, 1})
                for (const int sy : {-1, 1}) {
                    const double cx = sx > 0 ? f.x1 : f.x0, cy = sy > 0 ? f.y1 : f.y0;
                    std::vector<Point3> candidates;
                    if (f.radius == 0) {
                        candidates.push_back(Point3{cx + sx * push, cy + sy * push, z});
                    } else {
                        const double reach = (f.radius + push) / std::cos(step / 2);
                        for (int k = 0; k <= kSteps; ++k)
                            candidates.push_back(Point3{cx + sx * reach * std::cos(k * step), cy + sy * reach * std::sin(k * step), z});
                    }
                    for (const Point3& c : candidates)
                        if (isFree(c)) out.push_back(c);
                }
        // The middle of every narrow gap between two footprints: where a shortest move between
        // two discs (or a disc and a box) passes, and where neither footprint's own corner samples
        // reach when the gap is barely wider than the tool.
        const auto& f = impl_->atPlane->point;
        const double narrow = 0.5;  // m of free width; wider gaps are found by uniform samples
        for (size_t a = 0; a < f.size(); ++a)
            for (size_t b = a + 1; b < f.size(); ++b) {
                // Closest points of the two cores, axis by axis (the middle of an overlap).
                double pa[2], pb[2];
                const double lo[2][2] = {{f[a].x0, f[a].x1}, {f[a].y0, f[a].y1}}, lob[2][2] = {{f[b].x0, f[b].x1}, {f[b].y0, f[b].y1}};
                for (int axis = 0; axis < 2; ++axis) {
                    const double from = std::max(lo[axis][0], lob[axis][0]), to = std::min(lo[axis][1], lob[axis][1]);
                    if (from <= to) pa[axis] = pb[axis] = 0.5 * (from + to);
                    else if (lo[axis][1] < lob[axis][0]) pa[axis] = lo[axis][1], pb[axis] = lob[axis][0];
                    else pa[axis] = lo[axis][0], pb[axis] = lob[axis][1];
                }
                const double d = std::hypot(pb[0] - pa[0], pb[1] - pa[1]), gap = d - f[a].radius - f[b].radius;
                if (d <= 0 || gap <= 2 * push || gap > narrow) continue;
                const double t = (f[a].radius + 0.5 * gap) / d;
                const Point3 c{pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]), z};
                if (isFree(c)) out.push_back(c);
            }
    }
    if (impl_->atPlane) {
        // Each mesh's part in the tool's band: the corners of its plan-view hull grown by the tool
        // (exact for a convex mesh and the box tool; a cylinder tool gets points round each corner).
        const double z = impl_->plane->z, ex = impl_->reachX, ey = impl_->reachY;
        const bool box = impl_->workcell.tool.kind == ToolShape::Kind::Box;
        auto outwardNormal = [](const std::array<double, 2>& from, const std::array<double, 2>& to) {
            const double dx = to[0] - from[0], dy = to[1] - from[1], len = std::hypot(dx, dy);
            return std::array<double, 2>{dy / len, -dx / len};
        };
        for (const auto& m : impl_->atPlane->meshes) {
            const std::vector<std::array<double, 2>> hull = planViewHull(*m->mesh, z, z + impl_->toolHeight);
            std::vector<std::array<double, 2>> grown;
            for (const auto& v : hull)
                for (const int sx : {-1, 1})
                    for (const int sy : {-1, 1}) grown.push_back({v[0] + sx * ex, v[1] + sy * ey});
            // Box tool: the grown hull's corners, pushed out along both edge normals. Cylinder tool:
            // the arc round each of the mesh hull's corners, every 11.25 degrees (as for discs).
            const std::vector<std::array<double, 2>> corners = box ? convexHull(grown) : hull;
            if (corners.size() < 3) continue;
            for (size_t k = 0; k < corners.size(); ++k) {
                const auto& v = corners[k];
                const auto n1 = outwardNormal(corners[(k + corners.size() - 1) % corners.size()], v);
                const auto n2 = outwardNormal(v, corners[(k + 1) % corners.size()]);
                std::vector<Point3> candidates;
                if (box) {
                    // The offset polygon's vertex: push along both normals (capped at sharp corners).
                    const double scale = 1.0 / std::max(0.25, 1 + n1[0] * n2[0] + n1[1] * n2[1]);
                    candidates.push_back({v[0] + push * (n1[0] + n2[0]) * scale, v[1] + push * (n1[1] + n2[1]) * scale, z});
                } else {
                    const double from = std::atan2(n1[1], n1[0]);
                    double sweep = std::atan2(n2[1], n2[0]) - from;
                    while (sweep < 0) sweep += 2 * M_PI;
                    const double step = M_PI / 16, reach = (ex + push) / std::cos(step / 2);
                    for (double a = 0; a <= sweep + 1e-12; a += step)
                        candidates.push_back({v[0] + reach * std::cos(from + a), v[1] + reach * std::sin(from + a), z});
                }
                for (const Point3& c : candidates)
                    if (isFree(c)) out.push_back(c);
            }
        }
    }
    if (!impl_->tree) return out;
    const TravelPlane& p = *impl_->plane;
    const bool box = impl_->workcell.tool.kind == ToolShape::Kind::Box;
    const double ex = impl_->reachX, ey = impl_->reachY;
    for (long i = p.i0; i < p.i0 + p.nx; ++i)
        for (long j = p.j0; j < p.j0 + p.ny; ++j) {
            if (!p.at(i, j)) continue;
            for (const int sx : {-1, 1})
                for (const int sy : {-1, 1}) {
                    // A corner where the occupied set continues sideways is on a straight edge, not convex.
                    if (p.at(i + sx, j) || p.at(i, j + sy)) continue;
                    const double cx = (i + (sx > 0 ? 1 : 0)) * p.res, cy = (j + (sy > 0 ? 1 : 0)) * p.res;
                    std::vector<Point3> candidates{{cx + sx * (ex + push), cy + sy * (ey + push), p.z}};
                    if (!box) {
                        const double d = ex / std::sqrt(2.0) + push;
                        candidates.push_back(Point3{cx + sx * d, cy + sy * d, p.z});
                    }
                    for (const Point3& c : candidates)
                        if (isFree(c)) out.push_back(c);
                }
        }
    return out;
}

namespace {
bool insideBox(const Point3& p, const Point3& lo, const Point3& hi) {
    const double eps = 1e-9;
    return p.x >= lo.x - eps && p.y >= lo.y - eps && p.z >= lo.z - eps && p.x <= hi.x + eps && p.y <= hi.y + eps && p.z <= hi.z + eps;
}

// Does the tool body, its tip moving straight from a to b, stay clear of every footprint? Its
// swept volume lies inside the plan-view sweep of the tip times [lowest tip, highest tip + height]:
// exact for horizontal and vertical moves (one of the two is then tight), conservative otherwise,
// where halves are tried down to 0.1 mm so that a slanted move is refused only near an obstacle.
bool sweepClear(const std::vector<GrownFootprint>& footprints, const Point3& a, const Point3& b, double height, int depth = 0) {
    const double zLow = std::min(a.z, b.z), zHigh = std::max(a.z, b.z) + height;
    bool clear = true;
    for (const GrownFootprint& f : footprints)
        if (f.meetsToolBody(zLow, zHigh) && f.segmentEntersInterior(a.x, a.y, b.x, b.y)) {
            clear = false;
            break;
        }
    if (clear) return true;
    const bool level = a.z == b.z, plumb = a.x == b.x && a.y == b.y;
    if (level || plumb || depth >= 24 || std::hypot(b.x - a.x, b.y - a.y, b.z - a.z) < 1e-4) return false;
    const Point3 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.5 * (a.z + b.z)};
    return sweepClear(footprints, a, mid, height, depth + 1) && sweepClear(footprints, mid, b, height, depth + 1);
}
}  // namespace

// The tip against the occupancy map (the voxelised primitives, and/or the sensed map).
bool ToolCollisionChecker::Impl::mapFree(const Point3& tip) const {
    if (!tree) return true;
    if (plane && std::abs(tip.z - plane->z) < 1e-12) {
        // The tool (axis-aligned box, or cylinder) against the voxel squares of its columns:
        // positive-area overlap, as FCL's box/cylinder-versus-voxel test.
        const TravelPlane& p = *plane;
        const bool box = workcell.tool.kind == ToolShape::Kind::Box;
        const double ex = reachX, ey = reachY;
        const long ia = static_cast<long>(std::floor((tip.x - ex) / p.res)), ib = static_cast<long>(std::floor((tip.x + ex) / p.res));
        const long ja = static_cast<long>(std::floor((tip.y - ey) / p.res)), jb = static_cast<long>(std::floor((tip.y + ey) / p.res));
        for (long i = ia; i <= ib; ++i)
            for (long j = ja; j <= jb; ++j) {
                if (!p.at(i, j)) continue;
                const double x0 = i * p.res, x1 = x0 + p.res, y0 = j * p.res, y1 = y0 + p.res;
                if (box) {
                    if (tip.x + ex > x0 && tip.x - ex < x1 && tip.y + ey > y0 && tip.y - ey < y1) return false;
                } else {
                    const double dx = std::max({x0 - tip.x, 0.0, tip.x - x1}), dy = std::max({y0 - tip.y, 0.0, tip.y - y1});
                    if (dx * dx + dy * dy < ex * ex) return false;
                }
            }
        return true;
    }
    fcl::Transform3<double> pose = fcl::Transform3<double>::Identity();
    pose.translation() = fcl::Vector3<double>(tip.x, tip.y, tip.z + toolHeight / 2);
    fcl::CollisionObject<double> toolObject(tool, pose);
    fcl::CollisionRequest<double> request;
    fcl::CollisionResult<double> result;
    fcl::collide(&toolObject, treeObject.get(), request, result);
    return !result.isCollision();
}


// The tool body at `tip` against each mesh: exact (the parts of its triangles in the body's
// height band against the footprint), and a body clear of the surface is wholly inside a closed
// mesh or wholly outside: its tip says which.
bool ToolCollisionChecker::Impl::meshesFree(const Primitives& p, bool atPlane, const Point3& tip) const {
    for (size_t k = 0; k < p.meshes.size(); ++k) {
        const MeshBody& m = *p.meshes[k];
        if (boundingDistance(m, tip, reachX, reachY, toolHeight) > 0) continue;
        const bool meets = atPlane ? p.slabs[k]->meets(pointShape, tip, tip)
                                   : meshMeetsToolColumn(*m.mesh, pointShape, tip.x, tip.y, tip.z, tip.z + toolHeight);
        if (meets || insideClosedMesh(*m.mesh, tip)) return false;
    }
    return true;
}

// Level and vertical moves are decided exactly (the swept footprint against the triangles' parts
// in the band; the footprint's column). Slanted ones by conservative advancement: at each tip the
// FCL distance d between the tool and the mesh is free room in every direction, so the tip moves
// on by d; a distance below 1 um (or a move needing more than 100 000 steps) counts as a
// collision. The bounding boxes' distance, a lower bound, is used where it is positive.
bool ToolCollisionChecker::Impl::meshesClear(const Primitives& p, bool atPlane, const Point3& a, const Point3& b) const {
    constexpr double contact = 1e-6;
    constexpr int maxSteps = 100000;
    const double rx = segmentShape.halfExtentX(), ry = segmentShape.halfExtentY();
    const double length = std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
    const bool level = a.z == b.z, plumb = a.x == b.x && a.y == b.y;
    for (size_t k = 0; k < p.meshes.size(); ++k) {
        const MeshBody& m = *p.meshes[k];
        // The whole move's bounding box first: most meshes are nowhere near it.
        const Point3 lo{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}, hi{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
        if (m.min.x >= hi.x + rx || m.max.x <= lo.x - rx || m.min.y >= hi.y + ry || m.max.y <= lo.y - ry ||
            m.min.z >= hi.z + toolHeight || m.max.z <= lo.z)
            continue;
        // A move cannot leave or enter a closed mesh without meeting its surface: its start says where it is.
        if (insideClosedMesh(*m.mesh, a)) return false;
        if (level) {
            const bool meets = atPlane ? p.slabs[k]->meets(segmentShape, a, b)
                                       : MeshSlab(*m.mesh, a.z + 1e-9, a.z + toolHeight - 1e-9).meets(segmentShape, a, b);
            if (meets) return false;
            continue;
        }
        if (plumb) {
            if (meshMeetsToolColumn(*m.mesh, segmentShape, a.x, a.y, lo.z, hi.z + toolHeight)) return false;
            continue;
        }
        double s = 0;
        for (int steps = 0;; ++steps) {
            if (steps >= maxSteps) return false;
            const double t = length > 0 ? s / length : 0;
            const Point3 q{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
            double d = boundingDistance(m, q, rx, ry, toolHeight);
            if (d <= contact) {
                fcl::CollisionObject<double> toolObject(segmentTool, toolPose(q, toolHeight));
                fcl::DistanceRequest<double> request;
                fcl::DistanceResult<double> result;
                fcl::distance(&toolObject, m.object.get(), request, result);
                d = result.min_distance;
            }
            if (!(d > contact)) return false;
            if (s >= length) break;
            s = std::min(length, s + d);
        }
    }
    return true;
}

bool ToolCollisionChecker::decidesSegmentsExactly() const { return impl_->exact && !impl_->tree; }

bool ToolCollisionChecker::isFree(const Point3& tip) const {
    if (!insideBox(tip, impl_->min, impl_->max)) return false;
    if (impl_->exact) {
        const bool atPlane = impl_->atPlane && std::abs(tip.z - impl_->plane->z) < 1e-12;
        const std::vector<GrownFootprint>& footprints = atPlane ? impl_->atPlane->point : impl_->all.point;
        for (const GrownFootprint& f : footprints)
            if ((atPlane || f.meetsToolBody(tip.z, tip.z + impl_->toolHeight)) && f.containsStrictly(tip.x, tip.y)) return false;
        if (!impl_->meshesFree(atPlane ? *impl_->atPlane : impl_->all, atPlane, tip)) return false;
    }
    return impl_->mapFree(tip);
}

bool ToolCollisionChecker::isSegmentFree(const Point3& a, const Point3& b, double step) const {
    const double length = std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
    if (!(length / step < 1e8)) throw InputError("collision checks every " + std::to_string(step) + " m along a move of " +
                                                 std::to_string(length) + " m: the step is too fine");
    if (impl_->exact) {
        // The workspace is a box: with both ends inside, the whole move is.
        if (!insideBox(a, impl_->min, impl_->max) || !insideBox(b, impl_->min, impl_->max)) return false;
        const bool atPlane = impl_->atPlane && std::abs(a.z - impl_->plane->z) < 1e-12 && a.z == b.z;
        if (!sweepClear(atPlane ? impl_->atPlane->segment : impl_->all.segment, a, b, impl_->toolHeight)) return false;
        if (!impl_->meshesClear(atPlane ? *impl_->atPlane : impl_->all, atPlane, a, b)) return false;
        if (!impl_->tree) return true;
    }
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 0; k <= pieces; ++k) {
        const double t = static_cast<double>(k) / pieces;
        const Point3 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
        if (!(impl_->exact ? impl_->mapFree(p) : isFree(p))) return false;
    }
    return true;
}

bool ToolCollisionChecker::isPathFree(const std::vector<Point3>& path, double step) const {
    for (size_t i = 1; i < path.size(); ++i)
        if (!isSegmentFree(path[i - 1], path[i], step)) return false;
    return path.size() != 1 || isFree(path[0]);
}

}  // namespace gantryplan
