#pragma once
// The machine a plan runs on (file schema "gantryplan.machine" v1, docs/elements.md "The machine file"): the table, the axes'
// limits, the travel height, the refill station and the nailing units by their WUP code (magazine, shot, feed, tool, change
// time). The shipped default machine (environments/machines/default.json) holds the values every planning command used before
// machine files existed; `--machine` names another.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/core/Point3.h"
#include "gantryplan/environments/Element.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"

namespace gantryplan {

struct PlanSettings;

struct NailingUnit {
    int code = 10;     // the NR / NBR unit code that asks for it
    std::string name;  // "nailer", "stapler"
    // The defaults a workcell and the stitcher have (one source of the numbers).
    int magazineNails = Workcell{}.capacityNails;       // nails (or staples) a full magazine holds
    double shotSeconds = StitchSettings{}.nailSeconds;  // dwell per shot
    double feedSpeed = 0.2;                             // m/s along a nail line between shots
    bool firesOnTheFly = false;                         // shoots while moving along a line at the feed speed
    ToolShape tool;                                     // the unit's collision shape about its tip
    Point3 offset;                                      // its tip from the bridge's reference point, m
    double changeSeconds = 4.0;                         // to make this unit the active one
};

struct Machine {
    std::string name = "default";
    std::filesystem::path file;                     // where it was read from ("" for the built-in one)
    Point3 tableMin{0, 0, 0}, tableMax{14, 6, 2};   // the tool tip's reach, m
    Point3 elementOrigin{1, 1, 0};                  // where an element's origin lies on the table
    double travelHeight = Workcell{}.travelHeight;  // above the table top (an element's underside)
    Point3 maxVelocity = AxisLimits{}.maxVelocity, maxAcceleration = AxisLimits{}.maxAcceleration;
    double approachSpeed = StitchSettings{}.approachSpeed, approachStandoff = StitchSettings{}.approachStandoff;
    Point3 refillStation{0.5, 0.5, 0};  // where magazines are refilled
    double refillSeconds = StitchSettings{}.refillSeconds;
    NailSpacingRule nailSpacing = NailSpacingRule::Exact;
    bool nailsFraming = true;         // the machine nails the frame's joints itself
    std::optional<double> clearance;  // m the tool keeps from obstacles ("clearance_m"); none: the plan's default
    std::vector<NailingUnit> units;   // at least one; the first is the default

    const NailingUnit* unit(int code) const;  // nullptr when the machine has none of that code
    std::string unitCodes() const;            // "10, 20"
    std::string describe() const;             // the file, or "the default machine"
    void validate() const;                    // InputError naming the file and field
};

// The built-in default machine, equal to the shipped environments/machines/default.json: the
// code's defaults and two units, a nailer (10) and a stapler (20), the codes cadwork exports use.
Machine defaultMachine();
Machine readMachineFile(const std::filesystem::path& path);  // InputError naming file and field
std::string machineToJsonText(const Machine& machine);

// Puts the machine into a workcell plan: the first unit's tool and magazine, the travel height,
// the axes' limits, approach, shot and refill times. The workcell's own workspace, storage and
// obstacles stand (a workcell file is the cell as built).
void applyMachine(const Machine& machine, Workcell& workcell, PlanSettings& settings);

// InputError "file:line: NR: unit 20 is not a unit of the default machine (units: 10)" for the
// first nail line (or pattern nail) that asks for a unit the machine lacks.
void requireUnits(const Machine& machine, const Element& element);

}  // namespace gantryplan
