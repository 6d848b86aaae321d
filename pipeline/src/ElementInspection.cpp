#include "gantryplan/pipeline/ElementInspection.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/formats/WupReader.h"
#include "gantryplan/pipeline/PlanPicture.h"

namespace gantryplan {

namespace {

constexpr const char* kElementSchema = "gantryplan.element";
constexpr int kElementVersion = 1;

nlohmann::json outlineJson(const Polygon& p) {
    nlohmann::json out = nlohmann::json::array();
    for (const Point3& q : p) out.push_back({q.x, q.y});
    return out;
}

std::string mm(double metres) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(0) << metres * 1000;
    return os.str();
}

// Nails and lines of a set of nail lines, by unit code.
struct UnitCounts {
    std::map<int, int> nails, lines;
};
UnitCounts countByUnit(const std::vector<NailLine>& lines) {
    UnitCounts c;
    for (const NailLine& l : lines) {
        std::map<int, int> perLine;
        for (const Nail& n : l.nails) ++c.nails[n.unit], perLine[n.unit] = 1;
        for (const auto& [unit, one] : perLine) c.lines[unit] += one;
    }
    return c;
}

std::string unitList(const UnitCounts& c) {
    std::string out;
    for (const auto& [unit, nails] : c.nails)
        out += (out.empty() ? "" : ", ") + std::to_string(nails) + " by unit " + std::to_string(unit);
    return out.empty() ? "none" : out;
}

}  // namespace

ElementWorkRules workRules(const Machine& machine) {
    ElementWorkRules rules;
    rules.nailsFraming = machine.nailsFraming;
    return rules;
}

InspectedElement inspectElementFile(const std::filesystem::path& wup, const Machine& machine) {
    machine.validate();
    WupReadOptions options;
    options.nailSpacing = machine.nailSpacing;
    InspectedElement out{readWupFile(wup, options), {}};
    requireUnits(machine, out.element);
    out.work = elementWork(out.element, workRules(machine));
    return out;
}

std::string elementSummary(const InspectedElement& in) {
    const Element& e = in.element;
    std::ostringstream os;
    os << "element " << (e.name.empty() ? "(no name)" : e.name) << " (" << (e.type.empty() ? "no type" : e.type) << ", WUP "
       << (e.version.empty() ? "?" : e.version) << (e.cad.empty() ? "" : ", " + e.cad) << "): " << mm(e.length) << " x " << mm(e.width)
       << " x " << mm(e.thickness) << " mm, viewed from the " << (e.viewedFrom == ElementSide::Inside ? "inside" : "outside") << "\n";
    std::map<std::string, int> kinds;
    for (const ElementMember& m : e.members) ++kinds[toString(m.kind)];
    os << "members: " << e.members.size();
    std::string sep = " (";
    for (const auto& [kind, n] : kinds) os << sep << n << " " << kind, sep = ", ";
    os << (kinds.empty() ? "" : ")") << "\n";
    for (const ElementPhase& p : in.work.phases) {
        os << "phase " << p.name << ": ";
        if (!p.layer) {
            os << p.joints.size() << " framing joints, " << p.nails() << " nails";
        } else {
            int boards = 0;
            double thickness = 0;
            for (const ElementBoard& b : e.boards)
                if (b.layer == *p.layer) ++boards, thickness = std::max(thickness, b.thickness);
            int lines = 0;
            for (const NailLine& l : e.nailLines) lines += l.layer == *p.layer;
            os << boards << " boards " << mm(thickness) << " mm, " << lines << " nail lines, " << p.nails() << " nails ("
               << unitList(countByUnit(p.lines)) << "), nailing face z " << mm(p.workPlane) << " mm" << (p.turned ? ", turned" : "");
        }
        if (p.nailsBlocked) os << ", " << p.nailsBlocked << " nails blocked by PSF/SZ";
        int protection = 0;
        for (const PhaseObstacle& o : p.obstacles) protection += o.protectionZone;
        os << "; obstacles " << p.obstacles.size() - protection << " proud parts, " << protection << " protection zones\n";
    }
    std::map<ZoneKind, int> zones;
    for (const ElementZone& z : e.zones) ++zones[z.kind];
    os << "zones: " << zones[ZoneKind::Protection] << " PSZ, " << zones[ZoneKind::BlockedSurface] << " PSF, "
       << zones[ZoneKind::BlockedPlate] << " SZ\n";
    os << "total: " << e.nailLines.size() << " nail lines, " << e.nailCount() << " nails in lines, " << in.work.nails()
       << " nails to set, " << in.work.nailsBlocked() << " blocked\n";
    if (!e.unplanned.empty()) {
        os << "read, not planned:";
        for (const auto& [keyword, c] : e.unplanned) os << " " << keyword << " " << c.count;
        os << "\n";
    }
    for (const std::string& w : e.warnings) os << "warning: " << w << "\n";
    return os.str();
}

std::string elementJsonText(const InspectedElement& in) {
    const Element& e = in.element;
    nlohmann::json members = nlohmann::json::array(), boards = nlohmann::json::array(), lines = nlohmann::json::array(),
                   zones = nlohmann::json::array(), phases = nlohmann::json::array();
    for (const ElementMember& m : e.members)
        members.push_back({{"kind", toString(m.kind)}, {"keyword", m.keyword}, {"name", m.name}, {"material", m.material},
                           {"outline_m", outlineJson(m.outline)}, {"z_m", {m.zMin, m.zMax}}, {"module", m.module}, {"line", m.line}});
    for (const ElementBoard& b : e.boards)
        boards.push_back({{"layer", b.layer.name()}, {"name", b.name}, {"material", b.material}, {"outline_m", outlineJson(b.outline)},
                          {"thickness_m", b.thickness}, {"z_m", b.z}, {"line", b.line}});
    for (const NailLine& l : e.nailLines) {
        nlohmann::json nails = nlohmann::json::array();
        for (const Nail& n : l.nails) nails.push_back({n.position.x, n.position.y, n.unit});
        lines.push_back({{"layer", l.layer.name()}, {"first_m", point3Json(l.first)}, {"last_m", point3Json(l.last)}, {"spacing_m", l.spacing},
                         {"unit", l.unit}, {"nails", nails}, {"line", l.line}});
    }
    for (const ElementZone& z : e.zones)
        zones.push_back({{"kind", toString(z.kind)}, {"layer", z.onLayer ? z.layer.name() : ""}, {"member", z.member},
                         {"outline_m", outlineJson(z.outline)}, {"line", z.line}});
    for (const ElementPhase& p : in.work.phases) {
        nlohmann::json joints = nlohmann::json::array(), obstacles = nlohmann::json::array(), phaseLines = nlohmann::json::array();
        for (const FramingJoint& j : p.joints)
            joints.push_back({{"position_m", point3Json(j.position)}, {"demand_nails", j.demandNails}, {"members", {j.members[0], j.members[1]}}});
        for (const NailLine& l : p.lines) phaseLines.push_back({{"line", l.line}, {"nails", l.nails.size()}});
        for (const PhaseObstacle& o : p.obstacles)
            obstacles.push_back({{"label", o.label}, {"protection_zone", o.protectionZone}, {"outline_m", outlineJson(o.outline)},
                                 {"z_m", o.protectionZone ? nlohmann::json(nullptr) : nlohmann::json({o.zMin, o.zMax})}});
        phases.push_back({{"name", p.name}, {"work_plane_m", p.workPlane}, {"turned", p.turned}, {"nails", p.nails()},
                          {"nails_blocked", p.nailsBlocked}, {"joints", joints}, {"lines", phaseLines}, {"obstacles", obstacles}});
    }
    nlohmann::json unplanned = nlohmann::json::object(), unknown = nlohmann::json::object();
    for (const auto& [k, c] : e.unplanned) unplanned[k] = {{"count", c.count}, {"first_line", c.firstLine}};
    for (const auto& [k, c] : e.unknown) unknown[k] = {{"count", c.count}, {"first_line", c.firstLine}};
    const nlohmann::json j = {{"schema", kElementSchema},
                              {"version", kElementVersion},
                              {"file", e.file},
                              {"wup_version", e.version},
                              {"type", e.type},
                              {"name", e.name},
                              {"cad", e.cad},
                              {"viewed_from", e.viewedFrom == ElementSide::Inside ? "inside" : "outside"},
                              {"size_m", {e.length, e.width, e.thickness}},
                              {"members", members},
                              {"boards", boards},
                              {"nail_lines", lines},
                              {"zones", zones},
                              {"phases", phases},
                              {"unplanned", unplanned},
                              {"unknown", unknown},
                              {"warnings", e.warnings}};
    return j.dump(1) + "\n";
}

namespace {
constexpr double kPictureWidth = 1200, kMargin = 40, kLegendHeight = 120;
const char* kLayerColours[] = {"#4e79a7", "#59a14f", "#b07aa1", "#76b7b2", "#edc948", "#9c755f"};
const char* kUnitColours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};
}  // namespace

std::string elementSvg(const InspectedElement& in) {
    const Element& e = in.element;
    const PlanBox box = e.extent();
    const double w = std::max(box.maxX - box.minX, 1e-3), h = std::max(box.maxY - box.minY, 1e-3);
    const double scale = (kPictureWidth - 2 * kMargin) / w;
    const double width = kPictureWidth, height = h * scale + 2 * kMargin + kLegendHeight;
    auto X = [&](double x) { return kMargin + (x - box.minX) * scale; };
    auto Y = [&](double y) { return kMargin + (box.maxY - y) * scale; };  // y up, as the CAD draws it
    auto points = [&](const Polygon& p) {
        std::ostringstream os;
        os << std::fixed << std::setprecision(1);
        for (const Point3& q : p) os << X(q.x) << "," << Y(q.y) << " ";
        return os.str();
    };
    std::ostringstream os;
    os << std::fixed << std::setprecision(1);
    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " "
       << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    os << "<defs>\n";
    os << " <pattern id=\"hatch-psz\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\"><line x1=\"0\" "
          "y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#c00\" stroke-width=\"2\"/></pattern>\n";
    os << " <pattern id=\"hatch-psf\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(-45)\"><line "
          "x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#e69500\" stroke-width=\"2\"/></pattern>\n";
    os << " <pattern id=\"hatch-sz\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\"><line x1=\"0\" y1=\"0\" x2=\"6\" y2=\"0\" "
          "stroke=\"#7b2d8e\" stroke-width=\"2\"/></pattern>\n";
    os << "</defs>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    os << "<title>" << escapeMarkup(e.name) << "</title>\n";
    os << "<rect x=\"" << X(0) << "\" y=\"" << Y(e.width) << "\" width=\"" << e.length * scale << "\" height=\"" << e.width * scale
       << "\" fill=\"none\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
    os << "<g id=\"members\">\n";
    for (const ElementMember& m : e.members)
        os << " <polygon points=\"" << points(m.outline) << "\" fill=\"" << (m.kind == ElementMemberKind::Unprocessed ? "none" : "#e8c99b")
           << "\" stroke=\"#8a5a2b\" stroke-width=\"1\"><title>" << m.keyword << " " << escapeMarkup(m.name) << " (line " << m.line
           << ")</title></polygon>\n";
    os << "</g>\n";
    const std::vector<LayerId> layers = e.layers();
    for (size_t li = 0; li < layers.size(); ++li) {
        const char* colour = kLayerColours[li % std::size(kLayerColours)];
        os << "<g id=\"layer-" << layers[li].name() << "\">\n";
        for (const ElementBoard& b : e.boards)
            if (b.layer == layers[li])
                os << " <polygon points=\"" << points(b.outline) << "\" fill=\"" << colour << "\" fill-opacity=\"0.12\" stroke=\"" << colour
                   << "\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\"><title>" << b.layer.name() << " " << escapeMarkup(b.name) << " "
                   << mm(b.thickness) << " mm (line " << b.line << ")</title></polygon>\n";
        os << "</g>\n";
    }
    os << "<g id=\"zones\">\n";
    for (const ElementZone& z : e.zones) {
        const char* fill = z.kind == ZoneKind::Protection ? "hatch-psz" : z.kind == ZoneKind::BlockedSurface ? "hatch-psf" : "hatch-sz";
        os << " <polygon class=\"zone-" << toString(z.kind) << "\" points=\"" << points(z.outline) << "\" fill=\"url(#" << fill
           << ")\" stroke=\"#333\" stroke-width=\"1\"><title>" << toString(z.kind) << " (line " << z.line << ")</title></polygon>\n";
    }
    os << "</g>\n<g id=\"nail-lines\">\n";
    std::map<int, size_t> unitColour;
    for (const NailLine& l : e.nailLines) unitColour.emplace(l.unit, unitColour.size());
    for (const NailLine& l : e.nailLines) {
        const char* colour = kUnitColours[unitColour[l.unit] % std::size(kUnitColours)];
        os << " <g class=\"nail-line\"><title>NR line " << l.line << ": " << l.layer.name() << ", unit " << l.unit << ", "
           << l.nails.size() << " nails</title>";
        os << "<line x1=\"" << X(l.first.x) << "\" y1=\"" << Y(l.first.y) << "\" x2=\"" << X(l.last.x) << "\" y2=\"" << Y(l.last.y)
           << "\" stroke=\"" << colour << "\" stroke-width=\"1.5\"/>";
        for (const Nail& n : l.nails) os << "<circle cx=\"" << X(n.position.x) << "\" cy=\"" << Y(n.position.y) << "\" r=\"1.6\" fill=\"" << colour << "\"/>";
        os << "<circle class=\"first-nail\" cx=\"" << X(l.first.x) << "\" cy=\"" << Y(l.first.y) << "\" r=\"4\" fill=\"none\" stroke=\""
           << colour << "\" stroke-width=\"1.5\"/></g>\n";
    }
    os << "</g>\n";
    for (const ElementPhase& p : in.work.phases)
        if (!p.layer)
            for (const FramingJoint& j : p.joints)
                os << "<rect class=\"joint\" x=\"" << X(j.position.x) - 3 << "\" y=\"" << Y(j.position.y) - 3
                   << "\" width=\"6\" height=\"6\" fill=\"#333\"><title>framing joint, " << j.demandNails << " nails</title></rect>\n";
    // Legend.
    double ly = h * scale + 2 * kMargin + 10;
    os << "<text x=\"" << kMargin << "\" y=\"" << ly << "\" font-weight=\"bold\">" << escapeMarkup(e.name.empty() ? e.file : e.name)
       << " — " << mm(e.length) << " x " << mm(e.width) << " mm, " << e.nailLines.size() << " nail lines, " << in.work.nails()
       << " nails to set</text>\n";
    ly += 20;
    double lx = kMargin;
    for (size_t li = 0; li < layers.size(); ++li) {
        const char* colour = kLayerColours[li % std::size(kLayerColours)];
        os << "<rect x=\"" << lx << "\" y=\"" << ly - 10 << "\" width=\"14\" height=\"10\" fill=\"" << colour << "\" fill-opacity=\"0.3\" stroke=\""
           << colour << "\"/><text x=\"" << lx + 18 << "\" y=\"" << ly << "\">" << layers[li].name() << "</text>\n";
        lx += 70;
    }
    for (const auto& [unit, index] : unitColour) {
        const char* colour = kUnitColours[index % std::size(kUnitColours)];
        os << "<line x1=\"" << lx << "\" y1=\"" << ly - 5 << "\" x2=\"" << lx + 14 << "\" y2=\"" << ly - 5 << "\" stroke=\"" << colour
           << "\" stroke-width=\"2\"/><text x=\"" << lx + 18 << "\" y=\"" << ly << "\">unit " << unit << "</text>\n";
        lx += 70;
    }
    ly += 22;
    os << "<circle cx=\"" << kMargin + 6 << "\" cy=\"" << ly - 4 << "\" r=\"4\" fill=\"none\" stroke=\"#333\"/><text x=\"" << kMargin + 18
       << "\" y=\"" << ly << "\">first nail of a line</text>\n";
    os << "<rect x=\"" << kMargin + 160 << "\" y=\"" << ly - 10 << "\" width=\"14\" height=\"10\" fill=\"url(#hatch-psz)\" stroke=\"#333\"/><text x=\""
       << kMargin + 178 << "\" y=\"" << ly << "\">protection zone (PSZ)</text>\n";
    os << "<rect x=\"" << kMargin + 340 << "\" y=\"" << ly - 10 << "\" width=\"14\" height=\"10\" fill=\"url(#hatch-psf)\" stroke=\"#333\"/><text x=\""
       << kMargin + 358 << "\" y=\"" << ly << "\">blocked surface (PSF)</text>\n";
    os << "<rect x=\"" << kMargin + 520 << "\" y=\"" << ly - 10 << "\" width=\"14\" height=\"10\" fill=\"url(#hatch-sz)\" stroke=\"#333\"/><text x=\""
       << kMargin + 538 << "\" y=\"" << ly << "\">blocked plate (SZ)</text>\n";
    os << "<rect x=\"" << kMargin + 690 << "\" y=\"" << ly - 9 << "\" width=\"6\" height=\"6\" fill=\"#333\"/><text x=\"" << kMargin + 702
       << "\" y=\"" << ly << "\">framing joint</text>\n";
    os << "</svg>\n";
    return os.str();
}

void writeElementFiles(const InspectedElement& inspected, const std::filesystem::path& folder) {
    writeFileSetAtomically(folder, {{"element.svg", elementSvg(inspected)}, {"element.json", elementJsonText(inspected)}}, "element.json");
}

}  // namespace gantryplan
