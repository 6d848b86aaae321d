#include "gantryplan/pipeline/SizeSweep.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"
#include "gantryplan/highlevel/ExactSolver.h"
#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/SubsetTsp.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan {

std::string SweepCell::label() const {
    return toString(kind) + "-" + std::to_string(tasks) + "-" + (cluttered ? "cluttered" : "open");
}

std::vector<WorkcellFamily> clutteredSweepFamilies() {
    std::vector<WorkcellFamily> families = allWorkcellFamilies();
    families.erase(std::remove(families.begin(), families.end(), WorkcellFamily::Open), families.end());
    return families;
}

std::vector<Instance> sweepInstances(const SweepCell& cell, std::uint64_t seed, int count, const std::vector<WorkcellFamily>& families) {
    FrameRules base;
    base.kind = cell.kind;
    const FrameRules rules = sizeForTaskCount(base, cell.tasks).rules;
    std::vector<Instance> out;
    if (!cell.cluttered) {
        const FrameGenerator generator(rules);
        for (int i = 0; i < count; ++i) out.push_back(generator.instance(seed, i));
        return out;
    }
    if (families.empty()) throw InputError("a cluttered sweep cell needs at least one workcell family");
    WorkcellRules workcellRules;
    workcellRules.frame = rules;
    const WorkcellGenerator generator(workcellRules);
    CostMapOptions options;
    options.threads = 1;
    // Families in turn; a draw the family cannot clutter reachably is skipped (the next index).
    for (int i = 0; static_cast<int>(out.size()) < count && i < 20 * count; ++i) {
        const WorkcellFamily family = families[out.size() % families.size()];
        try {
            const Workcell w = generator.generate(family, seed, i);
            out.push_back(OracleCostBuilder().build(w, options).instance(w));
        } catch (const InputError&) {
        } catch (const InfeasibleError&) {
        }
    }
    if (static_cast<int>(out.size()) < count)
        throw InfeasibleError(cell.label() + ": only " + std::to_string(out.size()) + " reachable workcells in " +
                              std::to_string(20 * count) + " draws");
    return out;
}

std::vector<BudgetedSolver> budgetedSolvers(const std::vector<std::string>& specs, const SolverRegistry& registry, double defaultSeconds) {
    std::vector<BudgetedSolver> out;
    for (const std::string& spec : specs) {
        const auto at = spec.find('@');
        const std::string name = spec.substr(0, at);
        double seconds = defaultSeconds;
        if (at != std::string::npos) {
            const std::string budget = spec.substr(at + 1);
            char* end = nullptr;
            errno = 0;
            seconds = std::strtod(budget.c_str(), &end);
            if (budget.empty() || end != budget.c_str() + budget.size() || errno == ERANGE || !(seconds > 0) || seconds > 86400)
                throw InputError("solver '" + spec + "': the budget after '@' must be a number of seconds in (0, 86400]");
        }
        out.push_back({spec, std::shared_ptr<const Solver>(registry.create(name)), seconds});
    }
    return out;
}

SweepReference sweepReference(const std::vector<Instance>& instances, double exactSeconds, double seconds, int runs,
                              const std::function<void(int, int)>& progress) {
    SweepReference ref;
    const ExactSolver exact;
    const LocalSearchSolver ls;
    for (size_t i = 0; i < instances.size(); ++i) {
        const Instance& inst = instances[i];
        double best = std::numeric_limits<double>::infinity();
        int owed = 0;
        for (int t = 1; t <= inst.numTasks(); ++t) owed += inst.demand(t) > 0;
        if (owed <= SubsetTsp::kMaxCustomers) {
            SolveOptions o;
            o.timeLimitSeconds = exactSeconds;
            const SolveResult r = solveValidated(exact, inst, o);
            if (r.stats.status == SolveStatus::Optimal) {
                ref.cost.push_back(r.cost);
                ++ref.proven;
                if (progress) progress(static_cast<int>(i) + 1, static_cast<int>(instances.size()));
                continue;
            }
            if (r.stats.status != SolveStatus::NoSolution) best = r.cost;
        }
        for (int run = 0; run < runs; ++run) {
            SolveOptions o;
            o.timeLimitSeconds = seconds;
            o.iterationLimit = 1LL << 60;  // the time decides: one anneal over the whole budget
            o.seed = 1000 + static_cast<std::uint64_t>(run);
            best = std::min(best, solveValidated(ls, inst, o).cost);
        }
        ref.cost.push_back(best);
        if (progress) progress(static_cast<int>(i) + 1, static_cast<int>(instances.size()));
    }
    return ref;
}

std::vector<SweepResult> runSweepCell(const std::vector<Instance>& instances, const SweepReference& reference,
                                      const std::vector<BudgetedSolver>& solvers, const std::function<void(int, int)>& progress) {
    std::vector<SweepResult> out;
    int done = 0;
    const int total = static_cast<int>(instances.size() * solvers.size());
    for (const BudgetedSolver& s : solvers) {
        SweepResult r;
        r.solver = s.label;
        r.maxGap = -1e18;
        for (size_t i = 0; i < instances.size(); ++i) {
            SolveOptions o;
            o.timeLimitSeconds = s.seconds;
            const SolveResult result = solveValidated(*s.solver, instances[i], o);
            if (result.stats.status == SolveStatus::NoSolution)
                throw InfeasibleError(s.label + " found no solution for " + instances[i].name());
            const double gap = result.cost / reference.cost[i] - 1.0;
            r.meanGap += gap;
            r.maxGap = std::max(r.maxGap, gap);
            r.meanSeconds += result.stats.seconds;
            r.cost.push_back(result.cost);
            r.seconds.push_back(result.stats.seconds);
            if (progress) progress(++done, total);
        }
        r.meanGap /= static_cast<double>(instances.size());
        r.meanSeconds /= static_cast<double>(instances.size());
        out.push_back(r);
    }
    return out;
}

}  // namespace gantryplan
