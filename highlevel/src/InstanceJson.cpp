#include "gantryplan/highlevel/InstanceJson.h"

#include <stdexcept>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/highlevel/BenchmarkReaders.h"

namespace gantryplan {

namespace {
nlohmann::json pointJson(const Point3& p, int dimensions) {
    nlohmann::json j = {{"x", p.x}, {"y", p.y}};
    if (dimensions == 3) j["z"] = p.z;
    return j;
}

Point3 readPoint(const JsonView& v) {
    Point3 p;
    p.x = v.number("x");
    p.y = v.number("y");
    p.z = v.optionalNumber("z").value_or(0.0);
    return p;
}
}  // namespace

nlohmann::json instanceToJson(const Instance& instance) {
    nlohmann::json doc;
    doc["schema"] = kInstanceSchema;
    doc["version"] = kInstanceSchemaVersion;
    doc["name"] = instance.name();
    doc["capacity_nails"] = instance.capacity();
    doc["dimensions"] = instance.dimensions();
    if (instance.hasCoordinates()) doc["depot"] = pointJson(instance.coordinates()[0], instance.dimensions());
    nlohmann::json tasks = nlohmann::json::array();
    for (int i = 1; i <= instance.numTasks(); ++i) {
        nlohmann::json t = {{"id", i}, {"demand_nails", instance.demand(i)}};
        if (instance.hasCoordinates()) t.update(pointJson(instance.coordinates()[i], instance.dimensions()));
        tasks.push_back(t);
    }
    doc["tasks"] = tasks;
    if (instance.isEuclideanFromCoordinates()) {
        doc["cost"] = {{"type", instance.rounding() == DistanceRounding::Nearest ? "euclidean-rounded" : "euclidean"}};
    } else {
        doc["cost"] = {{"type", "matrix"}, {"source", instance.costSource()}, {"matrix_m", instance.matrixRows()}};
    }
    if (instance.hasStart()) {
        const StartState& start = instance.start();
        doc["start"] = {{"magazine_nails", start.magazineNails}, {"cost_m", start.costToNodeMetres}};
        if (start.position) doc["start"]["position"] = pointJson(*start.position, instance.dimensions());
    }
    if (!instance.metadata().empty()) doc["metadata"] = instance.metadata();
    return doc;
}

Instance instanceFromJson(const nlohmann::json& document, const std::string& file) {
    const JsonView root(document, file);
    root.requireSchema(kInstanceSchema, kInstanceSchemaVersion);
    const std::string name = root.has("name") ? root.string("name") : std::filesystem::path(file).stem().string();
    const long long capacity = root.integer("capacity_nails");
    if (capacity <= 0 || capacity > InstanceBounds::maxCapacityNails)
        root.at("capacity_nails").fail("must be 1.." + std::to_string(InstanceBounds::maxCapacityNails) + " nails");
    // Checked as read (a long long): 4294967298 must not wrap to 2 through an int.
    const long long dimensions = root.has("dimensions") ? root.integer("dimensions") : 2;
    if (dimensions != 2 && dimensions != 3) root.at("dimensions").fail("must be 2 or 3");

    const JsonView tasks = root.at("tasks");
    const size_t n = tasks.size();
    if (n == 0) tasks.fail("must list at least one task");
    if (n > static_cast<size_t>(InstanceBounds::maxTasks))
        tasks.fail("lists " + std::to_string(n) + " tasks, at most " + std::to_string(InstanceBounds::maxTasks) + " are supported");
    std::vector<int> demands(n);
    std::vector<Point3> nodes;
    const bool withCoordinates = root.has("depot");
    if (withCoordinates) nodes.push_back(readPoint(root.at("depot")));
    for (size_t i = 0; i < n; ++i) {
        const JsonView t = tasks.at(i);
        if (t.has("id") && t.integer("id") != static_cast<long long>(i + 1))
            t.at("id").fail("must be " + std::to_string(i + 1) + " (tasks are listed in id order 1..n)");
        const long long d = t.integer("demand_nails");
        if (d < 0 || d > InstanceBounds::maxDemandNails)
            t.at("demand_nails").fail("must be 0.." + std::to_string(InstanceBounds::maxDemandNails) + " nails");
        demands[i] = static_cast<int>(d);
        if (withCoordinates) nodes.push_back(readPoint(t));
    }

    const JsonView cost = root.at("cost");
    const std::string type = cost.string("type");
    std::map<std::string, std::string> metadata;
    if (root.has("metadata")) {
        const JsonView meta = root.at("metadata");
        if (!meta.raw().is_object()) meta.fail("must be an object");
        for (const auto& [key, value] : meta.raw().items())
            metadata[key] = value.is_string() ? value.get<std::string>() : value.dump();
    }
    // A continued plan's start state (StartState.h), checked against the instance once it is built.
    std::optional<StartState> start;
    if (root.has("start")) {
        const JsonView s = root.at("start");
        start.emplace();
        const long long magazine = s.integer("magazine_nails");
        if (magazine < 0 || magazine > capacity) s.at("magazine_nails").fail("must be 0.." + std::to_string(capacity) + " nails");
        start->magazineNails = static_cast<int>(magazine);
        const JsonView costs = s.at("cost_m");
        if (costs.size() != n + 1) costs.fail("must list " + std::to_string(n + 1) + " costs (storage and every task)");
        for (size_t j = 0; j < costs.size(); ++j) {
            const double c = costs.at(j).number();
            if (c < 0) costs.at(j).fail("must not be negative");
            start->costToNodeMetres.push_back(c);
        }
        if (s.has("position")) start->position = readPoint(s.at("position"));
    }
    auto withStart = [&](Instance instance) { return start ? instance.withStart(*start) : instance; };
    try {
        if (type == "euclidean" || type == "euclidean-rounded") {
            if (!withCoordinates) cost.at("type").fail("'" + type + "' needs depot and task coordinates");
            return withStart(Instance::fromCoordinates(name, nodes, demands, static_cast<int>(capacity), static_cast<int>(dimensions),
                                                       type == "euclidean" ? DistanceRounding::None : DistanceRounding::Nearest)
                                 .withMetadata(metadata));
        }
        if (type == "matrix") {
            const JsonView rowsView = cost.at("matrix_m");
            std::vector<std::vector<double>> rows(rowsView.size());
            for (size_t i = 0; i < rows.size(); ++i) {
                const JsonView row = rowsView.at(i);
                rows[i].resize(row.size());
                for (size_t j = 0; j < rows[i].size(); ++j) rows[i][j] = row.at(j).number();
            }
            const std::string source = cost.optionalString("source").value_or("matrix");
            return withStart(Instance::fromMatrix(name, std::move(rows), demands, static_cast<int>(capacity), nodes, static_cast<int>(dimensions),
                                                  source)
                                 .withMetadata(metadata));
        }
    } catch (const InputError& e) {
        throw InputError(file + ": " + e.what());
    }
    cost.at("type").fail("is '" + type + "', expected 'euclidean', 'euclidean-rounded' or 'matrix'");
}

void writeInstanceFile(const std::filesystem::path& path, const Instance& instance) {
    writeFileAtomically(path, instanceToJson(instance).dump(1) + "\n");
}

Instance readInstanceFile(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".sd") return readDimacsSdvrp(path);
    if (ext == ".vrp") return readTsplibCvrp(path);
    const std::string text = readTextFile(path);
    return instanceFromJson(parseJsonText(text, path.string()), path.string());
}

}  // namespace gantryplan
