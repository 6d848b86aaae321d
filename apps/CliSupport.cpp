#include "CliSupport.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <tuple>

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

void FrameOptions::addTo(CLI::App& command) {
    const std::string floorGroup = "Floor frames (--frame floor, and the floor frames of --frame multi)";
    const std::string wallGroup = "Wall panels (--frame wall, and the walls of --frame multi)";
    const std::string multiGroup = "Several frames on one table (--frame multi)";
    command.add_option("--frame", frame, "floor (the paper's §4.1 frame by default) | wall | multi")->capture_default_str();
    command.add_option("--tasks", tasks,
                       "target task count: picks --joists/--blocking-rows (floor), --wall-length/--openings/--noggin-rows "
                       "(wall), --frames unless given and each frame's size (multi); 0 = off")
        ->capture_default_str();
    command.add_option("--joists", joists, "cross joists, 2..40")->capture_default_str()->group(floorGroup);
    command.add_option("--joist-spacing", joistSpacing, "centre-to-centre spacing, m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->group(floorGroup);
    command.add_option("--joist-length", joistLength, "joist length (the span between the header joists), m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->group(floorGroup);
    command.add_option("--strong-joists", strongJoists, "joists with strengthened ends: ends-middle | ends | none")
        ->capture_default_str()->group(floorGroup);
    command.add_flag("--doubled-strong", doubledStrongJoists, "every strong joist is two plies nailed together")->group(floorGroup);
    command.add_option("--blocking-rows", blockingRows, "rows of blocking between the joists along the span, 0..6")
        ->capture_default_str()->group(floorGroup);
    command.add_option("--wall-length", wallLength, "panel length along the plates, m: MIN MAX or one value (at most 20)")
        ->expected(1, 2)->capture_default_str()->group(wallGroup);
    command.add_option("--wall-height", wallHeight, "panel height, plates included, m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->group(wallGroup);
    command.add_option("--stud-spacing", studSpacing, "stud spacing on centre, m (0.4 or 0.6 in practice)")
        ->capture_default_str()->group(wallGroup);
    command.add_option("--openings", openings, "door and window openings per panel, 0..12")->capture_default_str()->group(wallGroup);
    command.add_option("--door-share", doorShare, "probability that an opening is a door")->capture_default_str()->group(wallGroup);
    command.add_flag("--double-top-plate", doubledTopPlate, "a cap plate on the top plate")->group(wallGroup);
    command.add_option("--noggin-rows", nogginRows, "rows of noggins between the studs, 0..4")->capture_default_str()->group(wallGroup);
    command.add_option("--frames", frames, "frames per table, 2..4: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->group(multiGroup);
    command.add_option("--multi-kinds", multiKinds, "mixed (each frame floor or wall) | floor | wall")
        ->capture_default_str()->group(multiGroup);
    command.add_option("--frame-gap", frameGap, "gap between neighbouring frames, m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->group(multiGroup);
    command.add_option("--workspace", workspace,
                       "auto (the paper's 4-8 x 2-6 m while the frame fits it, else margin) | ranges | margin")
        ->capture_default_str();
    command.add_option("--workspace-margin", workspaceMargin, "free floor around the frames per side, m (margin sizing): MIN MAX or one value")
        ->expected(1, 2)->capture_default_str();
}

namespace {
// One value: a fixed size; two: a range.
template <typename T>
std::pair<T, T> rangeOf(const std::vector<T>& values, const std::string& option) {
    if (values.empty() || values.size() > 2) throw std::invalid_argument(option + " takes one or two values");
    return {values.front(), values.back()};
}
}  // namespace

SizedFrameRules FrameOptions::rules(const GeneratorOptions& generator) const {
    FrameRules r(generator.rules());
    r.kind = parseFrameKind(frame);
    WorkspaceRules workspaceRules;
    workspaceRules.sizing = parseWorkspaceSizing(workspace);
    std::tie(workspaceRules.marginMin, workspaceRules.marginMax) = rangeOf(workspaceMargin, "--workspace-margin");
    workspaceRules.framePlacement = r.floor.framePlacement;
    workspaceRules.storagePlacement = r.floor.storagePlacement;

    FloorFrameRules& floor = r.floor;
    floor.crossJoists = joists;
    std::tie(floor.spacingMin, floor.spacingMax) = rangeOf(joistSpacing, "--joist-spacing");
    std::tie(floor.joistLengthMin, floor.joistLengthMax) = rangeOf(joistLength, "--joist-length");
    floor.strongJoists = parseStrongJoists(strongJoists);
    floor.doubledStrongJoists = doubledStrongJoists;
    floor.blockingRows = blockingRows;
    floor.workspaceSizing = workspaceRules.sizing;
    floor.workspaceMarginMin = workspaceRules.marginMin;
    floor.workspaceMarginMax = workspaceRules.marginMax;

    WallFrameRules& wall = r.wall;
    std::tie(wall.lengthMin, wall.lengthMax) = rangeOf(wallLength, "--wall-length");
    std::tie(wall.heightMin, wall.heightMax) = rangeOf(wallHeight, "--wall-height");
    wall.studSpacing = studSpacing;
    wall.openings = openings;
    wall.doorShare = doorShare;
    wall.doubledTopPlate = doubledTopPlate;
    wall.nogginRows = nogginRows;
    wall.workspace = workspaceRules;
    wall.capacityNails = r.floor.capacityNails;

    MultiFrameRules& multi = r.multi;
    std::tie(multi.framesMin, multi.framesMax) = rangeOf(frames, "--frames");
    multi.kinds = parseMultiFrameKinds(multiKinds);
    std::tie(multi.gapMin, multi.gapMax) = rangeOf(frameGap, "--frame-gap");
    multi.workspace = workspaceRules;
    multi.capacityNails = r.floor.capacityNails;

    if (tasks != 0) return sizeForTaskCount(r, tasks);
    r.validate();
    return SizedFrameRules{r, 0.0, ""};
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
