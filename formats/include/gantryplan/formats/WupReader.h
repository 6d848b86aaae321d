#pragma once
// Reads WEINMANN's WUP interface files (versions 2.x to 3.8, as CAD/CAM systems export them) into
// an Element (environments/Element.h). Which keywords are read, which are counted and how an
// element maps to layers and zones: docs/elements.md. Bad input is one InputError line,
// "file:line: KEYWORD: parameter N (name): what is wrong"; a keyword the reader does not know is a
// warning (one per keyword, with its first line), never an error.
#include <cstddef>
#include <filesystem>
#include <string>

#include "gantryplan/environments/Element.h"

namespace gantryplan {

// What one WUP file may ask for (docs/formats.md "Bounds").
struct WupBounds {
    static constexpr std::uintmax_t maxFileBytes = std::uintmax_t{64} << 20;  // 64 MiB
    static constexpr size_t maxStatements = 200000;
    static constexpr size_t maxLineCharacters = 100000;
    static constexpr double maxCoordinateMm = 1e6;  // 1 km: every length and coordinate
    static constexpr double minSpacingMm = 1.0;     // a nail line's spacing, when it has a length
    static constexpr size_t maxNails = 1000000;     // all nail lines of a file together
    static constexpr size_t maxPolygonPoints = 100000;
    static constexpr int maxModuleDepth = 8;
};

struct WupReadOptions {
    NailSpacingRule nailSpacing = NailSpacingRule::Exact;  // the machine's "nail_spacing"
};

// `bytes` in any encoding real files use: ASCII, Latin-1, UTF-8 (with or without BOM), UTF-16LE
// (with or without BOM) or UTF-16BE (with or without BOM); CR/LF, LF or CR. `file` names it in
// messages.
Element parseWup(const std::string& bytes, const std::string& file, const WupReadOptions& options = {});
Element readWupFile(const std::filesystem::path& path, const WupReadOptions& options = {});

// The text of `bytes` as UTF-8 (Latin-1 where it is not valid UTF-8), BOMs removed.
std::string decodeWupText(const std::string& bytes, const std::string& file);

}  // namespace gantryplan
