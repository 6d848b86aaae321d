#pragma once
// The instance file format: schema "gantryplan.instance", version 1 (docs/formats.md).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

inline constexpr const char* kInstanceSchema = "gantryplan.instance";
inline constexpr int kInstanceSchemaVersion = 1;

nlohmann::json instanceToJson(const Instance& instance);
// `file` names the source in error messages.
Instance instanceFromJson(const nlohmann::json& document, const std::string& file);

void writeInstanceFile(const std::filesystem::path& path, const Instance& instance);
// Reads a gantryplan JSON instance, a DIMACS SDVRP `.sd` or a TSPLIB/VRPLIB `.vrp` file, by extension.
Instance readInstanceFile(const std::filesystem::path& path);

}  // namespace gantryplan
