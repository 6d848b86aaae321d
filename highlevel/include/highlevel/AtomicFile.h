#pragma once
#include <filesystem>
#include <string>

namespace gantryplan {

// Writes `content` to a temporary file beside `path`, then renames it over `path`, so readers
// never see a half-written file. Creates missing parent folders. Throws InputError on failure.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

// Whole file as a string; throws InputError naming the file when it cannot be read.
std::string readTextFile(const std::filesystem::path& path);

}  // namespace gantryplan
