#pragma once
// Where a continued plan begins (docs/replanning.md): the tool is somewhere in the workcell, not
// at the storage, with some nails left in its magazine. The first tour of a solution starts
// there with that magazine and ends at the storage like every other tour; it may deliver nothing
// (straight back to refill). Travel from the start is one way: nothing ever returns to it, so
// only the costs from it to every node are needed.
#include <optional>
#include <vector>

#include "gantryplan/core/Point3.h"

namespace gantryplan {

struct StartState {
    int magazineNails = 0;
    std::vector<double> costToNodeMetres;  // node 0 (storage), 1..n (tasks)
    // Where the start lies, in the instance's coordinates (models that read coordinates need it).
    std::optional<Point3> position;
};

}  // namespace gantryplan
