#pragma once
// Where gantryplan finds its shipped data (trained policies, scenarios): $GANTRYPLAN_DATA_DIR
// when set, else the data folder installed beside this library (PREFIX/share/gantryplan for a
// library in PREFIX/lib; the build tree mirrors that layout). Never a source path baked in.
#include <filesystem>
#include <string>
#include <vector>

namespace gantryplan {

std::filesystem::path dataDirectory();
// dataDirectory()/models/NAME, dataDirectory()/scenarios/NAME and dataDirectory()/machines/NAME.
std::filesystem::path shippedModel(const std::string& fileName);
// This build's version (CMake's project version), as plan files, `--version` and Python give it.
std::string gantryplanVersion();
std::filesystem::path shippedScenario(const std::string& fileName);
std::filesystem::path shippedMachine(const std::string& fileName);

// The policy the `policy*` solvers read by default: $GANTRYPLAN_POLICY, else the paper model.
std::filesystem::path defaultPolicyFile();
// The policy for path-cost matrices: $GANTRYPLAN_POLICY, else the path-aware model when
// shipped, else the paper model.
std::filesystem::path defaultPathAwarePolicyFile();
// The policies that decode the regions of large frames (region decoding, docs/policy.md) for the
// policy `model`, each region keeping the shortest tours: the shipped regions models
// (regions.pt, then regions-cluttered.pt, regions-walls.pt and regions-floors.pt where installed) when `model` is a shipped model
// (models/*.pt; and neither $GANTRYPLAN_POLICY is set nor regions.pt missing), else `model` itself.
std::vector<std::filesystem::path> regionPolicyFilesFor(const std::filesystem::path& model);
// The main job's default workcell (a shipped cluttered scenario).
std::filesystem::path defaultScenarioFile();
// The machine file planning commands read when none is named (machines/default.json).
std::filesystem::path defaultMachineFile();

}  // namespace gantryplan
