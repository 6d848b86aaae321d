#include "formats/WupWriter.h"

#include <cmath>
#include <sstream>

#include "core/AtomicFile.h"
#include "core/Error.h"

namespace gantryplan {

namespace {

std::string mm(double metres) {
    const double v = std::round(metres * 1e6) / 1e3;  // mm to 3 decimals, as WUP allows
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(3);
    os << (v == 0 ? 0.0 : v);
    std::string s = os.str();
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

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
        os << "PP " << mm(p[k].x) << "," << mm(p[k].y) << (k == 0 && code >= 0 ? ",0," + std::to_string(code) : "") << ";\n";
}

void writeZones(std::ostringstream& os, const Element& e, bool onLayer, const LayerId& layer, int member) {
    for (const ElementZone& z : e.zones) {
        if (z.onLayer != onLayer || (onLayer && !(z.layer == layer)) || (!onLayer && z.member != member)) continue;
        if (z.kind == ZoneKind::BlockedPlate) {
            const PlanBox zone = boundsOf(z.outline);
            const bool alongY = e.members[member].kind == ElementMemberKind::Stud;
            os << "SZ " << mm(alongY ? zone.minY : zone.minX) << "," << mm(alongY ? zone.maxY - zone.minY : zone.maxX - zone.minX) << ";\n";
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
    os << "ELM " << mm(e.length) << "," << mm(e.width) << "," << mm(e.thickness) << "," << e.quantity << ";\n";
    os << "CAD gantryplan;\n";
    writeZones(os, e, false, {}, -1);
    for (size_t i = 0; i < e.members.size(); ++i) {
        const ElementMember& m = e.members[i];
        const PlanBox b = boundsOf(m.outline);
        const std::string rest = std::to_string(m.material) + "," + clean(m.name);
        const std::string height = mm(m.zMax - m.zMin);
        const bool rectangle = isRectangle(m.outline);
        if (m.kind == ElementMemberKind::Unprocessed || m.kind == ElementMemberKind::Part || !rectangle) {
            os << (m.kind == ElementMemberKind::Unprocessed ? "RT " : "BTn ") << mm(b.maxX - b.minX) << "," << mm(b.maxY - b.minY) << ","
               << height << "," << mm(b.minX) << "," << mm(b.minY) << "," << mm(m.zMin) << "," << rest << ";\n";
            if (!rectangle) writeOutline(os, m.outline);
        } else if (m.kind == ElementMemberKind::Stud) {
            os << "QS " << mm(b.maxY - b.minY) << "," << mm(b.maxX - b.minX) << "," << height << "," << mm(b.minX) << "," << mm(b.minY)
               << "," << rest << "," << mm(m.zMin) << ";\n";
        } else {
            const char* keyword = m.kind == ElementMemberKind::BottomPlate ? "UG"
                                  : m.kind == ElementMemberKind::TopPlate  ? "OG"
                                  : m.kind == ElementMemberKind::BuiltIn   ? "EBT"
                                                                           : "LS";
            os << keyword << " " << mm(b.maxX - b.minX) << "," << mm(b.maxY - b.minY) << "," << height << "," << mm(b.minX) << ","
               << mm(b.minY) << "," << rest << "," << mm(m.zMin) << ";\n";
        }
        for (const auto& [name, value] : m.properties) os << "PROPERTY " << clean(name) << ",\"" << clean(value) << "\";\n";
        writeZones(os, e, false, {}, static_cast<int>(i));
    }
    auto writeLines = [&](const LayerId& layer) {
        for (const NailLine& l : e.nailLines) {
            if (!(l.layer == layer)) continue;
            os << "NR " << mm(l.first.x) << "," << mm(l.first.y) << "," << mm(l.last.x) << "," << mm(l.last.y) << "," << mm(l.spacing)
               << "," << l.unit << ";\n";
            for (const NailPatternPoint& q : l.pattern) os << "NBR " << mm(q.dx) << "," << mm(q.dy) << "," << q.unit << ";\n";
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
            os << layer.name() << " " << mm(box.maxX - box.minX) << "," << mm(box.maxY - box.minY) << "," << mm(b.thickness) << ","
               << mm(box.minX) << "," << mm(box.minY) << "," << b.material << "," << clean(b.name) << "," << mm(b.z) << ";\n";
            writeOutline(os, b.outline);
        }
        writeLines(layer);
        writeZones(os, e, true, layer, -1);
    }
    return os.str();
}

void writeWupFile(const std::filesystem::path& path, const Element& element) { writeFileAtomically(path, writeWupText(element)); }

}  // namespace gantryplan
