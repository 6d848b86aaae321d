#pragma once
// The solution file format: schema "gantryplan.solution", version 1 (docs/formats.md).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

inline constexpr const char* kSolutionSchema = "gantryplan.solution";
inline constexpr int kSolutionSchemaVersion = 1;

nlohmann::json solutionToJson(const Instance& instance, const SolveResult& result);
// Reads the tours of a solution file (e.g. a warm start); `file` names the source in errors.
Solution solutionFromJson(const nlohmann::json& document, const std::string& file);
Solution readSolutionFile(const std::filesystem::path& path);
// A solution file as the start of a solve of `instance`: refused (InputError naming the file and
// why) when it was written for an instance of another name or is not feasible for this one, so a
// warm start is never silently ignored.
Solution readWarmStartFile(const std::filesystem::path& path, const Instance& instance);
void writeSolutionFile(const std::filesystem::path& path, const Instance& instance, const SolveResult& result);

}  // namespace gantryplan
