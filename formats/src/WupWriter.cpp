#include "gantryplan/formats/WupWriter.h"

#include <cmath>
#include <sstream>

#include "Millimetres.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {

// A name as WUP allows it: no ';' or ',' (they end a parameter).
std::string clean(std::string name) {
    for (char& c : name)
        if (c == ';' || c == ',' || c == '\n' || c == '\r') c = '_';
    return name;
}

// The outline without its closing point, if the file's form repeated it.
Polygon openOutline(const Polygon& p) {
    Polygon out = p;
    if (out.size() >= 2 && std::abs(out.front().x - out.back().x) < 1e-12 && std::abs(out.front().y - out.back().y) < 1e-12)
        out.pop_back();
    return out;
}

// Whether the outline is the axis-aligned rectangle of its bounds, corner order as the reader makes it.
bool isRectangle(const Polygon& outline) {
    const Polygon p = openOutline(outline);
    if (p.size() != 4) return false;
    const PlanBox b = boundsOf(p);
    const Point3 corners[4] = {{b.minX, b.minY, 0}, {b.maxX, b.minY, 0}, {b.maxX, b.maxY, 0}, {b.minX, b.maxY, 0}};
    for (int i = 0; i < 4; ++i)
        if (p[i].x != corners[i].x || p[i].y != corners[i].y) return false;
    return true;
}

// `code` >= 0: the control code its first point carries (a zone's).
void writeOutline(std::ostringstream& os, const Polygon& outline, int code = -1) {
    Polygon p = openOutline(outline);
    p.push_back(p.front());
    for (size_t k = 0; k < p.size(); ++k)
        os << "PP " << millimetres(p[k].x) << "," << millimetres(p[k].y) << (k == 0 && code >= 0 ? ",0," + std::to_string(code) : "") << ";\n";
}

void writeZones(std::ostringstream& os, const Element& e, bool onLayer, const LayerId& layer, int member) {
    for (const ElementZone& z : e.zones) {
        if (z.onLayer != onLayer || (onLayer && !(z.layer == layer)) || (!onLayer && z.member != member)) continue;
        if (z.kind == ZoneKind::BlockedPlate) {
            const PlanBox zone = boundsOf(z.outline);
            const bool alongY = e.members[member].kind == ElementMemberKind::Stud;
            os << "SZ " << millimetres(alongY ? zone.minY : zone.minX) << "," << millimetres(alongY ? zone.maxY - zone.minY : zone.maxX - zone.minX) << ";\n";
            continue;
        }
        os << (z.kind == ZoneKind::Protection ? "PSZ" : "PSF") << ";\n";
        writeOutline(os, z.outline, z.code);
    }
}

}  // namespace

std::string writeWupText(const Element& e) {
    std::ostringstream os;
    os << "VERSION 3.4;\n";
    os << "TXT written by gantryplan;\n";
    if (!e.order.empty()) os << "ANR " << clean(e.order) << ";\n";
    os << "ELB " << clean(e.type.empty() ? "WAND" : e.type) << ";\n";
    if (!e.name.empty()) os << "ELN " << clean(e.name) << ";\n";
    os << "ELA " << (e.viewedFrom == ElementSide::Inside ? "INNEN" : "AUSSEN") << ";\n";
    os << "ELM " << millimetres(e.length) << "," << millimetres(e.width) << "," << millimetres(e.thickness) << "," << e.quantity << ";\n";
    os << "CAD gantryplan;\n";
    writeZones(os, e, false, {}, -1);
    for (size_t i = 0; i < e.members.size(); ++i) {
        const ElementMember& m = e.members[i];
        const PlanBox b = boundsOf(m.outline);
        const std::string rest = std::to_string(m.material) + "," + clean(m.name);
        const std::string height = millimetres(m.zMax - m.zMin);
        const bool rectangle = isRectangle(m.outline);
        if (m.kind == ElementMemberKind::Unprocessed || m.kind == ElementMemberKind::Part || !rectangle) {
            os << (m.kind == ElementMemberKind::Unprocessed ? "RT " : "BTn ") << millimetres(b.maxX - b.minX) << "," << millimetres(b.maxY - b.minY) << ","
               << height << "," << millimetres(b.minX) << "," << millimetres(b.minY) << "," << millimetres(m.zMin) << "," << rest << ";\n";
            if (!rectangle) writeOutline(os, m.outline);
        } else if (m.kind == ElementMemberKind::Stud) {
            os << "QS " << millimetres(b.maxY - b.minY) << "," << millimetres(b.maxX - b.minX) << "," << height << "," << millimetres(b.minX) << "," << millimetres(b.minY)
               << "," << rest << "," << millimetres(m.zMin) << ";\n";
        } else {
            const char* keyword = m.kind == ElementMemberKind::BottomPlate ? "UG"
                                  : m.kind == ElementMemberKind::TopPlate  ? "OG"
                                  : m.kind == ElementMemberKind::BuiltIn   ? "EBT"
                                                                           : "LS";
            os << keyword << " " << millimetres(b.maxX - b.minX) << "," << millimetres(b.maxY - b.minY) << "," << height << "," << millimetres(b.minX) << ","
               << millimetres(b.minY) << "," << rest << "," << millimetres(m.zMin) << ";\n";
        }
        for (const auto& [name, value] : m.properties) os << "PROPERTY " << clean(name) << ",\"" << clean(value) << "\";\n";
        writeZones(os, e, false, {}, static_cast<int>(i));
    }
    auto writeLines = [&](const LayerId& layer) {
        for (const NailLine& l : e.nailLines) {
            if (!(l.layer == layer)) continue;
            os << "NR " << millimetres(l.first.x) << "," << millimetres(l.first.y) << "," << millimetres(l.last.x) << "," << millimetres(l.last.y) << "," << millimetres(l.spacing)
               << "," << l.unit << ";\n";
            for (const NailPatternPoint& q : l.pattern) os << "NBR " << millimetres(q.dx) << "," << millimetres(q.dy) << "," << q.unit << ";\n";
        }
    };
    auto hasBoard = [&](const LayerId& layer) {
        for (const ElementBoard& b : e.boards)
            if (b.layer == layer) return true;
        return false;
    };
    // Nail lines of the frame itself (PLI0 without boards) stand before any board: the reader
    // gives the lines outside a board layer to the frame.
    const LayerId frameLayer{ElementSide::Inside, 0};
    if (!hasBoard(frameLayer)) writeLines(frameLayer);
    for (const LayerId& layer : e.layers()) {
        if (!hasBoard(layer)) {
            if (layer == frameLayer) continue;
            throw InternalError("writeWupText: layer " + layer.name() + " has nail lines or zones but no board to open it");
        }
        for (const ElementBoard& b : e.boards) {
            if (!(b.layer == layer)) continue;
            const PlanBox box = boundsOf(b.outline);
            os << layer.name() << " " << millimetres(box.maxX - box.minX) << "," << millimetres(box.maxY - box.minY) << "," << millimetres(b.thickness) << ","
               << millimetres(box.minX) << "," << millimetres(box.minY) << "," << b.material << "," << clean(b.name) << "," << millimetres(b.z) << ";\n";
            writeOutline(os, b.outline);
        }
        writeLines(layer);
        writeZones(os, e, true, layer, -1);
    }
    return os.str();
}

void writeWupFile(const std::filesystem::path& path, const Element& element) { writeFileAtomically(path, writeWupText(element)); }

}  // namespace gantryplan
