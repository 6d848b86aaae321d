#pragma once
// The seam every SDVRP solver plugs into: solve(instance, options) -> solution + stats.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

enum class SolveStatus {
    Optimal,     // proven optimal (exact solvers only)
    Feasible,    // a valid solution, optimality not proven
    NoSolution,  // none found within the limits
};
std::string toString(SolveStatus status);

struct SolveOptions {
    double timeLimitSeconds = 60.0;
    std::uint64_t seed = 1;
    long long iterationLimit = -1;      // solver-specific meaning; < 0 means the solver's default
    std::optional<Solution> warmStart;  // any feasible solution, e.g. from another solver
    // Pass-through visits (a visit that delivers nothing, along a shortest path through another
    // task) are allowed: solvers work on the metric closure and expand its shortest paths. false
    // ("strict", --no-pass-through): every visit delivers at least one nail, so solvers price the
    // matrix as it is (on DIMACS files, whose rounded distances break the triangle inequality,
    // this is the track's own rule).
    bool passThrough = true;
    std::function<void(const std::string&)> log;  // progress lines; null = silent
};

struct SolveStats {
    std::string solver;
    SolveStatus status = SolveStatus::NoSolution;
    double seconds = 0.0;              // wall time of solve()
    std::optional<double> lowerBound;  // proven lower bound on the optimum, metres
    bool hitTimeLimit = false;
    long long iterations = 0;
};

struct SolveResult {
    Solution solution;
    double cost = 0.0;  // solutionCost(instance, solution)
    SolveStats stats;
    // Relative gap (cost - bound) / cost when a bound is known.
    std::optional<double> gap() const;
};

class Solver {
public:
    virtual ~Solver() = default;
    virtual std::string name() const = 0;
    virtual SolveResult solve(const Instance& instance, const SolveOptions& options) const = 0;
    // Many instances with the same options, results in their order, each as solve() gives it.
    // This default solves them one at a time; a solver that batches (solvesInBatches) shares the
    // work, and stats.seconds is then the batch's wall time per instance.
    virtual std::vector<SolveResult> solveBatch(const std::vector<const Instance*>& instances, const SolveOptions& options) const;
    virtual bool solvesInBatches() const { return false; }
    // What it would do on `instance` with `options`, in a few lines (`gantryplan solve --explain`):
    // the policy solvers their decode plan, `auto` its steps; this default says it solves the
    // instance as one search.
    virtual std::string explain(const Instance& instance, const SolveOptions& options) const;
};

}  // namespace gantryplan
