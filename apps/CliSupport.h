#pragma once
// Pieces every gantryplan sub-command shares: option groups, option-value parsing that names the
// option, instance discovery, progress lines, and the one error convention (one line on stderr,
// the exit code of the error's category).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/MoveTable.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/SolverRegistry.h"
#include "gantryplan/pipeline/Machine.h"

namespace gantryplan::cli {

// Exit codes, one per error category (README "Exit codes"); usage errors count as input.
inline constexpr int kExitInput = 2;
inline constexpr int kExitInfeasible = 3;
inline constexpr int kExitInternal = 4;
inline constexpr int kExitIo = 5;
int exitCodeFor(ErrorCategory category);

struct GeneratorOptions {
    std::uint64_t seed = 123;
    int capacity = 100;
    std::string demandDraw = "per-instance";
    std::string framePlacement = "centered";
    std::string storagePlacement = "perimeter-outside-span";
    int demandMin = 5, demandMax = 11;

    void addTo(CLI::App& command);
    FloorFrameRules rules() const;  // InputError on a bad option value
};

// Which frame to generate and its size (`generate`, `workcells`): --frame floor|wall|multi, the
// size options of each kind, a --tasks target that picks them, and the workspace sizing
// (docs/generator.md). Ranges take one value (fixed) or two (min max).
struct FrameOptions {
    std::string frame = "floor";
    int tasks = 0;  // 0: no target
    int joists = 9;
    std::vector<double> joistSpacing{0.3, 0.5}, joistLength{1.0, 2.0};
    std::string strongJoists = "ends-middle";
    bool doubledStrongJoists = false;
    int blockingRows = 0;
    std::vector<double> wallLength{3.0, 6.0}, wallHeight{2.4, 3.0};
    double studSpacing = 0.6;
    int openings = 1;
    double doorShare = 0.3;
    bool doubledTopPlate = false;
    int nogginRows = 0;
    std::vector<int> frames{2, 4};
    std::string multiKinds = "mixed";
    std::vector<double> frameGap{0.4, 1.0};
    std::string workspace = "auto";
    std::vector<double> workspaceMargin{0.5, 2.0};

    void addTo(CLI::App& command);
    // The rules for `generator`'s seed-independent options (Q, demands, placements) and these;
    // throws InputError naming the bad option.
    SizedFrameRules rules(const GeneratorOptions& generator) const;
};

// Checks of numeric option values, attached with ->check(...): CLI11 then refuses a bad value in
// the parse, on one line that names the option ("--time-limit: ..."). The libraries check the
// same values again (the second line of defence, for callers other than the CLI).
// A finite number in [lo, hi] (CLI11's own ranges let "nan" through).
CLI::Validator numberIn(double lo, double hi);
// A decimal integer in [lo, hi] (also for unsigned options, which CLI11 would wrap: "-1").
CLI::Validator integerIn(long long lo, long long hi);
// The ranges several commands share.
CLI::Validator secondsLimit();   // a time limit: (0, 1e6] s
CLI::Validator seedValue();      // 0 .. 2^63 - 1
CLI::Validator threadCount();    // 1 .. 256
// --objective distance|time, --moves plane|3d, --blend-tolerance M (costmap/MoveTable.h;
// MotionSettings::fromNames makes the settings).
void addMotionOptions(CLI::App& command, std::string& objective, std::string& moves, double& blendTolerance);
// --geometry exact|voxels for commands that generate workcells (the file field "geometry").
void addGeometryOption(CLI::App& command, std::string& geometry);
ObstacleGeometry geometryOption(const std::string& geometry);

// --machine FILE for commands that plan or read elements (pipeline/Machine.h); `machineOption`
// reads the file named, or the shipped default machine when none is.
void addMachineOption(CLI::App& command, std::string& machine);
Machine machineOption(const std::string& machine);

// One progress line on stderr, rewritten in place: "what [#####.....] done/total".
void printProgress(const std::string& what, int done, int total);
std::function<void(int, int)> progressPrinter(const std::string& what);
// "warning: ..." on stderr.
void printWarning(const std::string& line);

// The items of a comma-separated option value, e.g. --solvers exact,ls. An empty item is an
// InputError naming the option.
std::vector<std::string> splitCommaList(const std::string& text, const std::string& option);
// The same, each item an integer (InputError naming the option and the item otherwise).
std::vector<int> parseIntList(const std::string& text, const std::string& option);

// Instance files under `path`: the file itself, or every .json/.sd/.vrp in the folder, sorted.
std::vector<std::filesystem::path> instanceFiles(const std::filesystem::path& path);

// The CLI's registry: the built-in solvers plus the policy solvers on the default policy file.
const SolverRegistry& solverRegistry();

// Runs a command body, turning exceptions into the documented message + exit code.
int runGuarded(const std::function<int()>& body);
// Parses and runs the command line; returns the process's exit code (usage errors: one line, 2).
int runCommandLine(CLI::App& app, int argc, char** argv, const int& commandExitCode);

void addGenerateCommand(CLI::App& app, int& exitCode);
void addSolveCommand(CLI::App& app, int& exitCode);
void addPlanCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addTrainCommand(CLI::App& app, int& exitCode);
void addWorkcellCommands(CLI::App& app, int& exitCode);
void addBenchCostsCommand(CLI::App& bench, int& exitCode);
void addBenchClutteredCommand(CLI::App& bench, int& exitCode);
void addBenchSizesCommand(CLI::App& bench, int& exitCode);
void addCompareCommand(CLI::App& app, int& exitCode);
void addReportCommand(CLI::App& app, int& exitCode);
void addStateCommand(CLI::App& app, int& exitCode);
void addReplanCommand(CLI::App& app, int& exitCode);
void addSimulateCommand(CLI::App& app, int& exitCode);
void addInspectCommand(CLI::App& app, int& exitCode);

}  // namespace gantryplan::cli
