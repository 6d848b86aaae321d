#include "gantryplan/environments/Workcell.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/environments/TriangleMesh.h"
#include "gantryplan/environments/WorkcellMap.h"

namespace gantryplan {

namespace {
constexpr const char* kWorkcellSchema = "gantryplan.workcell";

}  // namespace

ToolShape toolShapeFromJson(const JsonView& tool) {
    ToolShape t;
    const std::string shape = tool.string("shape");
    if (shape == "box") {
        const JsonView s = tool.at("size_m");
        if (s.size() != 3) s.fail("must be [x, y, height]");
        t.kind = ToolShape::Kind::Box;
        t.sizeX = s.at(0).number();
        t.sizeY = s.at(1).number();
        t.height = s.at(2).number();
    } else if (shape == "cylinder") {
        t.kind = ToolShape::Kind::Cylinder;
        t.radius = tool.number("radius_m");
        t.height = tool.number("height_m");
    } else {
        tool.at("shape").fail("is '" + shape + "', expected 'box' or 'cylinder'");
    }
    return t;
}

nlohmann::json toolShapeToJson(const ToolShape& tool) {
    if (tool.kind == ToolShape::Kind::Box) return {{"shape", "box"}, {"size_m", {tool.sizeX, tool.sizeY, tool.height}}};
    return {{"shape", "cylinder"}, {"radius_m", tool.radius}, {"height_m", tool.height}};
}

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

std::optional<ObstacleGeometry> obstacleGeometryNamed(const std::string& name) {
    if (name == "exact") return ObstacleGeometry::Exact;
    if (name == "voxels") return ObstacleGeometry::Voxels;
    return std::nullopt;
}

std::string toString(ObstacleGeometry geometry) { return geometry == ObstacleGeometry::Exact ? "exact" : "voxels"; }

std::string Workcell::describe() const { return file.empty() ? "workcell '" + name + "'" : file.string(); }

namespace {
std::string pointText(const Point3& p) {
    std::ostringstream os;
    os << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return os.str();
}

// Does the tool's footprint centred at (x, y) meet the plan-view rectangle [lo, hi] (strictly:
// touching is not meeting)?
bool footprintMeetsRectangle(const ToolShape& tool, double x, double y, const Point3& lo, const Point3& hi) {
    constexpr double touch = 1e-9;
    if (tool.kind == ToolShape::Kind::Box)
        return lo.x < x + tool.sizeX / 2 - touch && hi.x > x - tool.sizeX / 2 + touch && lo.y < y + tool.sizeY / 2 - touch &&
               hi.y > y - tool.sizeY / 2 + touch;
    const double dx = std::max({lo.x - x, 0.0, x - hi.x}), dy = std::max({lo.y - y, 0.0, y - hi.y});
    return dx * dx + dy * dy < (tool.radius - touch) * (tool.radius - touch);
}

bool footprintMeetsDisc(const ToolShape& tool, double x, double y, const CylinderObstacle& c) {
    constexpr double touch = 1e-9;
    if (tool.kind == ToolShape::Kind::Box) {
        const Point3 lo{x - tool.sizeX / 2, y - tool.sizeY / 2, 0}, hi{x + tool.sizeX / 2, y + tool.sizeY / 2, 0};
        const double dx = std::max({lo.x - c.x, 0.0, c.x - hi.x}), dy = std::max({lo.y - c.y, 0.0, c.y - hi.y});
        return dx * dx + dy * dy < (c.radius - touch) * (c.radius - touch);
    }
    return std::hypot(c.x - x, c.y - y) < tool.radius + c.radius - touch;
}
}  // namespace

void Workcell::validate() const {
    validateValues();
    requireFreeDescents();
}

void Workcell::validateValues() const {
    using B = WorkcellBounds;
    auto require = [&](bool ok, const std::string& what) {
        if (!ok) throw InputError(describe() + ": " + what);
    };
    auto bounded = [](const Point3& p) {
        return std::fabs(p.x) <= B::maxCoordinateMetres && std::fabs(p.y) <= B::maxCoordinateMetres &&
               std::fabs(p.z) <= B::maxCoordinateMetres;
    };
    const std::string coordinateBound = "within +-" + std::to_string(static_cast<long>(B::maxCoordinateMetres)) + " m";
    require(bounded(workspaceMin) && bounded(workspaceMax), "workspace_m corners must be " + coordinateBound);
    require(workspaceMin.x < workspaceMax.x && workspaceMin.y < workspaceMax.y && workspaceMin.z < workspaceMax.z,
            "workspace_m: min must be below max on every axis");
    const Point3 extent{workspaceMax.x - workspaceMin.x, workspaceMax.y - workspaceMin.y, workspaceMax.z - workspaceMin.z};
    require(std::max({extent.x, extent.y, extent.z}) <= B::maxExtentMetres,
            "workspace_m is " + pointText(extent) + " m, at most " + std::to_string(static_cast<int>(B::maxExtentMetres)) +
                " m per axis is supported");
    require(resolution > B::minResolutionMetres && resolution <= B::maxResolutionMetres, "resolution_m must be in (0.005, 1] m");
    const double toolDims[] = {tool.height, tool.halfExtentX(), tool.halfExtentY()};
    for (double d : toolDims)
        require(d > 0 && d <= B::maxToolMetres, "tool dimensions must be positive and at most 10 m");
    require(capacityNails > 0 && capacityNails <= InstanceBounds::maxCapacityNails, "capacity_nails must be 1..1000000000");
    require(!tasks.empty(), "tasks: needs at least one task");
    require(tasks.size() <= static_cast<size_t>(InstanceBounds::maxTasks),
            "tasks: " + std::to_string(tasks.size()) + " tasks, at most " + std::to_string(InstanceBounds::maxTasks));
    // The instance every plan of this workcell solves is held to the same bounds (InstanceBounds):
    // checked here so that the file and its fields are named, not a later instance.
    long long totalDemand = 0;
    for (const WorkcellTask& t : tasks) totalDemand += std::max(0, t.demandNails);
    require(totalDemand <= InstanceBounds::maxDemandNails,
            "tasks: the total demand_nails is " + std::to_string(totalDemand) + ", at most " +
                std::to_string(InstanceBounds::maxDemandNails));
    if (capacityNails > 0) {
        const long long tours = (totalDemand + capacityNails - 1) / capacityNails;
        require(tours <= InstanceBounds::maxTours, "tasks: the demand_nails (" + std::to_string(totalDemand) +
                                                       " in all) need at least " + std::to_string(tours) +
                                                       " tours of capacity_nails " + std::to_string(capacityNails) +
                                                       ", at most " + std::to_string(InstanceBounds::maxTours));
    }
    require(travelHeight >= workspaceMin.z && travelHeight <= workspaceMax.z, "travel_height_m is outside the workspace");
    const size_t obstacleCount = boxes.size() + cylinders.size() + meshes.size();
    require(obstacleCount <= B::maxObstacles,
            "obstacles: " + std::to_string(obstacleCount) + " obstacles, at most " + std::to_string(B::maxObstacles));
    size_t triangles = 0;
    for (const MeshObstacle& m : meshes) triangles += m.triangles.size();
    require(triangles <= B::maxMeshTriangles, "obstacles: the meshes hold " + std::to_string(triangles) + " triangles, at most " +
                                                  std::to_string(B::maxMeshTriangles));
    auto inside = [&](const Point3& p) {
        return p.x >= workspaceMin.x - 1e-9 && p.x <= workspaceMax.x + 1e-9 && p.y >= workspaceMin.y - 1e-9 &&
               p.y <= workspaceMax.y + 1e-9 && p.z >= workspaceMin.z - 1e-9 && p.z <= workspaceMax.z + 1e-9;
    };
    require(inside(storage), "storage_m " + pointText(storage) + " is outside the workspace");
    for (size_t i = 0; i < tasks.size(); ++i) {
        const std::string task = "task " + std::to_string(i + 1) + " at " + pointText(tasks[i].position);
        require(inside(tasks[i].position), task + " is outside the workspace");
        require(tasks[i].demandNails >= 0 && tasks[i].demandNails <= InstanceBounds::maxDemandNails,
                "task " + std::to_string(i + 1) + " needs 0..1000000000 nails");
        require(tasks[i].position.z <= travelHeight, task + " is above the travel height");
    }
    for (const BoxObstacle& b : boxes) {
        require(bounded(b.min) && bounded(b.max), "box '" + b.label + "' must lie " + coordinateBound);
        require(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z, "box '" + b.label + "' has min >= max");
    }
    for (const CylinderObstacle& c : cylinders) {
        require(bounded(Point3{c.x, c.y, c.zMin}) && bounded(Point3{c.radius, 0, c.zMax}),
                "cylinder '" + c.label + "' must lie " + coordinateBound);
        require(c.radius > 0 && c.zMin < c.zMax, "cylinder '" + c.label + "' needs radius > 0 and zMin < zMax");
    }
    for (const MeshObstacle& m : meshes)
        require(!m.triangles.empty() && bounded(m.min) && bounded(m.max), "mesh '" + m.label + "' must hold triangles lying " + coordinateBound);
    if (!octomapFile) requireBoundedMap(*this, resolution);
}

std::string Workcell::obstacleAt(const Point3& tip) const {
    // The tool's body spans from the tip up by its height.
    const double top = tip.z + tool.height;
    for (const BoxObstacle& b : boxes)
        if (b.min.z < top && b.max.z > tip.z && footprintMeetsRectangle(tool, tip.x, tip.y, b.min, b.max)) return "box '" + b.label + "'";
    for (const CylinderObstacle& c : cylinders)
        if (c.zMin < top && c.zMax > tip.z && footprintMeetsDisc(tool, tip.x, tip.y, c)) return "cylinder '" + c.label + "'";
    for (const MeshObstacle& m : meshes)
        if (meshMeetsToolColumn(m, tool, tip.x, tip.y, tip.z, top)) return "mesh '" + m.label + "'";
    return "";
}

void Workcell::requireFreeDescents() const {
    auto require = [&](bool ok, const std::string& what) {
        if (!ok) throw InputError(describe() + ": " + what);
    };
    // Every plan moves the tool vertically between travel height and each work point (and the
    // storage): the column its body sweeps must be free of every primitive.
    const double columnTop = travelHeight + tool.height;
    for (size_t node = 0; node <= tasks.size(); ++node) {
        const Point3& p = node == 0 ? storage : tasks[node - 1].position;
        const std::string what = node == 0 ? "the storage at " + pointText(p) : "task " + std::to_string(node) + " at " + pointText(p);
        for (const BoxObstacle& b : boxes)
            if (b.min.z < columnTop && b.max.z > p.z + 1e-9 && footprintMeetsRectangle(tool, p.x, p.y, b.min, b.max))
                require(false, "box '" + b.label + "' blocks " + what + ": the tool cannot descend to it from travel height");
        for (const CylinderObstacle& c : cylinders)
            if (c.zMin < columnTop && c.zMax > p.z + 1e-9 && footprintMeetsDisc(tool, p.x, p.y, c))
                require(false, "cylinder '" + c.label + "' blocks " + what + ": the tool cannot descend to it from travel height");
        for (const MeshObstacle& m : meshes)
            if (meshMeetsToolColumn(m, tool, p.x, p.y, p.z + 1e-9, columnTop))
                require(false, "mesh '" + m.label + "' blocks " + what + ": the tool cannot descend to it from travel height");
    }
}

std::string workcellToJsonText(const Workcell& w) {
    nlohmann::json j;
    j["schema"] = kWorkcellSchema;
    j["version"] = 1;
    j["name"] = w.name;
    j["family"] = w.family;
    j["workspace_m"] = {{"min", point3Json(w.workspaceMin)}, {"max", point3Json(w.workspaceMax)}};
    j["storage_m"] = point3Json(w.storage);
    j["travel_height_m"] = w.travelHeight;
    j["tool"] = toolShapeToJson(w.tool);
    j["capacity_nails"] = w.capacityNails;
    j["resolution_m"] = w.resolution;
    // Only when not the default (voxels are asked for, docs/formats.md).
    if (w.geometry == ObstacleGeometry::Voxels) j["geometry"] = toString(w.geometry);
    nlohmann::json tasks = nlohmann::json::array();
    for (const WorkcellTask& t : w.tasks) tasks.push_back({{"position_m", point3Json(t.position)}, {"demand_nails", t.demandNails}});
    j["tasks"] = tasks;
    nlohmann::json obstacles = nlohmann::json::array();
    for (const BoxObstacle& b : w.boxes)
        obstacles.push_back({{"type", "box"}, {"min_m", point3Json(b.min)}, {"max_m", point3Json(b.max)}, {"label", b.label}});
    for (const CylinderObstacle& c : w.cylinders)
        obstacles.push_back({{"type", "cylinder"}, {"center_m", {c.x, c.y}}, {"radius_m", c.radius}, {"z_min_m", c.zMin},
                             {"z_max_m", c.zMax}, {"label", c.label}});
    // The digest makes the text (a cache key) follow the mesh's geometry, not only its file name.
    for (const MeshObstacle& m : w.meshes)
        obstacles.push_back({{"type", "mesh"}, {"file", m.file.string()}, {"scale", m.scale}, {"offset_m", point3Json(m.offset)},
                             {"label", m.label}, {"triangles", m.triangles.size()}, {"fingerprint", meshFingerprint(m)}});
    j["obstacles"] = obstacles;
    if (w.octomapFile) j["octomap"] = {{"file", w.octomapFile->string()}};
    return j.dump(1);
}

void writeWorkcellFile(const std::filesystem::path& path, const Workcell& w) {
    Workcell copy = w;
    // Store the map path relative to the workcell file so scenarios can move together.
    if (copy.octomapFile && path.has_parent_path())
        copy.octomapFile = std::filesystem::proximate(*copy.octomapFile, std::filesystem::absolute(path).parent_path());
    for (MeshObstacle& m : copy.meshes)
        if (path.has_parent_path()) m.file = std::filesystem::proximate(m.file, std::filesystem::absolute(path).parent_path());
    writeFileAtomically(path, workcellToJsonText(copy) + "\n");
}

Workcell readWorkcellFile(const std::filesystem::path& path) {
    return workcellFromJson(parseJsonText(readTextFile(path), path.string()), path);
}

Workcell workcellFromJson(const nlohmann::json& doc, const std::filesystem::path& path) {
    const std::string file = path.string();
    const JsonView root(doc, file);
    root.requireSchema(kWorkcellSchema, 1);
    Workcell w;
    w.name = root.has("name") ? root.string("name") : path.stem().string();
    w.family = root.optionalString("family").value_or("");
    w.workspaceMin = root.at("workspace_m").at("min").point3();
    w.workspaceMax = root.at("workspace_m").at("max").point3();
    w.storage = root.at("storage_m").point3();
    w.travelHeight = root.number("travel_height_m");
    w.tool = toolShapeFromJson(root.at("tool"));
    const long long capacity = root.integer("capacity_nails");
    if (capacity <= 0 || capacity > InstanceBounds::maxCapacityNails) root.at("capacity_nails").fail("must be 1..1000000000 nails");
    w.capacityNails = static_cast<int>(capacity);
    w.resolution = root.has("resolution_m") ? root.number("resolution_m") : 0.05;
    if (root.has("geometry")) {
        const std::string geometry = root.string("geometry");
        const std::optional<ObstacleGeometry> named = obstacleGeometryNamed(geometry);
        if (!named) root.at("geometry").fail("is '" + geometry + "', expected 'exact' or 'voxels'");
        w.geometry = *named;
    }
    const JsonView tasks = root.at("tasks");
    if (tasks.size() > static_cast<size_t>(InstanceBounds::maxTasks))
        tasks.fail("lists " + std::to_string(tasks.size()) + " tasks, at most " + std::to_string(InstanceBounds::maxTasks));
    for (size_t i = 0; i < tasks.size(); ++i) {
        const long long d = tasks.at(i).integer("demand_nails");
        if (d < 0 || d > InstanceBounds::maxDemandNails) tasks.at(i).at("demand_nails").fail("must be 0..1000000000 nails");
        w.tasks.push_back({tasks.at(i).at("position_m").point3(), static_cast<int>(d)});
    }
    if (root.has("obstacles")) {
        const JsonView obstacles = root.at("obstacles");
        if (obstacles.size() > WorkcellBounds::maxObstacles)
            obstacles.fail("lists " + std::to_string(obstacles.size()) + " obstacles, at most " +
                           std::to_string(WorkcellBounds::maxObstacles));
        for (size_t i = 0; i < obstacles.size(); ++i) {
            const JsonView o = obstacles.at(i);
            const std::string type = o.string("type");
            const std::string label = o.optionalString("label").value_or(type + " " + std::to_string(i + 1));
            if (type == "box") {
                w.boxes.push_back({o.at("min_m").point3(), o.at("max_m").point3(), label});
            } else if (type == "cylinder") {
                const JsonView c = o.at("center_m");
                if (c.size() != 2) c.fail("must be [x, y]");
                w.cylinders.push_back({c.at(0).number(), c.at(1).number(), o.number("radius_m"), o.number("z_min_m"),
                                       o.number("z_max_m"), label});
            } else if (type == "mesh") {
                std::filesystem::path mesh = o.string("file");
                if (mesh.is_relative()) mesh = std::filesystem::absolute(path).parent_path() / mesh;
                const double scale = o.optionalNumber("scale").value_or(1.0);
                if (!(scale > 0)) o.at("scale").fail("must be positive (file units to metres, e.g. 0.001 for millimetres)");
                const Point3 offset = o.has("offset_m") ? o.at("offset_m").point3() : Point3{};
                try {
                    w.meshes.push_back(readMeshObstacle(mesh.lexically_normal(), scale, offset, label));
                } catch (const InputError& e) {
                    o.at("file").fail(std::string("names a mesh that cannot be used: ") + e.what());
                }
            } else {
                o.at("type").fail("is '" + type + "', expected 'box', 'cylinder' or 'mesh'");
            }
        }
    }
    if (root.has("octomap")) {
        std::filesystem::path map = root.at("octomap").string("file");
        if (map.is_relative()) map = std::filesystem::absolute(path).parent_path() / map;
        w.octomapFile = map.lexically_normal();
    }
    w.file = path;
    w.validate();
    return w;
}

bool blocksTravel(const Workcell& w, double zMin, double zMax) {
    return zMax > w.travelHeight && zMin < w.travelHeight + w.tool.height;
}

}  // namespace gantryplan
