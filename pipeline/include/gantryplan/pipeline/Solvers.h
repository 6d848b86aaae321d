#pragma once
// The solvers gantryplan ships, and the one way to run one: solve, then check the result with
// the independent validator.
#include <filesystem>

#include "gantryplan/highlevel/SolverRegistry.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"

namespace gantryplan {

// The built-in solvers plus the policy solvers reading `policyModel`, decoding frames of
// `policyRegionsFromTasks` tasks and more one magazine per region (0 = whole; registerPolicySolvers)
// by regionPolicyFilesFor(policyModel). `auto` always decodes with the shipped rule.
SolverRegistry shippedSolvers(const std::filesystem::path& policyModel, int policyRegionsFromTasks = kPolicyRegionsFromTasks);

// Solves and validates; a solution the validator rejects is an InternalError (a solver bug)
// naming the solver, the instance and what is wrong. NoSolution results are returned as they are.
SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options);
// The same for many instances through Solver::solveBatch (one batch where the solver batches).
std::vector<SolveResult> solveValidatedBatch(const Solver& solver, const std::vector<const Instance*>& instances,
                                             const SolveOptions& options);
std::vector<SolveResult> solveValidatedBatch(const Solver& solver, const std::vector<Instance>& instances,
                                             const SolveOptions& options);

}  // namespace gantryplan
