#include "environments/Workcell.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/JsonView.h"

namespace gantryplan {

namespace {
constexpr const char* kWorkcellSchema = "gantryplan.workcell";

nlohmann::json xyz(const Point3& p) { return nlohmann::json::array({p.x, p.y, p.z}); }
Point3 readXyz(const JsonView& v) {
    if (v.size() != 3) v.fail("must be [x, y, z]");
    return Point3{v.at(0).number(), v.at(1).number(), v.at(2).number()};
}
}  // namespace

Point3 Workcell::travelPoint(int node) const {
    const Point3& p = node == 0 ? storage : tasks.at(node - 1).position;
    return Point3{p.x, p.y, travelHeight};
}

Instance Workcell::euclideanInstance() const {
    std::vector<Point3> nodes{storage};
    std::vector<int> demands;
    for (const WorkcellTask& t : tasks) nodes.push_back(t.position), demands.push_back(t.demandNails);
    return Instance::fromCoordinates(name, nodes, demands, capacityNails, 2).withMetadata({{"workcell", name}, {"family", family}});
}

void Workcell::validate() const {
    auto require = [&](bool ok, const std::string& what) {
        if (!ok) throw InputError("workcell '" + name + "': " + what);
    };
    require(workspaceMin.x < workspaceMax.x && workspaceMin.y < workspaceMax.y && workspaceMin.z < workspaceMax.z,
            "workspace min must be below max on every axis");
    require(resolution > 0.005 && resolution <= 1.0, "resolution must be in (0.005, 1] m");
    require(tool.height > 0 && tool.halfExtentX() > 0 && tool.halfExtentY() > 0, "tool dimensions must be positive");
    require(capacityNails > 0, "capacity must be positive");
    require(!tasks.empty(), "needs at least one task");
    require(travelHeight >= workspaceMin.z && travelHeight <= workspaceMax.z, "travel height outside the workspace");
    auto inside = [&](const Point3& p) {
        return p.x >= workspaceMin.x - 1e-9 && p.x <= workspaceMax.x + 1e-9 && p.y >= workspaceMin.y - 1e-9 &&
               p.y <= workspaceMax.y + 1e-9;
    };
    require(inside(storage), "storage outside the workspace");
    for (size_t i = 0; i < tasks.size(); ++i) {
        require(inside(tasks[i].position), "task " + std::to_string(i + 1) + " outside the workspace");
        require(tasks[i].demandNails >= 0, "task " + std::to_string(i + 1) + " has negative demand");
        require(tasks[i].position.z <= travelHeight, "task " + std::to_string(i + 1) + " is above the travel height");
    }
    for (const BoxObstacle& b : boxes)
        require(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z, "box '" + b.label + "' has min >= max");
    for (const CylinderObstacle& c : cylinders)
        require(c.radius > 0 && c.zMin < c.zMax, "cylinder '" + c.label + "' needs radius > 0 and zMin < zMax");
}

std::string workcellToJsonText(const Workcell& w) {
    nlohmann::json j;
    j["schema"] = kWorkcellSchema;
    j["version"] = 1;
    j["name"] = w.name;
    j["family"] = w.family;
    j["workspace_m"] = {{"min", xyz(w.workspaceMin)}, {"max", xyz(w.workspaceMax)}};
    j["storage_m"] = xyz(w.storage);
    j["travel_height_m"] = w.travelHeight;
    if (w.tool.kind == ToolShape::Kind::Box)
        j["tool"] = {{"shape", "box"}, {"size_m", {w.tool.sizeX, w.tool.sizeY, w.tool.height}}};
    else
        j["tool"] = {{"shape", "cylinder"}, {"radius_m", w.tool.radius}, {"height_m", w.tool.height}};
    j["capacity_nails"] = w.capacityNails;
    j["resolution_m"] = w.resolution;
    nlohmann::json tasks = nlohmann::json::array();
    for (const WorkcellTask& t : w.tasks) tasks.push_back({{"position_m", xyz(t.position)}, {"demand_nails", t.demandNails}});
    j["tasks"] = tasks;
    nlohmann::json obstacles = nlohmann::json::array();
    for (const BoxObstacle& b : w.boxes)
        obstacles.push_back({{"type", "box"}, {"min_m", xyz(b.min)}, {"max_m", xyz(b.max)}, {"label", b.label}});
    for (const CylinderObstacle& c : w.cylinders)
        obstacles.push_back({{"type", "cylinder"}, {"center_m", {c.x, c.y}}, {"radius_m", c.radius}, {"z_min_m", c.zMin},
                             {"z_max_m", c.zMax}, {"label", c.label}});
    j["obstacles"] = obstacles;
    if (w.octomapFile) j["octomap"] = {{"file", w.octomapFile->string()}};
    return j.dump(1);
}

void writeWorkcellFile(const std::filesystem::path& path, const Workcell& w) {
    Workcell copy = w;
    // Store the map path relative to the workcell file so scenarios can move together.
    if (copy.octomapFile && path.has_parent_path())
        copy.octomapFile = std::filesystem::proximate(*copy.octomapFile, std::filesystem::absolute(path).parent_path());
    writeFileAtomically(path, workcellToJsonText(copy) + "\n");
}

Workcell readWorkcellFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    const nlohmann::json doc = parseJsonText(readTextFile(path), file);
    const JsonView root(doc, file);
    root.requireSchema(kWorkcellSchema, 1);
    Workcell w;
    w.name = root.has("name") ? root.string("name") : path.stem().string();
    w.family = root.optionalString("family").value_or("");
    w.workspaceMin = readXyz(root.at("workspace_m").at("min"));
    w.workspaceMax = readXyz(root.at("workspace_m").at("max"));
    w.storage = readXyz(root.at("storage_m"));
    w.travelHeight = root.number("travel_height_m");
    const JsonView tool = root.at("tool");
    const std::string shape = tool.string("shape");
    if (shape == "box") {
        const JsonView s = tool.at("size_m");
        if (s.size() != 3) s.fail("must be [x, y, height]");
        w.tool.kind = ToolShape::Kind::Box;
        w.tool.sizeX = s.at(0).number();
        w.tool.sizeY = s.at(1).number();
        w.tool.height = s.at(2).number();
    } else if (shape == "cylinder") {
        w.tool.kind = ToolShape::Kind::Cylinder;
        w.tool.radius = tool.number("radius_m");
        w.tool.height = tool.number("height_m");
    } else {
        tool.at("shape").fail("is '" + shape + "', expected 'box' or 'cylinder'");
    }
    const long long capacity = root.integer("capacity_nails");
    if (capacity <= 0 || capacity > 1000000000) root.at("capacity_nails").fail("must be a positive number of nails");
    w.capacityNails = static_cast<int>(capacity);
    w.resolution = root.has("resolution_m") ? root.number("resolution_m") : 0.05;
    const JsonView tasks = root.at("tasks");
    for (size_t i = 0; i < tasks.size(); ++i) {
        const long long d = tasks.at(i).integer("demand_nails");
        if (d < 0 || d > 1000000000) tasks.at(i).at("demand_nails").fail("must be a non-negative number of nails");
        w.tasks.push_back({readXyz(tasks.at(i).at("position_m")), static_cast<int>(d)});
    }
    if (root.has("obstacles")) {
        const JsonView obstacles = root.at("obstacles");
        for (size_t i = 0; i < obstacles.size(); ++i) {
            const JsonView o = obstacles.at(i);
            const std::string type = o.string("type");
            const std::string label = o.optionalString("label").value_or(type + " " + std::to_string(i + 1));
            if (type == "box") {
                w.boxes.push_back({readXyz(o.at("min_m")), readXyz(o.at("max_m")), label});
            } else if (type == "cylinder") {
                const JsonView c = o.at("center_m");
                if (c.size() != 2) c.fail("must be [x, y]");
                w.cylinders.push_back({c.at(0).number(), c.at(1).number(), o.number("radius_m"), o.number("z_min_m"),
                                       o.number("z_max_m"), label});
            } else {
                o.at("type").fail("is '" + type + "', expected 'box' or 'cylinder'");
            }
        }
    }
    if (root.has("octomap")) {
        std::filesystem::path map = root.at("octomap").string("file");
        if (map.is_relative()) map = std::filesystem::absolute(path).parent_path() / map;
        w.octomapFile = map.lexically_normal();
    }
    try {
        w.validate();
    } catch (const InputError& e) {
        throw InputError(file + ": " + e.what());
    }
    return w;
}

bool blocksTravel(const Workcell& w, double zMin, double zMax) {
    return zMax > w.travelHeight && zMin < w.travelHeight + w.tool.height;
}

}  // namespace gantryplan
