#include "gantryplan/environments/TriangleMesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Fingerprint.h"

namespace gantryplan {

namespace {
Point3 sub(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Point3 cross(const Point3& a, const Point3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(const Point3& a, const Point3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// What a mesh file's own header promises, checked against its size before assimp reads it
// (docs/formats.md "Bounds"): a cut-short file is refused, never read in part, and a header that
// declares billions of elements never makes assimp allocate or loop for them.
void requireCompleteMeshFile(const std::filesystem::path& file, const std::string& where) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (ec) throw InputError(where + ": cannot read the mesh's size");
    std::ifstream in(file, std::ios::binary);
    std::string head(static_cast<size_t>(std::min<std::uintmax_t>(size, 65536)), '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    const std::string extension = lower(file.extension().string());
    if (extension == ".stl") {
        const bool ascii = lower(head.substr(0, 5)) == "solid" && lower(head).find("facet") != std::string::npos;
        if (ascii) {
            std::string tail(static_cast<size_t>(std::min<std::uintmax_t>(size, 1024)), '\0');
            in.clear();
            in.seekg(-static_cast<std::streamoff>(tail.size()), std::ios::end);
            in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
            if (lower(tail).find("endsolid") == std::string::npos)
                throw InputError(where + ": an ASCII STL without its closing 'endsolid' (is the file cut short?)");
        } else {
            if (size < 84) throw InputError(where + ": a binary STL of " + std::to_string(size) + " bytes, shorter than its 84-byte header");
            std::uint32_t triangles = 0;
            std::memcpy(&triangles, head.data() + 80, 4);  // little-endian, as the format and this machine are
            const std::uintmax_t needed = 84 + std::uintmax_t{50} * triangles;
            if (size < needed)
                throw InputError(where + ": a binary STL that declares " + std::to_string(triangles) + " triangles (" + std::to_string(needed) +
                                 " bytes) in " + std::to_string(size) + " bytes (is the file cut short?)");
        }
    } else if (extension == ".ply") {
        const size_t end = head.find("end_header");
        if (head.compare(0, 3, "ply") != 0 || end == std::string::npos) throw InputError(where + ": a PLY file without its header");
        const std::uintmax_t body = size - std::min<std::uintmax_t>(size, end + 10);
        std::istringstream lines(head.substr(0, end));
        std::string line;
        double minimumBytes = 0;
        while (std::getline(lines, line)) {
            std::istringstream words(line);
            std::string keyword, name;
            double count = 0;
            if (!(words >> keyword) || keyword != "element") continue;
            if (!(words >> name >> count) || !(count >= 0)) throw InputError(where + ": a PLY element line '" + line + "' without a count");
            minimumBytes += count;  // every element takes at least a byte, in ASCII or binary
        }
        if (minimumBytes > static_cast<double>(body))
            throw InputError(where + ": a PLY header that declares " + std::to_string(static_cast<long long>(std::min(minimumBytes, 9e18))) +
                             " elements in " + std::to_string(body) + " bytes (is the file cut short?)");
    }
}
}  // namespace

MeshObstacle readMeshObstacle(const std::filesystem::path& file, double scale, const Point3& offset, std::string label) {
    const std::string where = file.string();
    if (!(scale > 0) || !std::isfinite(scale)) throw InputError(where + ": scale must be a positive number");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) throw InputError(where + ": no such mesh file");
    requireCompleteMeshFile(file, where);
    Assimp::Importer importer;
    // Points and lines are no obstacle: dropped. Node transforms are applied to the vertices.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene =
        importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType);
    if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
        throw InputError(where + ": cannot read the mesh: " + std::string(importer.GetErrorString()));
    MeshObstacle mesh;
    mesh.file = std::filesystem::absolute(file).lexically_normal();
    mesh.scale = scale;
    mesh.offset = offset;
    mesh.label = std::move(label);
    auto place = [&](const aiVector3D& v) {
        return Point3{scale * v.x + offset.x, scale * v.y + offset.y, scale * v.z + offset.z};
    };
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* part = scene->mMeshes[m];
        for (unsigned f = 0; f < part->mNumFaces; ++f) {
            const aiFace& face = part->mFaces[f];
            if (face.mNumIndices != 3) continue;
            if (mesh.triangles.size() >= WorkcellBounds::maxMeshTriangles)
                throw InputError(where + ": more than " + std::to_string(WorkcellBounds::maxMeshTriangles) + " triangles");
            mesh.triangles.push_back(
                {place(part->mVertices[face.mIndices[0]]), place(part->mVertices[face.mIndices[1]]), place(part->mVertices[face.mIndices[2]])});
        }
    }
    if (mesh.triangles.empty()) throw InputError(where + ": the file holds no triangle");
    mesh.min = mesh.max = mesh.triangles.front().a;
    for (const Triangle& t : mesh.triangles)
        for (const Point3& p : {t.a, t.b, t.c}) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw InputError(where + ": a vertex is not a finite number");
            mesh.min = {std::min(mesh.min.x, p.x), std::min(mesh.min.y, p.y), std::min(mesh.min.z, p.z)};
            mesh.max = {std::max(mesh.max.x, p.x), std::max(mesh.max.y, p.y), std::max(mesh.max.z, p.z)};
        }
    return mesh;
}

MeshObstacle meshOfBox(const BoxObstacle& box) {
    const Point3& lo = box.min;
    const Point3& hi = box.max;
    const Point3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                         {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {3, 0, 4}, {3, 4, 7}};
    MeshObstacle mesh;
    mesh.label = box.label;
    for (const auto& f : faces) mesh.triangles.push_back({c[f[0]], c[f[1]], c[f[2]]});
    mesh.min = lo;
    mesh.max = hi;
    return mesh;
}

bool triangleMeetsBox(const Triangle& t, const Point3& lo, const Point3& hi) {
    constexpr double touch = 1e-9;
    const Point3 c{0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y), 0.5 * (lo.z + hi.z)};
    const Point3 h{0.5 * (hi.x - lo.x) - touch, 0.5 * (hi.y - lo.y) - touch, 0.5 * (hi.z - lo.z) - touch};
    if (h.x <= 0 || h.y <= 0 || h.z <= 0) return false;
    const Point3 v[3] = {sub(t.a, c), sub(t.b, c), sub(t.c, c)};
    // Separated along `axis` when the triangle's interval ends where the box's begins (or earlier).
    auto separated = [&](const Point3& axis) {
        if (dot(axis, axis) < 1e-24) return false;  // a degenerate axis decides nothing
        const double p0 = dot(v[0], axis), p1 = dot(v[1], axis), p2 = dot(v[2], axis);
        const double r = h.x * std::fabs(axis.x) + h.y * std::fabs(axis.y) + h.z * std::fabs(axis.z);
        return std::min({p0, p1, p2}) >= r || std::max({p0, p1, p2}) <= -r;
    };
    const Point3 unit[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const Point3& u : unit)
        if (separated(u)) return false;
    const Point3 edges[3] = {sub(v[1], v[0]), sub(v[2], v[1]), sub(v[0], v[2])};
    if (separated(cross(edges[0], edges[1]))) return false;
    for (const Point3& e : edges)
        for (const Point3& u : unit)
            if (separated(cross(e, u))) return false;
    return true;
}

std::vector<double> verticalCrossings(const MeshObstacle& mesh, double x, double y) {
    // A line through a shared edge or vertex would count it twice or not at all: it is moved by
    // far less than any tolerance of the project, off every such coincidence in practice.
    const double px = x + 1.2345e-9, py = y + 2.3456e-9;
    std::vector<double> out;
    for (const Triangle& t : mesh.triangles) {
        const double d = (t.b.x - t.a.x) * (t.c.y - t.a.y) - (t.c.x - t.a.x) * (t.b.y - t.a.y);
        if (std::fabs(d) < 1e-18) continue;  // vertical in plan view: the line runs beside it
        const double u = ((t.b.x - px) * (t.c.y - py) - (t.c.x - px) * (t.b.y - py)) / d;
        const double v = ((t.c.x - px) * (t.a.y - py) - (t.a.x - px) * (t.c.y - py)) / d;
        const double w = 1 - u - v;
        if (u < 0 || v < 0 || w < 0) continue;
        out.push_back(u * t.a.z + v * t.b.z + w * t.c.z);
    }
    std::sort(out.begin(), out.end());
    return out;
}

bool insideClosedMesh(const MeshObstacle& mesh, const Point3& p) {
    if (p.x <= mesh.min.x || p.x >= mesh.max.x || p.y <= mesh.min.y || p.y >= mesh.max.y || p.z <= mesh.min.z || p.z >= mesh.max.z)
        return false;
    const std::vector<double> z = verticalCrossings(mesh, p.x, p.y);
    if (z.size() % 2 != 0) return false;
    const auto above = z.end() - std::upper_bound(z.begin(), z.end(), p.z);
    return above % 2 == 1;
}

namespace {
// The triangle's part within zLow <= z <= zHigh (Sutherland-Hodgman against the two planes).
std::vector<Point3> clipToSlab(const Triangle& t, double zLow, double zHigh) {
    std::vector<Point3> poly{t.a, t.b, t.c};
    for (const int side : {+1, -1}) {
        const double bound = side > 0 ? zLow : zHigh;
        auto inside = [&](const Point3& p) { return side > 0 ? p.z >= bound : p.z <= bound; };
        std::vector<Point3> out;
        for (size_t k = 0; k < poly.size(); ++k) {
            const Point3& p = poly[k];
            const Point3& q = poly[(k + 1) % poly.size()];
            if (inside(p)) out.push_back(p);
            if (inside(p) != inside(q)) {
                const double s = (bound - p.z) / (q.z - p.z);
                out.push_back({p.x + s * (q.x - p.x), p.y + s * (q.y - p.y), bound});
            }
        }
        poly = std::move(out);
        if (poly.empty()) break;
    }
    return poly;
}
}  // namespace

std::vector<std::vector<std::array<double, 2>>> slabPolygons(const MeshObstacle& mesh, double zLow, double zHigh) {
    std::vector<std::vector<std::array<double, 2>>> out;
    if (mesh.max.z <= zLow || mesh.min.z >= zHigh) return out;
    for (const Triangle& t : mesh.triangles) {
        const std::vector<Point3> part = clipToSlab(t, zLow, zHigh);
        if (part.empty()) continue;
        std::vector<std::array<double, 2>> poly;
        for (const Point3& p : part) poly.push_back({p.x, p.y});
        out.push_back(std::move(poly));
    }
    return out;
}

namespace {
using Point2 = std::array<double, 2>;
double cross2(const Point2& o, const Point2& a, const Point2& b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }

// Do the convex point sets overlap more than a touch? Separating axes: every edge normal of both.
bool convexSetsOverlap(const std::vector<Point2>& p, const std::vector<Point2>& q) {
    constexpr double touch = 1e-9;
    auto separatedAlongEdgesOf = [&](const std::vector<Point2>& edges) {
        for (size_t k = 0; k < edges.size(); ++k) {
            const Point2& a = edges[k];
            const Point2& b = edges[(k + 1) % edges.size()];
            const double nx = b[1] - a[1], ny = a[0] - b[0], len = std::hypot(nx, ny);
            if (len < 1e-15) continue;
            double pMin = 1e300, pMax = -1e300, qMin = 1e300, qMax = -1e300;
            for (const Point2& v : p) pMin = std::min(pMin, (v[0] * nx + v[1] * ny) / len), pMax = std::max(pMax, (v[0] * nx + v[1] * ny) / len);
            for (const Point2& v : q) qMin = std::min(qMin, (v[0] * nx + v[1] * ny) / len), qMax = std::max(qMax, (v[0] * nx + v[1] * ny) / len);
            if (pMax <= qMin + touch || qMax <= pMin + touch) return true;
        }
        return false;
    };
    return !separatedAlongEdgesOf(p) && !separatedAlongEdgesOf(q);
}

double segmentDistance(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
    auto pointToSegment = [](const Point2& p, const Point2& s, const Point2& t) {
        const double dx = t[0] - s[0], dy = t[1] - s[1], len2 = dx * dx + dy * dy;
        const double u = len2 > 0 ? std::clamp(((p[0] - s[0]) * dx + (p[1] - s[1]) * dy) / len2, 0.0, 1.0) : 0.0;
        return std::hypot(p[0] - s[0] - u * dx, p[1] - s[1] - u * dy);
    };
    const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
    return std::min({pointToSegment(a, c, d), pointToSegment(b, c, d), pointToSegment(c, a, b), pointToSegment(d, a, b)});
}
}  // namespace

bool sweptToolMeetsPolygon(const ToolShape& tool, const Point3& a, const Point3& b, const std::vector<std::array<double, 2>>& polygon) {
    if (polygon.empty()) return false;
    if (tool.kind == ToolShape::Kind::Box) {
        const double hx = tool.halfExtentX(), hy = tool.halfExtentY();
        std::vector<Point2> corners;
        for (const Point3& c : {a, b})
            for (const int sx : {-1, 1})
                for (const int sy : {-1, 1}) corners.push_back({c.x + sx * hx, c.y + sy * hy});
        return convexSetsOverlap(convexHull(corners), convexHull(polygon));
    }
    // The disc swept along a-b meets the polygon when the segment comes within the radius of it.
    const Point2 pa{a.x, a.y}, pb{b.x, b.y};
    const std::vector<Point2> hull = convexHull(polygon);
    if (hull.size() >= 3) {
        bool inside = true;
        for (size_t k = 0; k < hull.size() && inside; ++k) inside = cross2(hull[k], hull[(k + 1) % hull.size()], pa) > 0;
        if (inside) return true;
    }
    double nearest = 1e300;
    for (size_t k = 0; k < hull.size(); ++k) nearest = std::min(nearest, segmentDistance(pa, pb, hull[k], hull[(k + 1) % hull.size()]));
    return nearest < tool.radius - 1e-9;
}

bool meshMeetsToolColumn(const MeshObstacle& mesh, const ToolShape& tool, double x, double y, double zLow, double zHigh) {
    const double hx = tool.halfExtentX(), hy = tool.halfExtentY();
    if (mesh.max.x <= x - hx || mesh.min.x >= x + hx || mesh.max.y <= y - hy || mesh.min.y >= y + hy) return false;
    // The column is a vertical prism: it meets a triangle exactly where its footprint meets the
    // triangle's part within its heights (touching its ends is not meeting it).
    const Point3 at{x, y, zLow};
    for (const auto& part : slabPolygons(mesh, zLow + 1e-9, zHigh - 1e-9))
        if (sweptToolMeetsPolygon(tool, at, at, part)) return true;
    return false;
}

std::vector<std::array<double, 2>> convexHull(std::vector<std::array<double, 2>> points) {
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    // Andrew's monotone chain.
    auto turn = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    std::vector<std::array<double, 2>> hull(2 * points.size());
    size_t k = 0;
    for (size_t i = 0; i < points.size(); ++i) {
        while (k >= 2 && turn(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
        while (k >= lower && turn(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

std::vector<std::array<double, 2>> planViewHull(const MeshObstacle& mesh, double zLow, double zHigh) {
    std::vector<std::array<double, 2>> points;
    for (const Triangle& t : mesh.triangles)
        for (const Point3& p : clipToSlab(t, zLow, zHigh)) points.push_back({p.x, p.y});
    return convexHull(std::move(points));
}

std::string meshFingerprint(const MeshObstacle& mesh) {
    std::uint64_t h = kFingerprintSeed;
    auto mix = [&](double v) {
        std::string bytes(sizeof v, '\0');
        std::memcpy(bytes.data(), &v, sizeof v);
        h = fnv1a(bytes, h);
    };
    for (const Triangle& t : mesh.triangles)
        for (const Point3& p : {t.a, t.b, t.c}) mix(p.x), mix(p.y), mix(p.z);
    return fingerprintHex(h);
}

}  // namespace gantryplan
