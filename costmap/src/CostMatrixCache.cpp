#include "gantryplan/costmap/CostMatrixCache.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Fingerprint.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/costmap/TravelCheck.h"

namespace gantryplan {

namespace {
inline constexpr const char* kCacheSchema = "gantryplan.cost_cache";
inline constexpr int kCacheVersion = 1;

nlohmann::json pointsJson(const std::vector<Point3>& path) {
    nlohmann::json out = nlohmann::json::array();
    for (const Point3& p : path) out.push_back({p.x, p.y, p.z});
    return out;
}

bool insideWorkspace(const Workcell& w, const Point3& p) {
    constexpr double slack = 1e-6;
    return p.x >= w.workspaceMin.x - slack && p.x <= w.workspaceMax.x + slack && p.y >= w.workspaceMin.y - slack &&
           p.y <= w.workspaceMax.y + slack && p.z >= w.workspaceMin.z - slack && p.z <= w.workspaceMax.z + slack;
}

// The tolerance PathCostMatrix::finish holds every path's ends to.
bool samePoint(const Point3& a, const Point3& b) { return euclideanDistance(a, b) <= 1e-9 * (1.0 + std::fabs(a.x) + std::fabs(a.y)); }
}  // namespace

// The entry as a matrix: every field read through JsonView (file and field named on error) and
// the result held to the same post-conditions as a fresh build (PathCostMatrix::finish).
PathCostMatrix readCostMatrixCacheEntry(const std::filesystem::path& file, const std::string& key, const std::string& builder,
                                        const Workcell& w) {
    const nlohmann::json doc = parseJsonText(readTextFile(file), file.string());
    const JsonView j(doc, file.string());
    j.requireSchema(kCacheSchema, kCacheVersion);
    if (j.string("key") != key) j.at("key").fail("is not this entry's key");
    if (j.string("builder") != builder) j.at("builder").fail("is not '" + builder + "'");
    PathCostMatrix m(builder, w);
    const JsonView paths = j.at("paths");
    const long long n = m.nodes();
    // Every pair exactly once: a missing pair would be filled by the closure with a detour.
    if (static_cast<long long>(paths.size()) != n * (n - 1) / 2)
        paths.fail("has " + std::to_string(paths.size()) + " moves, the workcell has " + std::to_string(n * (n - 1) / 2) + " pairs");
    std::vector<char> seen(static_cast<size_t>(n * n), 0);
    for (size_t k = 0; k < paths.size(); ++k) {
        const JsonView entry = paths.at(k);
        const long long a = entry.integer("from"), b = entry.integer("to");
        if (a < 0 || b <= a || b >= n) entry.fail("names nodes outside 0.." + std::to_string(n - 1));
        if (seen[static_cast<size_t>(a * n + b)]++) entry.fail("repeats the pair " + std::to_string(a) + "-" + std::to_string(b));
        const JsonView points = entry.at("waypoints_m");
        // A damaged path is the file's fault, not a builder's: refused here by field (finish()
        // would call it an internal error, and a point far outside would make its length infinite).
        if (points.size() < 2) points.fail("must list at least 2 points");
        std::vector<Point3> path;
        for (size_t p = 0; p < points.size(); ++p) {
            const JsonView xyz = points.at(p);
            const Point3 q = xyz.point3();
            if (!insideWorkspace(w, q)) xyz.fail("is outside the workspace");
            path.push_back(q);
        }
        if (!samePoint(path.front(), w.travelPoint(static_cast<int>(a))) || !samePoint(path.back(), w.travelPoint(static_cast<int>(b))))
            points.fail("does not run from the point above node " + std::to_string(a) + " to the point above node " + std::to_string(b));
        m.setPath(static_cast<int>(a), static_cast<int>(b), std::move(path));
    }
    m.finish(w);
    m.fromCache = true;
    return m;
}

std::string costMatrixCacheKey(const CostMatrixBuilder& builder, const Workcell& w, const CostMapOptions& o) {
    // The entry format is part of the key: entries of another format are never even opened.
    std::uint64_t h = fnv1a(std::string(kCacheSchema) + " v" + std::to_string(kCacheVersion));
    h = fnv1a(workcellToJsonText(w), h);
    h = fnv1a(builder.settingsKey(o), h);
    if (w.octomapFile) h = fnv1a(readTextFile(*w.octomapFile), h);
    std::ostringstream os;
    os << builder.name() << "-" << std::hex << std::setw(16) << std::setfill('0') << h;
    return os.str();
}

PathCostMatrix buildCached(const CostMatrixBuilder& builder, const Workcell& w, const CostMapOptions& o,
                           const std::filesystem::path& cacheDir) {
    if (cacheDir.empty()) return builder.build(w, o);
    const std::string key = costMatrixCacheKey(builder, w, o);
    const auto file = cacheDir / (key + ".json");
    std::error_code ec;
    if (std::filesystem::exists(file, ec)) {
        try {
            PathCostMatrix cached = readCostMatrixCacheEntry(file, key, builder.name(), w);
            // An entry is only as good as its paths: one that runs through an obstacle (a damaged
            // or tampered file) is never used.
            if (builder.name() != "euclidean") {
                const TravelCheck travel = travelCheck(w, o);
                for (int a = 0; a < cached.nodes(); ++a)
                    for (int b = a + 1; b < cached.nodes(); ++b)
                        if (!travel.isFree(cached.path(a, b)))
                            throw InputError(file.string() + ": its path " + std::to_string(a) + "-" + std::to_string(b) + " meets an obstacle");
            }
            return cached;
        } catch (const Error& e) {
            // A damaged or foreign entry is never used: say which and rebuild it.
            if (o.warn) o.warn("cost cache: " + std::string(e.what()) + "; rebuilding " + file.string());
        }
    }
    PathCostMatrix m = builder.build(w, o);
    nlohmann::json j;
    j["schema"] = kCacheSchema;
    j["version"] = kCacheVersion;
    j["key"] = key;
    j["builder"] = m.builder();
    nlohmann::json paths = nlohmann::json::array();
    for (int a = 0; a < m.nodes(); ++a)
        for (int b = a + 1; b < m.nodes(); ++b)
            paths.push_back({{"from", a}, {"to", b}, {"waypoints_m", pointsJson(m.path(a, b))}});
    j["paths"] = paths;
    writeFileAtomically(file, j.dump() + "\n");
    return m;
}

}  // namespace gantryplan
