#include "gantryplan/highlevel/Solver.h"

#include <algorithm>

namespace gantryplan {

std::string toString(SolveStatus status) {
    switch (status) {
        case SolveStatus::Optimal: return "optimal";
        case SolveStatus::Feasible: return "feasible";
        case SolveStatus::NoSolution: return "no-solution";
    }
    return "unknown";
}

std::optional<double> SolveResult::gap() const {
    if (!stats.lowerBound || stats.status == SolveStatus::NoSolution) return std::nullopt;
    if (cost <= 0) return 0.0;
    return std::max(0.0, (cost - *stats.lowerBound) / cost);
}

std::vector<SolveResult> Solver::solveBatch(const std::vector<const Instance*>& instances, const SolveOptions& options) const {
    std::vector<SolveResult> results;
    results.reserve(instances.size());
    for (const Instance* instance : instances) results.push_back(solve(*instance, options));
    return results;
}

std::string Solver::explain(const Instance& instance, const SolveOptions& options) const {
    return name() + ": one search over the whole instance '" + instance.name() + "' within " +
           (options.timeLimitSeconds > 0 ? std::to_string(options.timeLimitSeconds) + " s" : std::string("its own budgets")) +
           " (no decode plan: it does not decode a policy)\n";
}

}  // namespace gantryplan
