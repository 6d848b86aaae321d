#pragma once
// Writes an Element as a WUP 3.4 file (docs/elements.md "Generated elements"), so tests and benchmarks make
// elements of any size from the project's own frames (environments/FrameElement.h). Members are
// written flat (no MODUL), lengths in mm to 3 decimals; reading the text back gives the same
// members, boards, nail lines and zones.
#include <filesystem>
#include <string>

#include "gantryplan/environments/Element.h"

namespace gantryplan {

std::string writeWupText(const Element& element);
void writeWupFile(const std::filesystem::path& path, const Element& element);  // atomically

}  // namespace gantryplan
