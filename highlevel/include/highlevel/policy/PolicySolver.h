#pragma once
// The attention policy as an SDVRP solver. No torch in this header: the model lives behind a
// pointer and is loaded on first use.
#include <filesystem>
#include <memory>

#include "highlevel/Solver.h"
#include "highlevel/policy/PolicyConfig.h"

namespace gantryplan {

class PolicySolver final : public Solver {
public:
    PolicySolver(std::string name, std::filesystem::path modelFile, DecodeOptions decode);
    ~PolicySolver() override;

    std::string name() const override { return name_; }
    // Uses options.seed for sampling; decodes with the instance's own matrix (coordinates required).
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;

private:
    struct Model;
    std::string name_;
    std::filesystem::path modelFile_;
    DecodeOptions decode_;
    mutable std::shared_ptr<Model> model_;
};

class SolverRegistry;
// "policy" (greedy), "policy-multistart" (best greedy over every start task and the 8
// symmetries) and "policy-sample" (8 symmetries x 16 top-p samples + greedy, best kept), all
// reading `modelFile`.
void registerPolicySolvers(SolverRegistry& registry, const std::filesystem::path& modelFile);

}  // namespace gantryplan
