#include "TestHelpers.h"

#include <atomic>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace gantryplan::test {

std::filesystem::path testDataDir() { return std::filesystem::path(GANTRYPLAN_TEST_DATA_DIR); }

std::filesystem::path freshTempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    const auto dir = std::filesystem::temp_directory_path() /
                     ("gantryplan-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::map<std::string, std::vector<std::string>> readCsvByFirstColumn(const std::filesystem::path& file) {
    std::ifstream csv(file);
    std::string line;
    std::getline(csv, line);
    std::map<std::string, std::vector<std::string>> rows;
    while (std::getline(csv, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        if (!cells.empty()) rows[cells[0]] = cells;
    }
    return rows;
}

Instance randomInstance(Rng& rng, int n, int capacity, int maxDemand, double scale) {
    std::vector<Point3> nodes;
    for (int i = 0; i <= n; ++i) nodes.push_back({rng.uniformReal(0, scale), rng.uniformReal(0, scale), 0});
    std::vector<int> demands;
    for (int i = 0; i < n; ++i) demands.push_back(rng.uniformInt(1, maxDemand));
    return Instance::fromCoordinates("random", nodes, demands, capacity);
}

Instance withRandomStart(Rng& rng, const Instance& instance, double scale) {
    const Point3 at{rng.uniformReal(0, scale), rng.uniformReal(0, scale), 0};
    return withStartAt(instance, at, rng.uniformInt(0, instance.capacity()));
}

Instance withStartAt(const Instance& instance, const Point3& at, int magazineNails) {
    StartState start;
    start.magazineNails = magazineNails;
    for (const Point3& p : instance.coordinates()) start.costToNodeMetres.push_back(euclideanDistance(at, p, 2));
    start.position = at;
    return instance.withStart(start);
}

}  // namespace gantryplan::test
