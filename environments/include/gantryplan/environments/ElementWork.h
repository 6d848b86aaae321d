#pragma once
// What a bridge does to an element, phase by phase (docs/elements.md "From element to work"): the
// frame's joints first (where the machine nails framing), then each board layer as it is laid, in
// the order Element::layers() gives; blocked surfaces (PSF) and blocked plate zones (SZ) take their
// nails out, protection zones (PSZ) and whatever stands proud of the work plane are obstacles.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/environments/Element.h"
#include "gantryplan/environments/WallFrameGenerator.h"

namespace gantryplan {

// A stud end nailed through the plate it stands on, or a cross member's end through a stud: the
// joints the frame generators make (environments/Frame.h), found where the members touch.
struct FramingJoint {
    Point3 position;  // on the frame's top face
    int demandNails = 0;
    std::array<int, 2> members{-1, -1};  // the member nailed through, the one nailed into
};

// A solid in the phase's frame: z = 0 is the work plane, z up away from the table (an outside
// layer's phase has the element turned over). A protection zone reaches from the work plane up
// through any travel height: the machine does not cross it.
struct PhaseObstacle {
    Polygon outline;
    double zMin = 0, zMax = 0;
    bool protectionZone = false;
    std::string label;  // "QS line 12", "PSZ line 40", ...
};

struct ElementPhase {
    std::string name;                  // "frame", "PLI1", ...
    std::optional<LayerId> layer;      // none for the frame
    double workPlane = 0;              // element z of the nail heads (the frame's face on the side up for the frame)
    bool turned = false;               // the element lies outside up (its outside layers)
    std::vector<FramingJoint> joints;  // the frame phase's work
    std::vector<NailLine> lines;       // a layer's work, with the nails of blocked zones taken out
    int nailsBlocked = 0;              // nails (or joint nails) taken out by PSF / SZ
    std::vector<PhaseObstacle> obstacles;
    int nails() const;
};

struct ElementWorkRules {
    bool nailsFraming = true;  // the machine nails the frame's joints (machine file "nails_framing")
    WallNailing nailing;       // the generators' schedule: studToPlate and nogginToStud nails a joint
};

struct ElementWork {
    std::vector<ElementPhase> phases;
    int nails() const;
    int nailsBlocked() const;
};

// InputError naming the element when it asks for more than 2e8 tests of touching members or of
// nails in zones (a hostile file; real elements ask for a few thousand).
ElementWork elementWork(const Element& element, const ElementWorkRules& rules = {});

}  // namespace gantryplan
