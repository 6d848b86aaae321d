#include "highlevel/BenchmarkReaders.h"

#include <map>
#include <sstream>

#include "core/AtomicFile.h"
#include "core/Error.h"

namespace gantryplan {

namespace {
Instance buildRounded(const std::filesystem::path& path, std::vector<Point3> nodes, std::vector<int> demands,
                      long long capacity) {
    if (capacity <= 0 || capacity > 1000000000) throw InputError(path.string() + ": capacity must be positive");
    try {
        return Instance::fromCoordinates(path.stem().string(), std::move(nodes), std::move(demands),
                                         static_cast<int>(capacity), 2, DistanceRounding::Nearest);
    } catch (const InputError& e) {
        throw InputError(path.string() + ": " + e.what());
    }
}
}  // namespace

Instance readDimacsSdvrp(const std::filesystem::path& path) {
    std::istringstream in(readTextFile(path));
    const std::string file = path.string();
    long long n = 0, capacity = 0;
    if (!(in >> n >> capacity) || n <= 0 || n > 100000)
        throw InputError(file + ": first line must be 'n Q' with n > 0 customers");
    std::vector<int> demands(n);
    for (long long i = 0; i < n; ++i) {
        long long d;
        if (!(in >> d)) throw InputError(file + ": expected " + std::to_string(n) + " demands, read " + std::to_string(i));
        if (d < 0) throw InputError(file + ": demand of customer " + std::to_string(i + 1) + " is negative");
        demands[i] = static_cast<int>(d);
    }
    std::vector<Point3> nodes(n + 1);
    for (long long i = 0; i <= n; ++i)
        if (!(in >> nodes[i].x >> nodes[i].y))
            throw InputError(file + ": expected coordinates of the depot and " + std::to_string(n) +
                             " customers, read " + std::to_string(i));
    std::string extra;
    if (in >> extra) throw InputError(file + ": unexpected data after the last customer: '" + extra + "'");
    return buildRounded(path, std::move(nodes), std::move(demands), capacity);
}

Instance readTsplibCvrp(const std::filesystem::path& path) {
    std::istringstream in(readTextFile(path));
    const std::string file = path.string();
    long long dimension = -1, capacity = -1;
    std::map<long long, Point3> coords;
    std::map<long long, long long> demand;
    long long depot = 1;
    std::string line, section;
    int lineNo = 0;
    auto fail = [&](const std::string& what) { throw InputError(file + ":" + std::to_string(lineNo) + ": " + what); };
    while (std::getline(in, line)) {
        ++lineNo;
        std::istringstream ls(line);
        std::string first;
        if (!(ls >> first)) continue;
        if (first == "EOF") break;
        const auto colon = line.find(':');
        if (colon != std::string::npos) {
            std::string key = line.substr(0, colon), value = line.substr(colon + 1);
            key.erase(key.find_last_not_of(" \t\r") + 1);
            key.erase(0, key.find_first_not_of(" \t"));
            std::istringstream vs(value);
            if (key == "DIMENSION" && !(vs >> dimension)) fail("DIMENSION is not a number");
            if (key == "CAPACITY" && !(vs >> capacity)) fail("CAPACITY is not a number");
            if (key == "EDGE_WEIGHT_TYPE") {
                std::string type;
                vs >> type;
                if (type != "EUC_2D") fail("EDGE_WEIGHT_TYPE " + type + " is not supported (only EUC_2D)");
            }
            section.clear();
            continue;
        }
        if (first.find("_SECTION") != std::string::npos) {
            section = first;
            continue;
        }
        std::istringstream ds(line);
        if (section == "NODE_COORD_SECTION") {
            long long id;
            Point3 p;
            if (!(ds >> id >> p.x >> p.y)) fail("expected 'id x y'");
            coords[id] = p;
        } else if (section == "DEMAND_SECTION") {
            long long id, d;
            if (!(ds >> id >> d)) fail("expected 'id demand'");
            if (d < 0) fail("negative demand");
            demand[id] = d;
        } else if (section == "DEPOT_SECTION") {
            long long id;
            if (!(ds >> id)) fail("expected a depot id");
            if (id > 0) depot = id;
        } else {
            fail("data outside a known section: '" + first + "'");
        }
    }
    if (dimension <= 1) throw InputError(file + ": missing DIMENSION");
    if (capacity <= 0) throw InputError(file + ": missing or non-positive CAPACITY");
    if (static_cast<long long>(coords.size()) != dimension || static_cast<long long>(demand.size()) != dimension)
        throw InputError(file + ": DIMENSION is " + std::to_string(dimension) + " but the file lists " +
                         std::to_string(coords.size()) + " coordinates and " + std::to_string(demand.size()) +
                         " demands");
    if (!coords.count(depot)) throw InputError(file + ": depot node " + std::to_string(depot) + " has no coordinates");
    std::vector<Point3> nodes{coords.at(depot)};
    std::vector<int> demands;
    for (const auto& [id, p] : coords) {
        if (id == depot) continue;
        if (!demand.count(id)) throw InputError(file + ": node " + std::to_string(id) + " has no demand");
        nodes.push_back(p);
        demands.push_back(static_cast<int>(demand.at(id)));
    }
    return buildRounded(path, std::move(nodes), std::move(demands), capacity);
}

}  // namespace gantryplan
