#include "gantryplan/highlevel/SolverRegistry.h"

#include <stdexcept>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/ExactSolver.h"
#include "gantryplan/highlevel/GeneticSolver.h"
#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/SubsetTsp.h"

namespace gantryplan {

void SolverRegistry::add(const std::string& name, const std::string& description, SolverTraits traits, Factory factory) {
    if (entries_.count(name)) throw InternalError("solver '" + name + "' registered twice");
    entries_[name] = Entry{description, traits, std::move(factory)};
}

bool SolverRegistry::contains(const std::string& name) const { return entries_.count(name) > 0; }

const SolverRegistry::Entry& SolverRegistry::entry(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
        std::string known;
        for (const auto& [n, e] : entries_) known += (known.empty() ? "" : ", ") + n;
        throw InputError("unknown solver '" + name + "' (available: " + known + ")");
    }
    return it->second;
}

std::unique_ptr<Solver> SolverRegistry::create(const std::string& name) const { return entry(name).factory(); }

const SolverTraits& SolverRegistry::traits(const std::string& name) const { return entry(name).traits; }

std::vector<std::string> SolverRegistry::names() const {
    std::vector<std::string> out;
    for (const auto& [n, e] : entries_) out.push_back(n);
    return out;
}

std::string SolverRegistry::description(const std::string& name) const {
    auto it = entries_.find(name);
    return it == entries_.end() ? std::string() : it->second.description;
}

void registerBuiltinSolvers(SolverRegistry& registry) {
    registry.add("nn", "nearest neighbour: nearest task with remaining demand, refill when the magazine is empty", {},
                 [] { return std::make_unique<NearestNeighbourSolver>(); });
    registry.add("ga", "the paper's GA: permutation + greedy split decoder, order crossover, mutation, elitism", {},
                 [] { return std::make_unique<GeneticSolver>(); });
    registry.add("ls", "split-aware ruin-and-recreate local search with simulated annealing (our practical best)", {},
                 [] { return std::make_unique<LocalSearchSolver>(); });
    SolverTraits exact;
    exact.provesOptimality = true;
    exact.maxTasks = SubsetTsp::kMaxCustomers;
    registry.add("exact", "proven optimum: route enumeration + column generation + CBC (<= 20 tasks with demand)", exact,
                 [] { return std::make_unique<ExactSolver>(); });
}

}  // namespace gantryplan
