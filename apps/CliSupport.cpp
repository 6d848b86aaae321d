#include "CliSupport.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "highlevel/CostEvaluator.h"
#include "highlevel/InputError.h"
#include "highlevel/Validator.h"
#include "highlevel/policy/PolicySolver.h"

namespace gantryplan::cli {

void GeneratorOptions::addTo(CLI::App& command) {
    command.add_option("--seed", seed, "batch seed (instance k uses the stream (seed, k))")->capture_default_str();
    command.add_option("--capacity", capacity, "magazine capacity Q, nails")->capture_default_str();
    command.add_option("--demand-draw", demandDraw, "per-instance | per-task (docs/generator.md)")->capture_default_str();
    command.add_option("--frame-placement", framePlacement, "centered | random")->capture_default_str();
    command.add_option("--storage-placement", storagePlacement,
                       "perimeter-outside-span | perimeter-any | side-edges")
        ->capture_default_str();
    command.add_option("--demand-min", demandMin, "smallest standard task demand, nails")->capture_default_str();
    command.add_option("--demand-max", demandMax, "largest standard task demand, nails")->capture_default_str();
}

FloorFrameRules GeneratorOptions::rules() const {
    FloorFrameRules r;
    r.capacityNails = capacity;
    r.demandDraw = parseDemandDraw(demandDraw);
    r.framePlacement = parseFramePlacement(framePlacement);
    r.storagePlacement = parseStoragePlacement(storagePlacement);
    r.demandMin = demandMin;
    r.demandMax = demandMax;
    r.validate();
    return r;
}

void printProgress(const std::string& what, int done, int total) {
    const int width = 30, filled = total ? done * width / total : width;
    std::cerr << "\r" << what << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
              << total << std::flush;
    if (done == total) std::cerr << "\n";
}

std::vector<std::string> splitCommaList(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

std::vector<std::filesystem::path> instanceFiles(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path.string() + ": no such file or folder");
    if (!fs::is_directory(path, ec)) return {path};
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path)) {
        const std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".json" || ext == ".sd" || ext == ".vrp")) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(path.string() + ": folder holds no .json, .sd or .vrp instance");
    return files;
}

SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options) {
    SolveResult result = solver.solve(instance, options);
    if (result.stats.status == SolveStatus::NoSolution) return result;
    const ValidationReport report = validateSolution(instance, result.solution);
    if (!report.valid())
        throw InvalidSolutionError("solver '" + solver.name() + "' returned an invalid solution for '" +
                                   instance.name() + "': " + report.summary());
    result.cost = solutionCost(instance, result.solution);
    return result;
}

SolverRegistry solverRegistryWithPolicy(const std::filesystem::path& modelFile) {
    SolverRegistry r;
    registerBuiltinSolvers(r);
    registerPolicySolvers(r, modelFile);
    return r;
}

const SolverRegistry& solverRegistry() {
    static const SolverRegistry registry = solverRegistryWithPolicy(defaultPolicyFile());
    return registry;
}

std::filesystem::path defaultPolicyFile() {
    if (const char* env = std::getenv("GANTRYPLAN_POLICY")) return env;
    return std::filesystem::path(GANTRYPLAN_MODEL_DIR) / "paper-q100.pt";
}

std::filesystem::path defaultPathAwarePolicyFile() {
    if (std::getenv("GANTRYPLAN_POLICY")) return defaultPolicyFile();
    const auto pathAware = std::filesystem::path(GANTRYPLAN_MODEL_DIR) / "path-aware.pt";
    return std::filesystem::exists(pathAware) ? pathAware : defaultPolicyFile();
}

std::filesystem::path defaultScenarioFile() {
    return std::filesystem::path(GANTRYPLAN_SCENARIO_DIR) / "beams-s123-000.json";
}

int runGuarded(const std::function<int()>& body) {
    try {
        return body();
    } catch (const InputError& e) {
        std::cerr << "gantryplan: error: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {
        std::cerr << "gantryplan: error: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const InvalidSolutionError& e) {
        std::cerr << "gantryplan: error: " << e.what() << "\n";
        return kExitInvalidSolution;
    } catch (const std::exception& e) {
        std::cerr << "gantryplan: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace gantryplan::cli
