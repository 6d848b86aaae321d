#include "highlevel/Solver.h"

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

}  // namespace gantryplan
