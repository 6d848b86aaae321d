#pragma once
// A generated frame (environments/Frame.h) as a CAD element (environments/Element.h), so the
// project's own walls, floors and tables become elements of any size for tests and benchmarks
// (formats/WupWriter.h writes them as WUP files). Members get a timber section, one sheathing layer
// of boards covers each frame, and every member under a board gets a nail line along it
// (docs/elements.md "Generated elements").
#include <string>

#include "gantryplan/environments/Element.h"
#include "gantryplan/environments/Frame.h"

namespace gantryplan {

struct FrameElementRules {
    double memberWidth = 0.045;  // m across the member in plan
    double memberDepth = 0.145;  // m, the frame's thickness
    double boardLength = 1.25;   // m along x (a 1250 x 2500 sheet)
    double boardWidth = 2.5;     // m along y
    double boardThickness = 0.015;
    double nailSpacing = 0.15;   // m along a nail line
    double edgeDistance = 0.02;  // m from a board's edge to a line's first and last nail
    int unit = 10;               // WUP unit code of the nail lines
};

Element elementFromFrame(const Frame& frame, const std::string& name, const FrameElementRules& rules = {});

}  // namespace gantryplan
