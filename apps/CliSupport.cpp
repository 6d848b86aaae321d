#include "CliSupport.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <new>
#include <sstream>
#include <tuple>

#include "gantryplan/core/Error.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan::cli {

int exitCodeFor(ErrorCategory category) {
    switch (category) {
        case ErrorCategory::Input: return kExitInput;
        case ErrorCategory::Infeasible: return kExitInfeasible;
        case ErrorCategory::Io: return kExitIo;
        case ErrorCategory::Internal: return kExitInternal;
    }
    return kExitInternal;
}

void GeneratorOptions::addTo(CLI::App& command) {
    command.add_option("--seed", seed, "batch seed (instance k uses the stream (seed, k))")->capture_default_str()->check(seedValue());
    command.add_option("--capacity", capacity, "magazine capacity Q, nails")->capture_default_str()->check(integerIn(1, InstanceBounds::maxCapacityNails));
    command.add_option("--demand-draw", demandDraw, "per-instance | per-task (docs/generator.md)")->capture_default_str();
    command.add_option("--frame-placement", framePlacement, "centered | random")->capture_default_str();
    command.add_option("--storage-placement", storagePlacement,
                       "perimeter-outside-span | perimeter-any | side-edges")
        ->capture_default_str();
    command.add_option("--demand-min", demandMin, "smallest standard task demand, nails")->capture_default_str()->check(integerIn(0, 1000000));
    command.add_option("--demand-max", demandMax, "largest standard task demand, nails")->capture_default_str()->check(integerIn(0, 1000000));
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
        ->capture_default_str()
        ->check(integerIn(0, 1000));
    command.add_option("--joists", joists, "cross joists, 2..40")->capture_default_str()->check(integerIn(2, 40))->group(floorGroup);
    command.add_option("--joist-spacing", joistSpacing, "centre-to-centre spacing, m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->check(numberIn(0.01, 10))->group(floorGroup);
    command.add_option("--joist-length", joistLength, "joist length (the span between the header joists), m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->check(numberIn(0.1, 100))->group(floorGroup);
    command.add_option("--strong-joists", strongJoists, "joists with strengthened ends: ends-middle | ends | none")
        ->capture_default_str()->group(floorGroup);
    command.add_flag("--doubled-strong", doubledStrongJoists, "every strong joist is two plies nailed together")->group(floorGroup);
    command.add_option("--blocking-rows", blockingRows, "rows of blocking between the joists along the span, 0..6")
        ->capture_default_str()->check(integerIn(0, 6))->group(floorGroup);
    command.add_option("--wall-length", wallLength, "panel length along the plates, m: MIN MAX or one value (at most 20)")
        ->expected(1, 2)->capture_default_str()->check(numberIn(0.1, 20))->group(wallGroup);
    command.add_option("--wall-height", wallHeight, "panel height, plates included, m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->check(numberIn(1, 4))->group(wallGroup);
    command.add_option("--stud-spacing", studSpacing, "stud spacing on centre, m (0.4 or 0.6 in practice)")
        ->capture_default_str()->check(numberIn(0.2, 1.2))->group(wallGroup);
    command.add_option("--openings", openings, "door and window openings per panel, 0..12")->capture_default_str()->check(integerIn(0, 12))->group(wallGroup);
    command.add_option("--door-share", doorShare, "probability that an opening is a door")->capture_default_str()->check(numberIn(0, 1))->group(wallGroup);
    command.add_flag("--double-top-plate", doubledTopPlate, "a cap plate on the top plate")->group(wallGroup);
    command.add_option("--noggin-rows", nogginRows, "rows of noggins between the studs, 0..4")->capture_default_str()->check(integerIn(0, 4))->group(wallGroup);
    command.add_option("--frames", frames, "frames per table, 2..4: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->check(integerIn(2, 4))->group(multiGroup);
    command.add_option("--multi-kinds", multiKinds, "mixed (each frame floor or wall) | floor | wall")
        ->capture_default_str()->group(multiGroup);
    command.add_option("--frame-gap", frameGap, "gap between neighbouring frames, m: MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->check(numberIn(0.01, 20))->group(multiGroup);
    command.add_option("--workspace", workspace,
                       "auto (the paper's 4-8 x 2-6 m while the frame fits it, else margin) | ranges | margin")
        ->capture_default_str();
    command.add_option("--workspace-margin", workspaceMargin, "free floor around the frames per side, m (margin sizing): MIN MAX or one value")
        ->expected(1, 2)->capture_default_str()->check(numberIn(0, 50));
}

namespace {
// One value: a fixed size; two: a range.
template <typename T>
std::pair<T, T> rangeOf(const std::vector<T>& values, const std::string& option) {
    if (values.empty() || values.size() > 2) throw InputError(option + " takes one or two values");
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

namespace {
std::string shortNumber(double value) {
    std::ostringstream os;
    os << value;
    return os.str();
}
}  // namespace

CLI::Validator numberIn(double lo, double hi) {
    const std::string range = "[" + shortNumber(lo) + ", " + shortNumber(hi) + "]";
    return CLI::Validator(
        [lo, hi, range](std::string& input) -> std::string {
            errno = 0;
            char* end = nullptr;
            const double value = std::strtod(input.c_str(), &end);
            if (input.empty() || end != input.c_str() + input.size() || errno == ERANGE || !std::isfinite(value))
                return "'" + input + "' is not a finite number";
            if (value < lo || value > hi) return input + " is outside " + range;
            return {};
        },
        "number in " + range);
}

CLI::Validator integerIn(long long lo, long long hi) {
    const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
    return CLI::Validator(
        [lo, hi, range](std::string& input) -> std::string {
            errno = 0;
            char* end = nullptr;
            const long long value = std::strtoll(input.c_str(), &end, 10);
            if (input.empty() || end != input.c_str() + input.size()) return "'" + input + "' is not an integer";
            if (errno == ERANGE || value < lo || value > hi) return input + " is outside " + range;
            return {};
        },
        "integer in " + range);
}

CLI::Validator secondsLimit() { return numberIn(1e-6, 1e6); }
CLI::Validator seedValue() { return integerIn(0, std::numeric_limits<long long>::max()); }
CLI::Validator threadCount() { return integerIn(1, 256); }

void addMotionOptions(CLI::App& command, std::string& objective, std::string& moves, double& blendTolerance) {
    command.add_option("--objective", objective, "what the sequence minimises: distance (m) | time (s of the moves)")
        ->capture_default_str()
        ->check(CLI::IsMember({"distance", "time"}));
    command.add_option("--moves", moves, "plane: up, around at travel height, down | 3d: also direct, hop, lift and skirt moves")
        ->capture_default_str()
        ->check(CLI::IsMember({"plane", "3d"}));
    command.add_option("--blend-tolerance", blendTolerance, "blend corners within this many m of the checked path (0 = exact stops)")
        ->capture_default_str()
        ->check(numberIn(0, 1));
}

void addGeometryOption(CLI::App& command, std::string& geometry) {
    command.add_option("--geometry", geometry, "obstacles checked as their real shapes (exact) or as map voxels (voxels)")
        ->capture_default_str()
        ->check(CLI::IsMember({"exact", "voxels"}));
}

ObstacleGeometry geometryOption(const std::string& geometry) {
    const std::optional<ObstacleGeometry> named = obstacleGeometryNamed(geometry);
    if (!named) throw InputError("--geometry is '" + geometry + "', expected 'exact' or 'voxels'");
    return *named;
}

void addMachineOption(CLI::App& command, std::string& machine) {
    command.add_option("--machine", machine, "machine file: table, axes, refill station, nailing units (default: the shipped default.json)");
}

Machine machineOption(const std::string& machine) {
    return readMachineFile(machine.empty() ? defaultMachineFile() : std::filesystem::path(machine));
}

namespace {
// Whether a progress line is open on stderr (no newline yet): what comes next starts a new line,
// so a warning or an error is never glued to a progress bar.
bool progressLineOpen = false;
void endProgressLine() {
    if (progressLineOpen) std::cerr << "\n";
    progressLineOpen = false;
}
}  // namespace

void printProgress(const std::string& what, int done, int total) {
    // Into a file or a pipe (a log, CI) a bar redrawn with \r would be thousands of lines: a line
    // at each tenth of the work instead.
    static const bool terminal = isatty(STDERR_FILENO) != 0;
    if (!terminal) {
        static std::string lastWhat;
        static int lastTenth = -1;
        const int tenth = total > 0 ? static_cast<int>(10LL * done / total) : 10;
        if (what != lastWhat || tenth < lastTenth) lastWhat = what, lastTenth = -1;
        if (tenth == lastTenth) return;
        lastTenth = tenth;
        std::cerr << what << ": " << done << "/" << total << "\n";
        return;
    }
    const int width = 30, filled = total ? done * width / total : width;
    std::cerr << "\r" << what << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
              << total << std::flush;
    progressLineOpen = true;
    if (done == total) endProgressLine();
}

std::function<void(int, int)> progressPrinter(const std::string& what) {
    return [what](int done, int total) { printProgress(what, done, total); };
}

void printWarning(const std::string& line) {
    endProgressLine();
    std::cerr << "gantryplan: warning: " << line << "\n";
}

std::vector<std::string> splitCommaList(const std::string& text, const std::string& option) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) throw InputError(option + ": empty item in '" + text + "'");
        out.push_back(item);
    }
    return out;
}

std::vector<int> parseIntList(const std::string& text, const std::string& option) {
    std::vector<int> out;
    for (const std::string& item : splitCommaList(text, option)) {
        errno = 0;
        char* end = nullptr;
        const long value = std::strtol(item.c_str(), &end, 10);
        if (end != item.c_str() + item.size()) throw InputError(option + ": '" + item + "' is not an integer");
        if (errno == ERANGE || value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
            throw InputError(option + ": '" + item + "' is out of range");
        out.push_back(static_cast<int>(value));
    }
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

const SolverRegistry& solverRegistry() {
    static const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    return registry;
}

int runGuarded(const std::function<int()>& body) {
    try {
        return body();
    } catch (const Error& e) {
        endProgressLine();
        std::cerr << "gantryplan: " << (e.category() == ErrorCategory::Internal ? "internal error: " : "error: ") << e.what()
                  << "\n";
        return exitCodeFor(e.category());
    } catch (const std::bad_alloc&) {
        endProgressLine();
        std::cerr << "gantryplan: error: out of memory\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        endProgressLine();
        std::cerr << "gantryplan: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

int runCommandLine(CLI::App& app, int argc, char** argv, const int& commandExitCode) {
    if (argc > 1 && argv[1][0] != '-') {
        const std::string word = argv[1];
        std::string known;
        bool found = false;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
            known += (known.empty() ? "" : ", ") + sub->get_name();
            found = found || sub->get_name() == word;
        }
        if (!found) {
            std::cerr << "gantryplan: error: unknown command '" << word << "' (commands: " << known << ")\n";
            return kExitInput;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, naming the option or argument CLI11 complains about.
        std::string message = e.what();
        std::replace(message.begin(), message.end(), '\n', ' ');
        std::cerr << "gantryplan: error: " << message << " (see --help)\n";
        return kExitInput;
    }
    return commandExitCode;
}

}  // namespace gantryplan::cli
