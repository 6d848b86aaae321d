#pragma once
// What `gantryplan inspect` shows of an element (docs/elements.md "Inspecting an element"): a
// summary a person checks against their CAD, element.json (schema "gantryplan.element" v1) and a
// plan-view element.svg (members, boards per layer, nail lines with their first nail marked,
// zones hatched).
#include <filesystem>
#include <string>

#include "gantryplan/environments/Element.h"
#include "gantryplan/environments/ElementWork.h"
#include "gantryplan/pipeline/Machine.h"

namespace gantryplan {

// An element read from a WUP file for `machine`: its nail lines filled by the machine's rule,
// every unit code checked against the machine's units, and its work phase by phase.
struct InspectedElement {
    Element element;
    ElementWork work;
};
InspectedElement inspectElementFile(const std::filesystem::path& wup, const Machine& machine);

ElementWorkRules workRules(const Machine& machine);

std::string elementSummary(const InspectedElement& inspected);  // lines for a terminal
std::string elementJsonText(const InspectedElement& inspected);
std::string elementSvg(const InspectedElement& inspected);
// element.json and element.svg into `folder`, written as one set (core/AtomicFile.h).
void writeElementFiles(const InspectedElement& inspected, const std::filesystem::path& folder);

}  // namespace gantryplan
