#pragma once
// A prefabricated timber element as the plant's CAD/CAM system describes it (a WUP file,
// formats/WupReader.h; docs/elements.md): its members as solids, its boards layer by layer, the
// nail lines of each layer with their nails, the zones the machine keeps out of, and the processing
// gantryplan reads but does not plan. Metres, in the element's frame: origin at the bottom-left
// corner of the frame, x and y in the plane of the element, z up out of its inside face (boards of
// the inside layers lie at z > 0 on top of the frame, boards of the outside layers at z < 0).
#include <map>
#include <string>
#include <vector>

#include "gantryplan/core/Point3.h"

namespace gantryplan {

// A closed polygon in the element plane (x, y; z unused), its last point joined to its first.
using Polygon = std::vector<Point3>;
bool containsPoint(const Polygon& polygon, double x, double y);  // boundary counts as inside
double polygonArea(const Polygon& polygon);                      // unsigned, m^2

struct PlanBox {  // an axis-aligned box in the element plane
    double minX = 0, minY = 0, maxX = 0, maxY = 0;
    bool empty() const { return maxX < minX || maxY < minY; }
    void add(double x, double y);
    void add(const PlanBox& other);
};
PlanBox boundsOf(const Polygon& polygon);

// Which board layer: the frame (number 0 on either side holds boards inside the frame layer), or
// the n-th layer on the inside (PLI n) or the outside (PLA n) of the frame.
enum class ElementSide { Inside, Outside };
struct LayerId {
    ElementSide side = ElementSide::Inside;
    int number = 0;            // 0..10
    std::string name() const;  // "PLI1", "PLA2", ...
    bool operator<(const LayerId& o) const { return side != o.side ? side < o.side : number < o.number; }
    bool operator==(const LayerId& o) const { return side == o.side && number == o.number; }
};

enum class ElementMemberKind {
    BottomPlate,   // UG
    TopPlate,      // OG
    Stud,          // QS: runs along y
    Longitudinal,  // LS: runs along x (noggins, headers, sills, blocking)
    Part,          // BT4, BT6, BTn: a member given by its corner points or outline
    BuiltIn,       // EBT: a built-in part (a box, a lintel)
    Unprocessed,   // RT: the raw part others are cut from; read, never an obstacle
};
std::string toString(ElementMemberKind kind);

struct ElementMember;
// The frame's members: what boards are laid on and what framing joints join (built-in parts
// and raw parts are not).
bool isFrameMember(const ElementMember& member);

struct ElementMember {
    ElementMemberKind kind = ElementMemberKind::Stud;
    std::string keyword;  // as written: UG, QS, BT4, ...
    std::string name;     // the CAD's name of the part
    int material = 0;     // WUP material index
    Polygon outline;      // plan footprint
    double zMin = 0, zMax = 0;
    std::string module;                             // the MODUL it was given in, or ""
    std::map<std::string, std::string> properties;  // PROPERTY n,w
    int line = 0;                                   // where it was read (0: made in memory)
};

struct ElementBoard {
    LayerId layer;
    std::string name;
    int material = 0;
    Polygon outline;
    double thickness = 0;  // m
    double z = 0;          // its lowest face, as WUP gives it (inside layers above the frame, outside below z = 0)
    int line = 0;
};

struct Nail {
    Point3 position;  // on the layer's nailing face (z)
    int unit = 0;     // the WUP code of the nailing or stapling unit that sets it
};

// How a nail line whose length is not a multiple of its spacing is filled (machine file
// "nail_spacing"; docs/elements.md "Nail lines"): Exact puts nails exactly `spacing` apart from the
// first nail and the last gap falls short (spacing before end point, as WUP 3.8 rules); AtMost puts
// the fewest equally spaced nails no more than `spacing` apart from the first to the last point.
enum class NailSpacingRule { Exact, AtMost };
std::string toString(NailSpacingRule rule);

struct NailPatternPoint {  // NBR: one more nail beside every nail of its line
    double dx = 0, dy = 0;
    int unit = 0;
};

// NR: nails from `first` to `last` at `spacing`, set by `unit`, and NBR's pattern beside each.
struct NailLine {
    LayerId layer;
    Point3 first, last;  // z = the layer's nailing face
    double spacing = 0;  // m; 0 for a single nail (first == last)
    int unit = 0;
    std::vector<NailPatternPoint> pattern;
    std::vector<Nail> nails;  // in order from first to last, pattern nails after each
    int line = 0;
    double length() const;
};
// The line's nail positions along it (without the pattern), by `rule`.
std::vector<Point3> nailPositions(const Point3& first, const Point3& last, double spacing, NailSpacingRule rule);
// How many positions nailPositions gives, computed without making them (a reader's bound).
double nailCount(double length, double spacing, NailSpacingRule rule);

enum class ZoneKind {
    Protection,      // PSZ: the machine does not cross it (a flush box, a protruding part)
    BlockedSurface,  // PSF: no nailing or stapling inside (code 0; other codes block other work)
    BlockedPlate,    // SZ: a stretch of a plate that is not nailed
};
std::string toString(ZoneKind kind);

struct ElementZone {
    ZoneKind kind = ZoneKind::Protection;
    Polygon outline;
    // The control code of its first point: for a PSF what is kept off the surface (0 fixtures and
    // attachments: no nails; 1 gluing, 2 plastering or cleaning, 3 an application line: nails may go).
    int code = 0;
    bool onLayer = true;  // given for a board layer (`layer`), or for a member (`member`)
    LayerId layer;
    int member = -1;
    int line = 0;
};

// A keyword the reader understood but gantryplan does not plan (milling, drilling, labels, ...),
// or did not know at all: how often and where first.
struct KeywordCount {
    int count = 0;
    int firstLine = 0;
};

struct Element {
    std::string file;                              // where it was read from, for messages; "" when made in memory
    std::string version;                           // VERSION
    std::string type;                              // ELB: WAND, DECKE, DACH, ...
    std::string name;                              // ELN
    std::string order;                             // ANR
    std::string cad;                               // CAD and CADRELEASE, as written
    ElementSide viewedFrom = ElementSide::Inside;  // ELA: the side that faces up on the table first
    double length = 0, width = 0, thickness = 0;   // ELM: x, y, z extent, m
    int quantity = 1;
    std::vector<ElementMember> members;
    std::vector<ElementBoard> boards;
    std::vector<NailLine> nailLines;
    std::vector<ElementZone> zones;
    std::map<std::string, KeywordCount> unplanned;  // read and counted, not planned
    std::map<std::string, KeywordCount> unknown;    // not WUP keywords this reader knows
    std::vector<std::string> warnings;              // one line each, "file:line: ..."

    // The layers that hold boards or nail lines, in the order they are laid on the table (docs/
    // elements.md "Layers"): the side viewed from first, inner layers first, then the other side.
    std::vector<LayerId> layers() const;
    double frameTop() const;     // the highest z of the frame's members, not built-in or raw parts (0 without)
    double frameBottom() const;  // the lowest
    // The nailing face of a layer: where its nail heads sit, its boards' outer face (the thickest
    // board's), or the frame's face on its side for a layer without boards.
    double nailingFace(const LayerId& layer) const;
    int nailCount() const;
    PlanBox extent() const;  // ELM's box, grown by every member and board
};

}  // namespace gantryplan
