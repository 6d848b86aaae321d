#include "gantryplan/highlevel/LineSolvers.h"

#include <algorithm>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Validator.h"

namespace gantryplan {

const std::vector<std::string>& lineSolverNames() {
    static const std::vector<std::string> names{"auto", "exact", "ga", "ls", "nn", "written"};
    return names;
}

void requireLineSolver(const std::string& solver) {
    const std::vector<std::string>& names = lineSolverNames();
    if (std::find(names.begin(), names.end(), solver) != names.end()) return;
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("solver '" + solver + "' does not plan nail lines (docs/lines.md); the ones that do: " + list);
}

namespace {
SolveResult fromOrder(const LineInstance& in, const char* name, const PassOrder& order, bool refillsPlaced) {
    Stopwatch clock;
    const PassPricer pricer(in);
    SolveResult r;
    r.solution = refillsPlaced ? pricer.split(order) : pricer.splitWhenEmpty(order);
    r.stats.solver = name;
    r.stats.status = SolveStatus::Feasible;
    r.stats.seconds = clock.seconds();
    return r;
}
}  // namespace

SolveResult solveLines(const LineInstance& in, const std::string& solver, const SolveOptions& options) {
    Stopwatch clock;
    SolveResult result;
    if (solver == "written") result = fromOrder(in, "written", writtenOrder(in), false);
    else if (solver == "nn") result = fromOrder(in, "nn", nearestNeighbourOrder(in), false);
    else if (solver == "ls") result = solveLinesLocally(in, options);
    else if (solver == "ga") result = solveLinesGenetically(in, options);
    else if (solver == "exact") result = solveLinesExactly(in, options);
    else if (solver == "auto") {
        result = in.numTasks() <= kMaxExactLines ? solveLinesExactly(in, options) : solveLinesLocally(in, options);
        result.stats.solver = "auto:" + result.stats.solver;
    } else {
        requireLineSolver(solver);
    }
    const ValidationReport report = validateSolution(in, result.solution);
    if (!report.valid()) throw InternalError("solver '" + solver + "' returned an invalid line solution for '" + in.name() + "': " + report.summary());
    result.cost = solutionCost(in, result.solution);
    result.stats.seconds = clock.seconds();
    return result;
}

}  // namespace gantryplan
