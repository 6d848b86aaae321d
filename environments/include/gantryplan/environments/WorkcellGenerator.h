#pragma once
// Random workcells by (family, seed, index) around generated frames of any kind and size, the
// paper's floor frame by default (docs/workcells.md).
#include <cstdint>
#include <string>
#include <vector>

#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/Workcell.h"

namespace gantryplan {

enum class WorkcellFamily {
    Open,     // the paper's case: no obstacles
    Columns,  // building columns (full-height) standing in the workspace
    Stacks,   // material stacks and fixtures beside the frame, some lower than the travel height
    Clamps,   // tall clamps / posts at the frame, between the joists (studs)
    Mixed,    // some of each
    Beams,    // cantilevered hold-down arms across the frame at mid-span, above the joists but in the
              // tool's way at travel height: moves between the two header rows detour around their ends
};
std::string toString(WorkcellFamily f);
WorkcellFamily parseWorkcellFamily(const std::string& text);  // throws InputError
std::vector<WorkcellFamily> allWorkcellFamilies();
// Every family's name, joined by `separator` (help texts, error messages).
std::string workcellFamilyNames(const std::string& separator);

struct WorkcellRules {
    FrameRules frame;                                     // the paper's floor frame by default
    double connectionHeight = 0.2;                        // m, top of the joists = nailing plane
    double travelHeight = 0.6;                            // m, tool tip while travelling
    double ceiling = 2.0;                                 // m, top of the workspace
    ToolShape tool;                                       // default box 0.12 x 0.12 x 0.5 m
    double resolution = 0.05;                             // m
    ObstacleGeometry geometry = ObstacleGeometry::Exact;  // how the obstacles are checked
    double clearance = 0.05;                              // m, free margin around the tool at every task and the storage
};

class WorkcellGenerator {
public:
    explicit WorkcellGenerator(WorkcellRules rules = {});
    // Obstacles never touch the tool at a task or the storage, and every task is reachable from
    // the storage at travel height (checked on a 2D grid; redrawn otherwise).
    Workcell generate(WorkcellFamily family, std::uint64_t seed, int index) const;
    // "<family>-s<seed>-<index>" around floor frames, "<family>-<wall|multi>-s..." otherwise.
    static std::string name(WorkcellFamily family, std::uint64_t seed, int index);
    static std::string name(WorkcellFamily family, FrameKind kind, std::uint64_t seed, int index);

private:
    WorkcellRules rules_;
};

}  // namespace gantryplan
