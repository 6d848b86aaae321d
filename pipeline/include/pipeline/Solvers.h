#pragma once
// The solvers gantryplan ships, and the one way to run one: solve, then check the result with
// the independent validator.
#include <filesystem>

#include "highlevel/SolverRegistry.h"

namespace gantryplan {

// The built-in solvers plus the policy solvers reading `policyModel`.
SolverRegistry shippedSolvers(const std::filesystem::path& policyModel);

// Solves and validates; a solution the validator rejects is an InternalError (a solver bug)
// naming the solver, the instance and what is wrong. NoSolution results are returned as they are.
SolveResult solveValidated(const Solver& solver, const Instance& instance, const SolveOptions& options);

}  // namespace gantryplan
