#include "pipeline/Solvers.h"

#include "core/Error.h"
#include "highlevel/CostEvaluator.h"
#include "highlevel/Validator.h"
#include "highlevel/policy/PolicySolver.h"

namespace gantryplan {

SolverRegistry shippedSolvers(const std::filesystem::path& policyModel) {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    registerPolicySolvers(registry, policyModel);
    return registry;
}

SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options) {
    SolveResult result = solver.solve(instance, options);
    if (result.stats.status == SolveStatus::NoSolution) return result;
    const ValidationReport report = validateSolution(instance, result.solution);
    if (!report.valid())
        throw InternalError("solver '" + solver.name() + "' returned an invalid solution for '" + instance.name() +
                            "': " + report.summary());
    result.cost = solutionCost(instance, result.solution);
    return result;
}

}  // namespace gantryplan
