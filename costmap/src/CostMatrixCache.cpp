#include "costmap/CostMatrixCache.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "highlevel/AtomicFile.h"

namespace gantryplan {

namespace {
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ULL) {
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
    return h;
}

nlohmann::json pointsJson(const std::vector<Point3>& path) {
    nlohmann::json out = nlohmann::json::array();
    for (const Point3& p : path) out.push_back({p.x, p.y, p.z});
    return out;
}
}  // namespace

std::string costMatrixCacheKey(const CostMatrixBuilder& builder, const Workcell& w, const CostMapOptions& o) {
    std::uint64_t h = fnv1a(workcellToJsonText(w));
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
    if (std::filesystem::is_regular_file(file, ec)) {
        try {
            const auto j = nlohmann::json::parse(readTextFile(file));
            if (j.at("key") == key) {
                PathCostMatrix m;
                m.builder = j.at("builder");
                const auto& cost = j.at("cost_m");
                for (const auto& row : cost) {
                    m.cost.emplace_back();
                    for (const auto& v : row) m.cost.back().push_back(v.is_null() ? INFINITY : v.get<double>());
                }
                const size_t n = m.cost.size();
                m.paths.assign(n, std::vector<std::vector<Point3>>(n));
                for (const auto& entry : j.at("paths")) {
                    const int a = entry.at("from"), b = entry.at("to");
                    for (const auto& p : entry.at("waypoints_m")) m.paths[a][b].push_back(Point3{p[0], p[1], p[2]});
                    m.paths[b][a].assign(m.paths[a][b].rbegin(), m.paths[a][b].rend());
                }
                for (size_t i = 0; i < n; ++i) m.paths[i][i] = {w.travelPoint(static_cast<int>(i))};
                m.straightPairs = j.at("straight_pairs");
                m.detourPairs = j.at("detour_pairs");
                m.fromCache = true;
                return m;
            }
        } catch (const std::exception&) {
            // unreadable cache entry: rebuild and overwrite
        }
    }
    PathCostMatrix m = builder.build(w, o);
    nlohmann::json j;
    j["key"] = key;
    j["builder"] = m.builder;
    nlohmann::json cost = nlohmann::json::array();
    for (const auto& row : m.cost) {
        nlohmann::json r = nlohmann::json::array();
        for (double v : row) r.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
        cost.push_back(r);
    }
    j["cost_m"] = cost;
    nlohmann::json paths = nlohmann::json::array();
    for (int a = 0; a < m.nodes(); ++a)
        for (int b = a + 1; b < m.nodes(); ++b)
            paths.push_back({{"from", a}, {"to", b}, {"waypoints_m", pointsJson(m.paths[a][b])}});
    j["paths"] = paths;
    j["straight_pairs"] = m.straightPairs;
    j["detour_pairs"] = m.detourPairs;
    writeFileAtomically(file, j.dump() + "\n");
    return m;
}

}  // namespace gantryplan
