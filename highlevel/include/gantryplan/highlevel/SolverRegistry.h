#pragma once
// Solvers by name, so the CLI and benchmarks never hard-code a list. Libraries register their
// solvers explicitly (registerBuiltinSolvers, and e.g. the policy library's own function) because
// static-initialiser registration is dropped by the linker for static libraries.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Solver.h"

namespace gantryplan {

// What callers may need to know of a solver before running it.
struct SolverTraits {
    bool provesOptimality = false;  // may return SolveStatus::Optimal
    bool readsPolicyModel = false;  // runs a trained policy file (benchmarks run it once per model)
    int maxTasks = 0;               // largest instance it accepts (tasks with demand); 0 = any
};

class SolverRegistry {
public:
    using Factory = std::function<std::unique_ptr<Solver>()>;

    void add(const std::string& name, const std::string& description, SolverTraits traits, Factory factory);
    bool contains(const std::string& name) const;
    std::unique_ptr<Solver> create(const std::string& name) const;  // throws InputError
    std::vector<std::string> names() const;
    std::string description(const std::string& name) const;
    const SolverTraits& traits(const std::string& name) const;  // throws InputError

private:
    struct Entry {
        std::string description;
        SolverTraits traits;
        Factory factory;
    };
    const Entry& entry(const std::string& name) const;
    std::map<std::string, Entry> entries_;
};

// nn and every other solver of the highlevel library that needs nothing but an instance.
void registerBuiltinSolvers(SolverRegistry& registry);

}  // namespace gantryplan
