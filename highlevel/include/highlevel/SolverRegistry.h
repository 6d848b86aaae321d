#pragma once
// Solvers by name, so the CLI and benchmarks never hard-code a list. Libraries register their
// solvers explicitly (registerBuiltinSolvers, and e.g. the policy library's own function) because
// static-initialiser registration is dropped by the linker for static libraries.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "highlevel/Solver.h"

namespace gantryplan {

class SolverRegistry {
public:
    using Factory = std::function<std::unique_ptr<Solver>()>;

    void add(const std::string& name, const std::string& description, Factory factory);
    bool contains(const std::string& name) const;
    std::unique_ptr<Solver> create(const std::string& name) const;  // throws std::invalid_argument
    std::vector<std::string> names() const;
    std::string description(const std::string& name) const;

private:
    struct Entry {
        std::string description;
        Factory factory;
    };
    std::map<std::string, Entry> entries_;
};

// nn and every other solver of the highlevel library that needs nothing but an instance.
void registerBuiltinSolvers(SolverRegistry& registry);

}  // namespace gantryplan
