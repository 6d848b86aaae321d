#include "pipeline/TrainingDistributions.h"

#include "core/Error.h"
#include "core/Random.h"
#include "costmap/OracleCostBuilder.h"

namespace gantryplan {

std::vector<std::string> trainingDistributionNames() { return {"paper", "broad", "cluttered"}; }

InstanceStream trainingDistribution(const std::string& name, const FloorFrameRules& paper,
                                    const std::vector<WorkcellFamily>& families) {
    if (name == "paper") {
        return [paper](std::uint64_t seed, int count) { return FloorFrameGenerator(paper).batch(seed, count); };
    }
    if (name == "broad") {
        return [paper](std::uint64_t seed, int count) {
            std::vector<Instance> out;
            Rng rng(seed, 0xB);
            for (int i = 0; i < count; ++i) {
                FloorFrameRules r = paper;
                r.capacityNails = rng.uniformInt(50, 150);
                r.demandMin = 2;
                r.demandMax = 20;
                r.demandDraw = rng.bernoulli(0.5) ? DemandDraw::PerInstance : DemandDraw::PerTask;
                out.push_back(FloorFrameGenerator(r).instance(seed, i));
            }
            return out;
        };
    }
    if (name == "cluttered") {
        if (families.empty()) throw InputError("the cluttered distribution needs at least one workcell family");
        return [paper, families](std::uint64_t seed, int count) {
            WorkcellRules rules;
            rules.frame = paper;
            const WorkcellGenerator generator(rules);
            const OracleCostBuilder oracle;  // ~1 ms per workcell
            std::vector<Instance> out;
            Rng rng(seed, 0xC);
            CostMapOptions options;
            options.threads = 1;
            for (int i = 0; static_cast<int>(out.size()) < count; ++i) {
                const WorkcellFamily f = families[static_cast<size_t>(rng.uniformInt(0, static_cast<int>(families.size()) - 1))];
                const Workcell w = generator.generate(f, seed, i);
                try {
                    out.push_back(oracle.build(w, options).instance(w));
                } catch (const InputError&) {
                    // A rare draw whose voxel-snapped obstacles close a gap the generator's grid
                    // check saw open: skip it (the training stream stays deterministic).
                }
            }
            return out;
        };
    }
    std::string known;
    for (const auto& n : trainingDistributionNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("training distribution '" + name + "' is not one of " + known);
}

}  // namespace gantryplan
