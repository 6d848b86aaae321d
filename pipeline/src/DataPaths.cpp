#include "gantryplan/pipeline/DataPaths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

namespace gantryplan {

namespace {
// The file this function's code was loaded from: the shared library (or the program it is linked into).
std::filesystem::path thisBinary() {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&thisBinary), &info) && info.dli_fname) return std::filesystem::path(info.dli_fname);
    return std::filesystem::read_symlink("/proc/self/exe");
}
}  // namespace

std::filesystem::path dataDirectory() {
    if (const char* env = std::getenv("GANTRYPLAN_DATA_DIR"); env && *env) return env;
    // GANTRYPLAN_DATA_FROM_LIBRARY: the data folder relative to the library folder, fixed by the
    // install layout at configure time (e.g. "../share/gantryplan").
    static const std::filesystem::path dir =
        (std::filesystem::absolute(thisBinary()).parent_path() / GANTRYPLAN_DATA_FROM_LIBRARY).lexically_normal();
    return dir;
}

std::string gantryplanVersion() { return GANTRYPLAN_VERSION; }

std::filesystem::path shippedModel(const std::string& fileName) { return dataDirectory() / "models" / fileName; }

std::filesystem::path shippedScenario(const std::string& fileName) { return dataDirectory() / "scenarios" / fileName; }
std::filesystem::path shippedMachine(const std::string& fileName) { return dataDirectory() / "machines" / fileName; }

std::filesystem::path defaultPolicyFile() {
    if (const char* env = std::getenv("GANTRYPLAN_POLICY"); env && *env) return env;
    return shippedModel("paper-q100.pt");
}

std::filesystem::path defaultPathAwarePolicyFile() {
    if (const char* env = std::getenv("GANTRYPLAN_POLICY"); env && *env) return env;
    const auto pathAware = shippedModel("path-aware.pt");
    return std::filesystem::exists(pathAware) ? pathAware : defaultPolicyFile();
}

std::vector<std::filesystem::path> regionPolicyFilesFor(const std::filesystem::path& model) {
    if (const char* env = std::getenv("GANTRYPLAN_POLICY"); env && *env) return {model};
    const auto regions = shippedModel("regions.pt");
    // Every shipped model: none of the others was trained on regions (the general model's greedy
    // decode of them was 124-680 % long at 100-200 tasks: docs/experiments/policy-decoding.md, "Region decoding").
    // The same file however it is spelled (`--model models/general.pt` in a checkout names the
    // shipped file through a relative path and the build's link to the source's models).
    bool shipped = false;
    for (const char* name : {"paper-q100.pt", "path-aware.pt", "broad.pt", "general.pt"}) {
        std::error_code missing;
        shipped = shipped || model == shippedModel(name) || std::filesystem::equivalent(model, shippedModel(name), missing);
    }
    if (!shipped || !std::filesystem::exists(regions)) return {model};
    // The further regions models, where installed: each region keeps the shortest of the models'
    // tours (docs/experiments/policy-decoding.md, "Two regions models", "A third regions model", "A fourth regions model").
    std::vector<std::filesystem::path> files{regions};
    for (const char* name : {"regions-cluttered.pt", "regions-walls.pt", "regions-floors.pt"})
        if (std::filesystem::exists(shippedModel(name))) files.push_back(shippedModel(name));
    return files;
}

std::filesystem::path defaultScenarioFile() { return shippedScenario("beams-s123-000.json"); }
std::filesystem::path defaultMachineFile() { return shippedMachine("default.json"); }

}  // namespace gantryplan
