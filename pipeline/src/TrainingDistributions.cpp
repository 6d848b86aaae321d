#include "gantryplan/pipeline/TrainingDistributions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"
#include "gantryplan/highlevel/Regions.h"

namespace gantryplan {

std::vector<std::string> trainingDistributionNames() { return {"paper", "broad", "cluttered", "general", "regions", "magazines"}; }

int defaultValidationBatches(const std::string& name) {
    return name == "general" || name == "regions" || name == "magazines" ? 10 : 1;
}

std::vector<InstanceStream> validationBatchStreams(const std::string& name, const FloorFrameRules& paper,
                                                   const std::vector<WorkcellFamily>& families, const GeneralDistribution& general,
                                                   int batches) {
    if (batches < 1) throw InputError("validation: the batch count must be at least 1, got " + std::to_string(batches));
    if (defaultValidationBatches(name) == 1)
        return std::vector<InstanceStream>(static_cast<size_t>(batches), trainingDistribution(name, paper, families, general));
    general.validate();
    const std::vector<double>& w = general.frameWeights;
    const double total = w[0] + w[1] + w[2];
    std::vector<int> count(3);
    std::vector<double> remainder(3);
    int given = 0;
    for (size_t kind = 0; kind < 3; ++kind) {
        const double quota = w[kind] / total * batches;
        count[kind] = static_cast<int>(std::floor(quota));
        remainder[kind] = w[kind] > 0 ? quota - count[kind] : -1;  // a kind of weight 0 gets no batch
        given += count[kind];
    }
    for (; given < batches; ++given) {
        const size_t kind = static_cast<size_t>(std::max_element(remainder.begin(), remainder.end()) - remainder.begin());
        ++count[kind];
        remainder[kind] = -1;
    }
    std::vector<InstanceStream> streams;
    for (size_t kind = 0; kind < 3; ++kind) {
        if (count[kind] == 0) continue;
        GeneralDistribution onlyKind = general;
        onlyKind.frameWeights = {0, 0, 0};
        onlyKind.frameWeights[kind] = 1;
        streams.insert(streams.end(), static_cast<size_t>(count[kind]), trainingDistribution(name, paper, families, onlyKind));
    }
    return streams;
}

void GeneralDistribution::validate() const {
    if (minTasks < 10 || maxTasks < minTasks || maxTasks > 300)
        throw InputError("general distribution: task counts must satisfy 10 <= min <= max <= 300");
    if (clutteredShare && !(*clutteredShare >= 0 && *clutteredShare <= 1))
        throw InputError("general distribution: cluttered share must be in 0..1");
    if (minCapacity < 1 || maxCapacity < minCapacity) throw InputError("general distribution: capacities must satisfy 1 <= min <= max");
    if (runMagazines < 1 || runMagazines > 4) throw InputError("general distribution: magazines per run must be in 1..4");
    const bool weightsValid = frameWeights.size() == 3 && std::all_of(frameWeights.begin(), frameWeights.end(), [](double w) { return w >= 0 && w <= 1e6; }) &&
                              frameWeights[0] + frameWeights[1] + frameWeights[2] > 0;
    if (!weightsValid) throw InputError("general distribution: frame weights must be three numbers (floor, wall, multi) in 0..1e6, not all 0");
}

namespace {
// The frame rules of each (kind, task count), sized once: sizing draws calibration frames.
class SizedRulesCache {
public:
    const FrameRules& rules(FrameKind kind, int tasks) {
        std::lock_guard<std::mutex> lock(mutex_);
        auto key = std::make_pair(static_cast<int>(kind), tasks);
        auto it = cache_.find(key);
        if (it == cache_.end()) {
            FrameRules base;
            base.kind = kind;
            it = cache_.emplace(key, sizeForTaskCount(base, tasks).rules).first;
        }
        return it->second;
    }

private:
    std::mutex mutex_;
    std::map<std::pair<int, int>, FrameRules> cache_;
};

// The frame kind of a general or regions batch, by g.frameWeights (floor, wall, multi).
FrameKind drawFrameKind(Rng& rng, const GeneralDistribution& g) {
    const double draw = rng.uniform01() * (g.frameWeights[0] + g.frameWeights[1] + g.frameWeights[2]);
    return draw < g.frameWeights[0] ? FrameKind::Floor : draw < g.frameWeights[0] + g.frameWeights[1] ? FrameKind::Wall : FrameKind::Multi;
}

// The demand draw of one instance of a general or regions batch, as "broad" (floors and the floors
// of tables; walls keep their demands by connection type). Draws from `own` first: the slot's Q
// and what else it draws follow.
FrameRules withDrawnDemands(FrameRules rules, FrameKind kind, Rng& own) {
    if (kind != FrameKind::Wall) {
        rules.floor.demandMin = 2;
        rules.floor.demandMax = own.uniformInt(8, 20);
        rules.floor.demandDraw = own.bernoulli(0.5) ? DemandDraw::PerInstance : DemandDraw::PerTask;
    }
    return rules;
}

// Frame `index` of `rules` inside a workcell of `family`, priced by the oracle's path costs, or
// nothing where the family cannot clutter that frame reachably (or voxels close a gap): the
// caller's next draw then, deterministically.
std::optional<Instance> clutteredFrame(const FrameRules& rules, WorkcellFamily family, std::uint64_t seed, int index) {
    WorkcellRules workcellRules;
    workcellRules.frame = rules;
    CostMapOptions options;
    options.threads = 1;
    try {
        const Workcell w = WorkcellGenerator(workcellRules).generate(family, seed, index);
        return OracleCostBuilder().build(w, options).instance(w);
    } catch (const Error&) {
        return std::nullopt;
    }
}

// Slot `slot` of a general batch: the first of its own draws whose frame has the batch's size
// (floors hit even counts only, walls and tables vary around the target), or nothing when a
// rarely hit size is not met within the bounded draws. Every slot draws from streams of its own,
// so any slice of a batch is made without the slots before it.
constexpr int kDrawsPerSlot = 400;
std::optional<Instance> generalSlot(std::uint64_t seed, int slot, int size, const FrameRules& rules, FrameKind kind,
                                    const GeneralDistribution& g, double clutteredShare, const std::vector<WorkcellFamily>& families) {
    for (int attempt = 0; attempt < kDrawsPerSlot; ++attempt) {
        const int i = slot * kDrawsPerSlot + attempt;
        Rng own(seed, 0x10000ULL + static_cast<std::uint64_t>(i));
        const FrameRules r = withDrawnDemands(rules, kind, own);
        const int capacity = own.uniformInt(g.minCapacity, g.maxCapacity);
        const bool cluttered = !families.empty() && own.uniform01() < clutteredShare;
        const WorkcellFamily family = families[static_cast<size_t>(own.uniformInt(0, static_cast<int>(families.size()) - 1))];
        const Frame frame = FrameGenerator(r).frame(seed, i);
        if (size >= 0 && static_cast<int>(frame.tasks.size()) != size) continue;
        if (!cluttered) return FrameGenerator(r).instance(seed, i).withCapacity(capacity);
        if (std::optional<Instance> instance = clutteredFrame(r, family, seed, i)) return instance->withCapacity(capacity);
    }
    return std::nullopt;
}

// Slots first .. first + count - 1 of the batch of `seed`: one frame kind and size for the whole
// batch (the size of slot 0's first frame).
std::vector<Instance> generalBatch(std::uint64_t seed, int first, int count, const GeneralDistribution& g, double clutteredShare,
                                   const std::vector<WorkcellFamily>& families, SizedRulesCache& sizes) {
    Rng rng(seed, 0x6E);
    const FrameKind kind = drawFrameKind(rng, g);
    // Tables of several frames hold at least 2 x 10 tasks.
    const int tasks = rng.uniformInt(kind == FrameKind::Multi ? std::max(20, g.minTasks) : g.minTasks, std::max(g.maxTasks, 20));
    const FrameRules rules = sizes.rules(kind, tasks);
    const int size = static_cast<int>(FrameGenerator(rules).frame(seed, 0).tasks.size());
    std::vector<Instance> out;
    for (int slot = first; slot < first + count; ++slot)
        if (std::optional<Instance> instance = generalSlot(seed, slot, size, rules, kind, g, clutteredShare, families)) out.push_back(std::move(*instance));
    if (out.empty() && count > 0 && first == 0)
        throw InternalError("general distribution: no frame of " + std::to_string(tasks) + " tasks in the draws");
    return out;
}
// How a batch of region runs is drawn: the run lengths, and whether a run is one magazine (its
// end tasks split, Q its nails) or whole demands under the frame's Q.
struct RunShape {
    int minTasks, maxTasks;
    bool oneMagazine;  // the run's nails fill `magazines` magazines exactly (its end tasks split)
    std::uint64_t stream;
    int magazines = 1;
};
// "regions": runs of about 30 tasks, as region decoding first cut them.
constexpr RunShape kSeveralMagazineRuns{22, 40, false, 0x7E};
// "magazines": one magazine of a cut, as decoding hands it now: 15-50 tasks at Q 50..150.
constexpr RunShape kOneMagazineRuns{15, 50, true, 0x7F};
// A cut of m magazines per region: m times as many tasks, its own stream (one magazine's draws stay).
RunShape magazineRuns(int magazines) {
    if (magazines == 1) return kOneMagazineRuns;
    return {kOneMagazineRuns.minTasks * magazines, kOneMagazineRuns.maxTasks * magazines, true,
            0x80ULL + static_cast<std::uint64_t>(magazines), magazines};
}

// Slots first .. first + count - 1 of a regions batch: one frame kind, frame size and region size
// per batch; each slot its own frame (withDrawnDemands, then Q) and a run of
// that many consecutive tasks of its region order, at a random place.
std::vector<Instance> regionsBatch(std::uint64_t seed, int first, int count, const GeneralDistribution& g, double clutteredShare,
                                   const std::vector<WorkcellFamily>& families, SizedRulesCache& sizes, const RunShape& shape) {
    Rng rng(seed, shape.stream);
    const FrameKind kind = drawFrameKind(rng, g);
    const int tasks = rng.uniformInt(std::max(g.minTasks, shape.maxTasks), std::max(g.maxTasks, shape.maxTasks));
    const int regionTasks = rng.uniformInt(shape.minTasks, shape.maxTasks);
    const FrameRules& rules = sizes.rules(kind, tasks);
    std::vector<Instance> out;
    for (int slot = first; slot < first + count; ++slot) {
        Rng own(seed, 0x20000ULL + static_cast<std::uint64_t>(slot));
        const FrameRules r = withDrawnDemands(rules, kind, own);
        const int capacity = own.uniformInt(g.minCapacity, g.maxCapacity);
        // Drawn only where some frames are cluttered: open runs stay the draws they were.
        const bool cluttered = clutteredShare > 0 && !families.empty() && own.uniform01() < clutteredShare;
        const WorkcellFamily family =
            cluttered ? families[static_cast<size_t>(own.uniformInt(0, static_cast<int>(families.size()) - 1))] : WorkcellFamily::Open;
        // Walls and tables vary around their target, some below the region size: the slot's next
        // frame then (its own indices, so a slice is still made alone); so is a workcell whose
        // family cannot clutter the frame reachably.
        const FrameGenerator generator(r);
        std::optional<Instance> frame;
        for (int attempt = 0; attempt < kDrawsPerSlot && !frame; ++attempt) {
            const int index = slot * kDrawsPerSlot + attempt;
            if (!cluttered) {
                Instance drawn = generator.instance(seed, index);
                if (drawn.numTasks() >= regionTasks) frame = drawn.withCapacity(capacity);
                continue;
            }
            if (static_cast<int>(generator.frame(seed, index).tasks.size()) < regionTasks) continue;
            std::optional<Instance> drawn = clutteredFrame(r, family, seed, index);
            if (drawn && drawn->numTasks() >= regionTasks) frame = drawn->withCapacity(capacity);
        }
        if (!frame) throw InternalError("regions distribution: no frame of " + std::to_string(regionTasks) + " tasks or more in the draws");
        const std::vector<int> order = regionOrder(*frame);
        const int from = own.uniformInt(0, static_cast<int>(order.size()) - regionTasks);
        Region region;
        region.tasks.assign(order.begin() + from, order.begin() + from + regionTasks);
        for (const int task : region.tasks) region.nails.push_back(frame->demand(task));
        if (!shape.oneMagazine) {
            out.push_back(regionInstance(*frame, region, 0));
            continue;
        }
        // A magazine's cut falls inside a task at both ends: they keep part of their nails.
        region.nails.front() = own.uniformInt(1, region.nails.front());
        region.nails.back() = own.uniformInt(1, region.nails.back());
        int nails = 0;
        for (const int n : region.nails) nails += n;
        out.push_back(regionInstance(*frame, region, 0).withCapacity((nails + shape.magazines - 1) / shape.magazines));
    }
    return out;
}
}  // namespace

InstanceStream trainingDistribution(const std::string& name, const FloorFrameRules& paper,
                                    const std::vector<WorkcellFamily>& families, const GeneralDistribution& general) {
    if (name == "general") {
        general.validate();
        auto sizes = std::make_shared<SizedRulesCache>();
        // Every slot draws on its own: a rank makes its slice alone.
        const double share = general.clutteredShareFor(name);
        return [general, share, families, sizes](std::uint64_t seed, int first, int count) {
            return generalBatch(seed, first, count, general, share, families, *sizes);
        };
    }
    if (name == "regions") {
        general.validate();
        auto sizes = std::make_shared<SizedRulesCache>();
        const double share = general.clutteredShareFor(name);
        return [general, share, families, sizes](std::uint64_t seed, int first, int count) {
            return regionsBatch(seed, first, count, general, share, families, *sizes, kSeveralMagazineRuns);
        };
    }
    if (name == "magazines") {
        general.validate();
        auto sizes = std::make_shared<SizedRulesCache>();
        const double share = general.clutteredShareFor(name);
        const RunShape shape = magazineRuns(general.runMagazines);
        return [general, share, families, sizes, shape](std::uint64_t seed, int first, int count) {
            return regionsBatch(seed, first, count, general, share, families, *sizes, shape);
        };
    }
    if (name == "paper") {
        return [paper](std::uint64_t seed, int first, int count) {
            const FloorFrameGenerator generator(paper);
            std::vector<Instance> out;
            for (int i = first; i < first + count; ++i) out.push_back(generator.instance(seed, i));
            return out;
        };
    }
    if (name == "broad") {
        return [paper](std::uint64_t seed, int first, int count) {
            std::vector<Instance> out;
            Rng rng(seed, 0xB);
            // The rules of instance i come from the i-th draws of one stream: the ones before
            // `first` are drawn (cheap) and dropped.
            for (int i = 0; i < first + count; ++i) {
                FloorFrameRules r = paper;
                r.capacityNails = rng.uniformInt(50, 150);
                r.demandMin = 2;
                r.demandMax = 20;
                r.demandDraw = rng.bernoulli(0.5) ? DemandDraw::PerInstance : DemandDraw::PerTask;
                if (i >= first) out.push_back(FloorFrameGenerator(r).instance(seed, i));
            }
            return out;
        };
    }
    if (name == "cluttered") {
        if (families.empty()) throw InputError("the cluttered distribution needs at least one workcell family");
        return [paper, families](std::uint64_t seed, int first, int count) {
            WorkcellRules rules;
            rules.frame = paper;
            const WorkcellGenerator generator(rules);
            const OracleCostBuilder oracle;  // ~1 ms per workcell
            std::vector<Instance> out;
            Rng rng(seed, 0xC);
            CostMapOptions options;
            options.threads = 1;
            for (int i = 0; i < first + count; ++i) {
                const WorkcellFamily f = families[static_cast<size_t>(rng.uniformInt(0, static_cast<int>(families.size()) - 1))];
                if (i < first) continue;
                // A rare draw whose voxel-snapped obstacles close a gap the generator's grid check
                // saw open is redrawn in its own slot from another seed: instance i never depends
                // on earlier slots (a rank draws only its slice).
                for (std::uint64_t attempt = 0;; ++attempt) {
                    const Workcell w = generator.generate(f, attempt == 0 ? seed : seed ^ (0x9E3779B97F4A7C15ULL * attempt), i);
                    try {
                        out.push_back(oracle.build(w, options).instance(w));
                        break;
                    } catch (const InputError&) {
                        if (attempt == 100) throw;  // a family that never generates: not a rare draw
                    }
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
