#include "gantryplan/pipeline/PlanViewer.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <tuple>

#include "ViewerAssets.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/pipeline/PlanPicture.h"

namespace gantryplan {

namespace {
bool overlaps(double lo, double hi, double otherLo, double otherHi) { return lo < otherHi && hi > otherLo; }

// Primitives are drawn as solids; their cells in the map would only hide them.
bool insidePrimitive(const Workcell& w, const Point3& c, double half) {
    for (const BoxObstacle& b : w.boxes)
        if (overlaps(c.x - half, c.x + half, b.min.x, b.max.x) && overlaps(c.y - half, c.y + half, b.min.y, b.max.y) &&
            overlaps(c.z - half, c.z + half, b.min.z, b.max.z))
            return true;
    for (const CylinderObstacle& cyl : w.cylinders) {
        const double dx = std::max(std::fabs(c.x - cyl.x) - half, 0.0), dy = std::max(std::fabs(c.y - cyl.y) - half, 0.0);
        if (dx * dx + dy * dy < cyl.radius * cyl.radius && overlaps(c.z - half, c.z + half, cyl.zMin, cyl.zMax)) return true;
    }
    return false;
}

// How far a cell lies from the heights the tool's body sweeps while travelling (0 = in its way).
double distanceFromTravelBand(const Workcell& w, const PlanViewVoxel& v) {
    const double lo = w.travelHeight, hi = w.travelHeight + w.tool.height, half = 0.5 * v.size;
    return std::max({0.0, lo - (v.centre.z + half), (v.centre.z - half) - hi});
}

void addMapVoxels(PlanViewScene& scene, const Workcell& w, const octomap::OcTree& map, int maxVoxels) {
    std::vector<PlanViewVoxel> cells;
    for (auto it = map.begin_leafs(), end = map.end_leafs(); it != end; ++it) {
        if (!map.isNodeOccupied(*it)) continue;
        const PlanViewVoxel v{{it.getX(), it.getY(), it.getZ()}, it.getSize()};
        const double half = 0.5 * v.size;
        if (!overlaps(v.centre.x - half, v.centre.x + half, w.workspaceMin.x, w.workspaceMax.x) ||
            !overlaps(v.centre.y - half, v.centre.y + half, w.workspaceMin.y, w.workspaceMax.y) ||
            !overlaps(v.centre.z - half, v.centre.z + half, w.workspaceMin.z, w.workspaceMax.z) || insidePrimitive(w, v.centre, half))
            continue;
        cells.push_back(v);
    }
    scene.mapVoxelsInWorkspace = static_cast<int>(cells.size());
    // Nearest the travel band first (what the paths go around), then by position: deterministic.
    auto key = [&](const PlanViewVoxel& v) { return std::make_tuple(distanceFromTravelBand(w, v), v.centre.z, v.centre.y, v.centre.x); };
    std::sort(cells.begin(), cells.end(), [&](const PlanViewVoxel& a, const PlanViewVoxel& b) { return key(a) < key(b); });
    if (static_cast<int>(cells.size()) > maxVoxels) cells.resize(static_cast<size_t>(std::max(maxVoxels, 0)));
    scene.voxels = std::move(cells);
    if (scene.voxels.size() == static_cast<size_t>(scene.mapVoxelsInWorkspace))
        scene.legend.push_back("map: " + std::to_string(scene.mapVoxelsInWorkspace) + " occupied cells in the workspace");
    else
        scene.legend.push_back("map: " + std::to_string(scene.voxels.size()) + " of " + std::to_string(scene.mapVoxelsInWorkspace) +
                               " occupied cells in the workspace shown (nearest the travel height)");
}

// To 0.1 mm / 0.1 ms: dividing by an exact power of ten prints as the short decimal; + 0.0 drops -0.
double rounded(double value) { return std::round(value * 1e4) / 1e4 + 0.0; }
nlohmann::json pointJson(const Point3& p) { return {rounded(p.x), rounded(p.y), rounded(p.z)}; }

// JSON that can sit inside a <script> element: '<' occurs only in strings, where \u003c means the
// same, so neither "</script" nor "<!--" can end or confuse the element.
std::string scriptSafe(const nlohmann::json& value) {
    const std::string text = value.dump();
    std::string out;
    out.reserve(text.size() + text.size() / 50);
    for (char c : text) {
        if (c == '<') out += "\\u003c";
        else out += c;
    }
    return out;
}

// Text inlined verbatim into a <script> element: the HTML parser ends the element at "</script"
// (any case) and "<!--" switches it into an escaped mode, so neither may occur.
std::string verbatimScriptText(std::string_view name) {
    std::string text(viewerAsset(name)), lower(text);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.find("</script") != std::string::npos || lower.find("<!--") != std::string::npos)
        throw InternalError("viewer/" + std::string(name) + " holds '</script' or '<!--' and cannot be inlined in a <script>");
    return text;
}

// Replaces every {{name}} of the template in one pass, so inserted text is never scanned again.
std::string fillTemplate(std::string_view page, const std::map<std::string, std::string>& slots) {
    std::string out;
    size_t at = 0, used = 0;
    for (size_t open; (open = page.find("{{", at)) != std::string_view::npos;) {
        const size_t close = page.find("}}", open);
        const std::string name(page.substr(open + 2, close == std::string_view::npos ? 0 : close - open - 2));
        const auto slot = slots.find(name);
        if (close == std::string_view::npos || slot == slots.end())
            throw InternalError("viewer/plan-page.html: unknown slot {{" + name + "}}");
        out.append(page.substr(at, open - at)).append(slot->second);
        at = close + 2;
        ++used;
    }
    out.append(page.substr(at));
    if (used != slots.size()) throw InternalError("viewer/plan-page.html: a slot is missing or repeated");
    return out;
}
}  // namespace

PlanViewScene planViewScene(const Workcell& w, const octomap::OcTree& map, const std::vector<std::vector<Point3>>& paths, const Solution& solution,
                            const Trajectory& trajectory, const std::string& title, const std::vector<std::string>& legend,
                            const PlanViewLimits& limits, const PlanProgressView* progress) {
    PlanViewScene scene;
    scene.title = title;
    scene.legend = legend;
    scene.workspaceMin = w.workspaceMin;
    scene.workspaceMax = w.workspaceMax;
    scene.travelHeight = w.travelHeight;
    scene.boxes = w.boxes;
    scene.cylinders = w.cylinders;
    size_t triangles = 0;
    for (const MeshObstacle& m : w.meshes) triangles += m.triangles.size();
    for (const MeshObstacle& m : w.meshes) {
        if (triangles <= static_cast<size_t>(std::max(limits.maxMeshTriangles, 0))) scene.meshes.push_back(m);
        else scene.boxes.push_back({m.min, m.max, m.label + " (mesh, bounding box)"});
    }
    if (w.octomapFile) addMapVoxels(scene, w, map, limits.maxVoxels);
    scene.tool = w.tool;
    scene.storage = w.storage;
    std::vector<int> slot(w.tasks.size() + 1, -1);  // node -> index in scene.tasks
    for (size_t i = 0; i < w.tasks.size(); ++i) {
        const int label = progress && i < progress->taskLabels.size() ? progress->taskLabels[i] : static_cast<int>(i) + 1;
        if (label <= 0) continue;  // a placeholder of a continuation with nothing owed
        slot[i + 1] = static_cast<int>(scene.tasks.size());
        scene.tasks.push_back({label, w.tasks[i].position, w.tasks[i].demandNails, {}, progress ? "owed" : ""});
    }
    if (progress) {
        for (const auto& [id, p] : progress->doneTasks) scene.tasks.push_back({id, p, 0, {}, "done"});
        for (const auto& [id, p] : progress->cancelledTasks) scene.tasks.push_back({id, p, 0, {}, "cancelled"});
        auto added = [](const auto& all, const auto& fresh, auto same) {
            std::vector<bool> out;
            for (const auto& o : all) out.push_back(std::any_of(fresh.begin(), fresh.end(), [&](const auto& f) { return same(o, f); }));
            return out;
        };
        scene.addedBoxes = added(w.boxes, progress->addedBoxes, [](const BoxObstacle& a, const BoxObstacle& b) {
            return a.min.x == b.min.x && a.min.y == b.min.y && a.min.z == b.min.z && a.max.x == b.max.x && a.max.y == b.max.y && a.max.z == b.max.z;
        });
        scene.addedCylinders = added(w.cylinders, progress->addedCylinders, [](const CylinderObstacle& a, const CylinderObstacle& b) {
            return a.x == b.x && a.y == b.y && a.radius == b.radius && a.zMin == b.zMin && a.zMax == b.zMax;
        });
        scene.toolStart = progress->tool;
    }
    if (paths.size() != solution.tours.size()) throw InternalError("plan viewer: one polyline per tour");
    for (size_t k = 0; k < solution.tours.size(); ++k) {
        PlanViewTour tour{paths[k], 0};
        for (const Visit& v : solution.tours[k].visits) {
            if (v.passThrough || v.nails <= 0) continue;
            tour.nails += v.nails;
            std::vector<int>& servedBy = scene.tasks.at(static_cast<size_t>(slot.at(static_cast<size_t>(v.task)))).tours;
            if (servedBy.empty() || servedBy.back() != static_cast<int>(k)) servedBy.push_back(static_cast<int>(k));
        }
        scene.tours.push_back(std::move(tour));
    }
    scene.duration = trajectory.duration();
    const double step = std::max(limits.sampleSeconds, scene.duration / std::max(limits.maxSamples, 1));
    for (const TrajectorySample& s : trajectory.sample(step)) {
        // A trajectory of no segments (a continuation with nothing left to do) is its rest pose.
        if (s.segment < 0) {
            scene.samples.push_back({s.time, s.position, "", 0, 0});
            continue;
        }
        const TrajectorySegment& segment = trajectory.segments().at(static_cast<size_t>(s.segment));
        scene.samples.push_back({s.time, s.position, toString(segment.kind), segment.node, segment.tour});
    }
    return scene;
}

nlohmann::json planViewJson(const PlanViewScene& scene) {
    nlohmann::json j;
    j["title"] = scene.title;
    j["legend"] = scene.legend;
    j["workspace"] = {{"min", pointJson(scene.workspaceMin)}, {"max", pointJson(scene.workspaceMax)}};
    j["travel_height_m"] = rounded(scene.travelHeight);
    j["boxes"] = nlohmann::json::array();
    for (size_t k = 0; k < scene.boxes.size(); ++k) {
        const BoxObstacle& b = scene.boxes[k];
        j["boxes"].push_back({{"min", pointJson(b.min)}, {"max", pointJson(b.max)}, {"label", b.label}});
        if (k < scene.addedBoxes.size() && scene.addedBoxes[k]) j["boxes"].back()["added"] = true;
    }
    j["cylinders"] = nlohmann::json::array();
    for (size_t k = 0; k < scene.cylinders.size(); ++k) {
        const CylinderObstacle& c = scene.cylinders[k];
        j["cylinders"].push_back({{"centre", {rounded(c.x), rounded(c.y)}},
                                  {"radius", rounded(c.radius)},
                                  {"z", {rounded(c.zMin), rounded(c.zMax)}},
                                  {"label", c.label}});
        if (k < scene.addedCylinders.size() && scene.addedCylinders[k]) j["cylinders"].back()["added"] = true;
    }
    // A mesh as a flat list of vertex coordinates, three vertices a triangle.
    j["meshes"] = nlohmann::json::array();
    for (const MeshObstacle& m : scene.meshes) {
        nlohmann::json coordinates = nlohmann::json::array();
        for (const Triangle& t : m.triangles)
            for (const Point3& p : {t.a, t.b, t.c})
                for (const auto& c : pointJson(p)) coordinates.push_back(c);
        j["meshes"].push_back({{"label", m.label}, {"top", rounded(m.max.z)}, {"triangles", std::move(coordinates)}});
    }
    j["voxels"] = nlohmann::json::array();
    for (const PlanViewVoxel& v : scene.voxels) {
        nlohmann::json cell = pointJson(v.centre);
        cell.push_back(rounded(v.size));
        j["voxels"].push_back(std::move(cell));
    }
    if (scene.tool.kind == ToolShape::Kind::Cylinder)
        j["tool"] = {{"shape", "cylinder"}, {"radius_m", scene.tool.radius}, {"height_m", scene.tool.height}};
    else
        j["tool"] = {{"shape", "box"}, {"size_m", {scene.tool.sizeX, scene.tool.sizeY, scene.tool.height}}};
    j["storage"] = pointJson(scene.storage);
    j["tasks"] = nlohmann::json::array();
    for (const PlanViewTask& t : scene.tasks) {
        j["tasks"].push_back({{"id", t.id}, {"position", pointJson(t.position)}, {"demand_nails", t.demandNails}, {"tours", t.tours}});
        if (!t.state.empty()) j["tasks"].back()["state"] = t.state;
    }
    if (scene.toolStart) j["tool_start"] = pointJson(*scene.toolStart);
    j["solids"] = nlohmann::json::array();
    for (const PlanViewSolid& solid : scene.solids) {
        nlohmann::json outline = nlohmann::json::array();
        for (const Point3& p : solid.outline) outline.push_back({rounded(p.x), rounded(p.y)});
        j["solids"].push_back({{"label", solid.label},
                               {"outline", std::move(outline)},
                               {"z", {rounded(solid.zMin), rounded(solid.zMax)}},
                               {"board", solid.board},
                               {"highlighted", solid.highlighted}});
    }
    // A line's nails as rows [x, y, z, shot time, tour]; its passes as [from nail, to nail, tour].
    j["lines"] = nlohmann::json::array();
    for (const PlanViewLine& line : scene.lines) {
        if (line.shotTimes.size() != line.nails.size() || line.shotTours.size() != line.nails.size())
            throw InternalError("plan viewer: line " + line.label + " needs a shot time and tour per nail");
        nlohmann::json nails = nlohmann::json::array(), passes = nlohmann::json::array();
        for (size_t k = 0; k < line.nails.size(); ++k) {
            nlohmann::json row = pointJson(line.nails[k]);
            row.push_back(line.shotTimes[k] < 0 ? -1.0 : rounded(line.shotTimes[k]));
            row.push_back(line.shotTours[k]);
            nails.push_back(std::move(row));
        }
        for (const PlanViewLine::Pass& pass : line.passes) passes.push_back({pass.fromNail, pass.toNail, pass.tour});
        j["lines"].push_back({{"label", line.label}, {"nails", std::move(nails)}, {"passes", std::move(passes)}});
    }
    j["tours"] = nlohmann::json::array();
    for (const PlanViewTour& tour : scene.tours) {
        nlohmann::json path = nlohmann::json::array();
        for (const Point3& p : tour.path) path.push_back(pointJson(p));
        j["tours"].push_back({{"nails", tour.nails}, {"path", std::move(path)}});
    }
    // Samples as compact rows [t, x, y, z, kind, task, tour], the kind an index into "kinds".
    std::vector<std::string> kinds;
    nlohmann::json rows = nlohmann::json::array();
    for (const PlanViewSample& s : scene.samples) {
        auto kind = std::find(kinds.begin(), kinds.end(), s.segmentKind);
        if (kind == kinds.end()) kind = kinds.insert(kinds.end(), s.segmentKind);
        nlohmann::json row = nlohmann::json::array({rounded(s.time)});
        for (const auto& c : pointJson(s.position)) row.push_back(c);
        row.push_back(kind - kinds.begin());
        row.push_back(s.task);
        row.push_back(s.tour);
        rows.push_back(std::move(row));
    }
    j["trajectory"] = {{"duration_s", rounded(scene.duration)}, {"kinds", kinds}, {"samples", std::move(rows)}};
    return j;
}

std::string planHtml(const PlanViewScene& scene) {
    return fillTemplate(viewerAsset("plan-page.html"), {{"title", escapeMarkup(scene.title)},
                                                        {"three_licence", verbatimScriptText("vendor/three/LICENSE")},
                                                        {"three_core", verbatimScriptText("vendor/three/three.core.js")},
                                                        {"three_module", verbatimScriptText("vendor/three/three.module.js")},
                                                        {"orbit_controls", verbatimScriptText("vendor/three/addons/controls/OrbitControls.js")},
                                                        {"scene", scriptSafe(planViewJson(scene))},
                                                        {"viewer_script", verbatimScriptText("plan-viewer.js")}});
}

}  // namespace gantryplan
