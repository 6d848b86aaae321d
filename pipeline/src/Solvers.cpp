#include "pipeline/Solvers.h"

#include "core/Error.h"
#include "highlevel/CostEvaluator.h"
#include "highlevel/Validator.h"
#include "highlevel/policy/PolicySolver.h"
#include "pipeline/AutoSolver.h"
#include "pipeline/DataPaths.h"

namespace gantryplan {

SolverRegistry shippedSolvers(const std::filesystem::path& policyModel, int policyRegionsFromTasks) {
    SolverRegistry registry;
    registerBuiltinSolvers(registry);
    const std::vector<std::filesystem::path> regionModels = regionPolicyFilesFor(policyModel);
    registerPolicySolvers(registry, policyModel, policyRegionsFromTasks, regionModels);
    SolverTraits traits;
    traits.provesOptimality = true;
    traits.readsPolicyModel = true;
    registry.add("auto", "exact when it proves the optimum quickly, else the policy's best decode polished by ls for the rest of the time limit",
                 traits, [policyModel, regionModels] { return std::make_unique<AutoSolver>(policyModel, AutoSettings{}, regionModels); });
    return registry;
}

SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options) {
    SolveResult result = solver.solve(instance, options);
    if (result.stats.status == SolveStatus::NoSolution) return result;
    const ValidationReport report = validateSolution(instance, result.solution, options.passThrough);
    if (!report.valid())
        throw InternalError("solver '" + solver.name() + "' returned an invalid solution for '" + instance.name() +
                            "': " + report.summary());
    result.cost = solutionCost(instance, result.solution);
    return result;
}

}  // namespace gantryplan
