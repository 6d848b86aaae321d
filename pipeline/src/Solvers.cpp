#include "gantryplan/pipeline/Solvers.h"

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/pipeline/AutoSolver.h"
#include "gantryplan/pipeline/DataPaths.h"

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

namespace {
void validate(const Solver& solver, const Instance& instance, const SolveOptions& options, SolveResult& result) {
    if (result.stats.status == SolveStatus::NoSolution) return;
    const ValidationReport report = validateSolution(instance, result.solution, options.passThrough);
    if (!report.valid())
        throw InternalError("solver '" + solver.name() + "' returned an invalid solution for '" + instance.name() +
                            "': " + report.summary());
    result.cost = solutionCost(instance, result.solution);
}
}  // namespace

SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options) {
    SolveResult result = solver.solve(instance, options);
    validate(solver, instance, options, result);
    return result;
}

std::vector<SolveResult> solveValidatedBatch(const Solver& solver, const std::vector<const Instance*>& instances,
                                             const SolveOptions& options) {
    std::vector<SolveResult> results = solver.solveBatch(instances, options);
    if (results.size() != instances.size())
        throw InternalError("solver '" + solver.name() + "' returned " + std::to_string(results.size()) + " results for " +
                            std::to_string(instances.size()) + " instances");
    for (size_t i = 0; i < instances.size(); ++i) validate(solver, *instances[i], options, results[i]);
    return results;
}

std::vector<SolveResult> solveValidatedBatch(const Solver& solver, const std::vector<Instance>& instances, const SolveOptions& options) {
    std::vector<const Instance*> all;
    for (const Instance& instance : instances) all.push_back(&instance);
    return solveValidatedBatch(solver, all, options);
}

}  // namespace gantryplan
