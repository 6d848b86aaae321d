#pragma once
// Pieces every gantryplan sub-command shares: generator options, instance discovery, solving
// with validation, and the one error convention (one line on stderr, non-zero exit).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "environments/FloorFrameGenerator.h"
#include "highlevel/Instance.h"
#include "highlevel/Solver.h"
#include "highlevel/SolverRegistry.h"

namespace gantryplan::cli {

// Exit codes: 0 ok, 1 usage (CLI11), 2 bad input, 3 a solver produced an invalid solution, 4 internal error,
// 5 distributed training lost a peer rank (it died, hung past the timeout or could not be reached).
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInvalidSolution = 3;
inline constexpr int kExitInternal = 4;
inline constexpr int kExitPeerFailure = 5;

struct GeneratorOptions {
    std::uint64_t seed = 123;
    int capacity = 100;
    std::string demandDraw = "per-instance";
    std::string framePlacement = "centered";
    std::string storagePlacement = "perimeter-outside-span";
    int demandMin = 5, demandMax = 11;

    void addTo(CLI::App& command);
    FloorFrameRules rules() const;  // throws std::invalid_argument on a bad option value
};

// One progress line on stderr, rewritten in place: "what [#####.....] done/total".
void printProgress(const std::string& what, int done, int total);

// "a,b,,c" -> {"a", "b", "c"}.
std::vector<std::string> splitCommaList(const std::string& text);

// Instance files under `path`: the file itself, or every .json/.sd/.vrp in the folder, sorted.
std::vector<std::filesystem::path> instanceFiles(const std::filesystem::path& path);

// Solves and checks the result with the independent validator; an invalid solution throws
// InvalidSolutionError with the validator's summary.
struct InvalidSolutionError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options);

const SolverRegistry& solverRegistry();
// The built-in solvers plus the policy solvers reading `modelFile`.
SolverRegistry solverRegistryWithPolicy(const std::filesystem::path& modelFile);

// Runs a command body, turning exceptions into the documented message + exit code.
int runGuarded(const std::function<int()>& body);

void addGenerateCommand(CLI::App& app, int& exitCode);
void addSolveCommand(CLI::App& app, int& exitCode);
void addPlanCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addTrainCommand(CLI::App& app, int& exitCode);
void addWorkcellCommands(CLI::App& app, int& exitCode);
void addBenchCostsCommand(CLI::App& bench, int& exitCode);
void addBenchClutteredCommand(CLI::App& bench, int& exitCode);
void addCompareCommand(CLI::App& app, int& exitCode);

// The policy model the `policy*` solvers read: $GANTRYPLAN_POLICY, else models/paper-q100.pt of the source tree.
std::filesystem::path defaultPolicyFile();
// The policy for path-cost matrices: $GANTRYPLAN_POLICY, else models/path-aware.pt when shipped,
// else the paper model.
std::filesystem::path defaultPathAwarePolicyFile();
// The main job's default workcell (a shipped cluttered scenario).
std::filesystem::path defaultScenarioFile();

}  // namespace gantryplan::cli
