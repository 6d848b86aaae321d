#include "gantryplan/pipeline/Machine.h"

#include <cmath>
#include <set>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/pipeline/Plan.h"

namespace gantryplan {

namespace {
constexpr const char* kMachineSchema = "gantryplan.machine";
constexpr int kMachineVersion = 1;
constexpr size_t kMaxUnits = 64;


double positive(const JsonView& v, const std::string& key, double max) {
    const double x = v.number(key);
    if (!(x > 0) || x > max) v.at(key).fail("must be in (0, " + std::to_string(static_cast<long long>(max)) + "]");
    return x;
}
double nonNegative(const JsonView& v, const std::string& key, double max) {
    const double x = v.number(key);
    if (x < 0 || x > max) v.at(key).fail("must be in [0, " + std::to_string(static_cast<long long>(max)) + "]");
    return x;
}
Point3 positiveXyz(const JsonView& v, const std::string& key, double max) {
    const Point3 p = v.at(key).point3();
    for (double c : {p.x, p.y, p.z})
        if (!(c > 0) || c > max) v.at(key).fail("every axis must be in (0, " + std::to_string(static_cast<long long>(max)) + "]");
    return p;
}
}  // namespace

const NailingUnit* Machine::unit(int code) const {
    for (const NailingUnit& u : units)
        if (u.code == code) return &u;
    return nullptr;
}

std::string Machine::unitCodes() const {
    std::string out;
    for (const NailingUnit& u : units) out += (out.empty() ? "" : ", ") + std::to_string(u.code);
    return out;
}

std::string Machine::describe() const { return file.empty() ? "the " + name + " machine" : "machine " + file.string(); }

void Machine::validate() const {
    const std::string where = describe() + ": ";
    auto require = [&](bool ok, const std::string& what) {
        if (!ok) throw InputError(where + what);
    };
    require(units.size() >= 1 && units.size() <= kMaxUnits, "must have 1.." + std::to_string(kMaxUnits) + " units");
    std::set<int> codes;
    for (const NailingUnit& u : units) require(codes.insert(u.code).second, "unit code " + std::to_string(u.code) + " appears twice");
    const double B = WorkcellBounds::maxCoordinateMetres;
    for (double c : {tableMin.x, tableMin.y, tableMin.z, tableMax.x, tableMax.y, tableMax.z, elementOrigin.x, elementOrigin.y,
                     elementOrigin.z, refillStation.x, refillStation.y, refillStation.z})
        require(std::isfinite(c) && std::abs(c) <= B, "coordinates must be finite and within +-1e4 m");
    require(tableMax.x > tableMin.x && tableMax.y > tableMin.y && tableMax.z > tableMin.z, "table_m: max must exceed min on every axis");
    require(tableMax.x - tableMin.x <= WorkcellBounds::maxExtentMetres && tableMax.y - tableMin.y <= WorkcellBounds::maxExtentMetres,
            "table_m: at most 200 m per axis");
    require(travelHeight > 0 && travelHeight <= tableMax.z - tableMin.z, "travel_height_m must be in (0, the table's height]");
}

Machine defaultMachine() {
    Machine m;
    NailingUnit nailer;
    nailer.code = 10, nailer.name = "nailer";
    NailingUnit stapler = nailer;
    stapler.code = 20, stapler.name = "stapler", stapler.shotSeconds = 0.3;
    m.units = {nailer, stapler};
    return m;
}

Machine readMachineFile(const std::filesystem::path& path) {
    const std::string file = path.string();
    const nlohmann::json doc = parseJsonText(readTextFile(path), file);
    const JsonView root(doc, file);
    root.requireSchema(kMachineSchema, kMachineVersion);
    Machine m;
    m.file = path;
    m.name = root.has("name") ? root.string("name") : path.stem().string();
    m.tableMin = root.at("table_m").at("min").point3();
    m.tableMax = root.at("table_m").at("max").point3();
    m.elementOrigin = root.at("element_origin_m").point3();
    m.travelHeight = positive(root, "travel_height_m", WorkcellBounds::maxExtentMetres);
    const JsonView axes = root.at("axes");
    m.maxVelocity = positiveXyz(axes, "max_velocity_m_s", 100);
    m.maxAcceleration = positiveXyz(axes, "max_acceleration_m_s2", 1000);
    const JsonView approach = root.at("approach");
    m.approachSpeed = positive(approach, "speed_m_s", 100);
    m.approachStandoff = nonNegative(approach, "standoff_m", 10);
    const JsonView refill = root.at("refill_station");
    m.refillStation = refill.at("position_m").point3();
    m.refillSeconds = nonNegative(refill, "refill_s", 86400);
    const std::string spacing = root.optionalString("nail_spacing").value_or("exact");
    if (spacing == "exact") m.nailSpacing = NailSpacingRule::Exact;
    else if (spacing == "at-most") m.nailSpacing = NailSpacingRule::AtMost;
    else root.at("nail_spacing").fail("is '" + spacing + "', expected 'exact' or 'at-most'");
    if (root.has("nails_framing")) m.nailsFraming = root.at("nails_framing").boolean();
    if (root.has("clearance_m")) m.clearance = nonNegative(root, "clearance_m", PlanSettings::kMaxClearance);
    const JsonView units = root.at("units");
    if (units.size() < 1 || units.size() > kMaxUnits) units.fail("must list 1.." + std::to_string(kMaxUnits) + " units");
    for (size_t i = 0; i < units.size(); ++i) {
        const JsonView u = units.at(i);
        NailingUnit n;
        const long long code = u.integer("code");
        if (code < 0 || code > 1000000000) u.at("code").fail("must be 0..1000000000");
        n.code = static_cast<int>(code);
        n.name = u.optionalString("name").value_or("unit " + std::to_string(code));
        const long long magazine = u.integer("magazine_nails");
        if (magazine < 1 || magazine > InstanceBounds::maxCapacityNails) u.at("magazine_nails").fail("must be 1..1000000000 nails");
        n.magazineNails = static_cast<int>(magazine);
        n.shotSeconds = nonNegative(u, "shot_s", 3600);
        n.feedSpeed = positive(u, "feed_m_s", 100);
        if (u.has("fires_on_the_fly")) n.firesOnTheFly = u.at("fires_on_the_fly").boolean();
        n.tool = toolShapeFromJson(u.at("tool"));
        for (double d : {n.tool.height, n.tool.halfExtentX(), n.tool.halfExtentY()})
            if (!(d > 0) || d > WorkcellBounds::maxToolMetres) u.at("tool").fail("dimensions must be positive and at most 10 m");
        n.offset = u.has("offset_m") ? u.at("offset_m").point3() : Point3{};
        n.changeSeconds = nonNegative(u, "change_s", 3600);
        m.units.push_back(n);
    }
    m.validate();
    return m;
}

std::string machineToJsonText(const Machine& m) {
    nlohmann::json units = nlohmann::json::array();
    for (const NailingUnit& u : m.units)
        units.push_back({{"code", u.code},
                         {"name", u.name},
                         {"magazine_nails", u.magazineNails},
                         {"shot_s", u.shotSeconds},
                         {"feed_m_s", u.feedSpeed},
                         {"fires_on_the_fly", u.firesOnTheFly},
                         {"tool", toolShapeToJson(u.tool)},
                         {"offset_m", point3Json(u.offset)},
                         {"change_s", u.changeSeconds}});
    nlohmann::json j = {
        {"schema", kMachineSchema},
        {"version", kMachineVersion},
        {"name", m.name},
        {"table_m", {{"min", point3Json(m.tableMin)}, {"max", point3Json(m.tableMax)}}},
        {"element_origin_m", point3Json(m.elementOrigin)},
        {"travel_height_m", m.travelHeight},
        {"axes", {{"max_velocity_m_s", point3Json(m.maxVelocity)}, {"max_acceleration_m_s2", point3Json(m.maxAcceleration)}}},
        {"approach", {{"speed_m_s", m.approachSpeed}, {"standoff_m", m.approachStandoff}}},
        {"refill_station", {{"position_m", point3Json(m.refillStation)}, {"refill_s", m.refillSeconds}}},
        {"nail_spacing", toString(m.nailSpacing)},
        {"nails_framing", m.nailsFraming},
        {"units", units}};
    if (m.clearance) j["clearance_m"] = *m.clearance;
    return j.dump(2) + "\n";
}

void applyMachine(const Machine& machine, Workcell& workcell, PlanSettings& settings) {
    machine.validate();
    const NailingUnit& unit = machine.units.front();
    workcell.tool = unit.tool;
    workcell.capacityNails = unit.magazineNails;
    workcell.travelHeight = workcell.workspaceMin.z + machine.travelHeight;
    settings.stitch.limits.maxVelocity = machine.maxVelocity;
    settings.stitch.limits.maxAcceleration = machine.maxAcceleration;
    settings.stitch.approachSpeed = machine.approachSpeed;
    settings.stitch.approachStandoff = machine.approachStandoff;
    settings.stitch.nailSeconds = unit.shotSeconds;
    settings.stitch.refillSeconds = machine.refillSeconds;
    if (machine.clearance) settings.clearance = *machine.clearance;
}

void requireUnits(const Machine& machine, const Element& element) {
    for (const NailLine& l : element.nailLines)
        for (const Nail& n : l.nails)
            if (!machine.unit(n.unit))
                throw InputError(element.file + ":" + std::to_string(l.line) + ": NR: unit " + std::to_string(n.unit) + " is not a unit of " +
                                 machine.describe() + " (units: " + machine.unitCodes() + ")");
}

}  // namespace gantryplan
