#include "TorchPolicySolver.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "PolicyPlugin.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/highlevel/policy/Trainer.h"
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "ComputeThreads.h"
#include "ModelFile.h"
#include "Rollout.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/ParallelFor.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/highlevel/SolverRegistry.h"

namespace gantryplan {

namespace {
std::once_flag defaultThreads, allocatorSettings;

// A batch of 256 paper instances makes about 50 MB of encoder temporaries per layer (the widest
// 10 MB). glibc serves them from fresh mmap'd pages or trims its heap after them, so every batch
// page-faults its temporaries in again: measured on this project's 2-core VM, greedy on that batch
// took 150 ms or 400 ms (bimodal) by default and 150 ms every time with these two settings.
// Process-wide (as the compute threads are); left alone when the user tuned malloc themselves.
void keepFreedMemoryForTheNextBatch() {
#if defined(__GLIBC__)
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    if (std::getenv("MALLOC_MMAP_THRESHOLD_") || std::getenv("MALLOC_TRIM_THRESHOLD_") ||
        (tunables && std::strstr(tunables, "malloc")))
        return;
    mallopt(M_MMAP_THRESHOLD, 32 << 20);   // blocks below 32 MB from the heap (the default adapts up to that)
    mallopt(M_TRIM_THRESHOLD, 128 << 20);  // keep up to 128 MB freed at the top of the heap
#endif
}
}  // namespace

void setTorchComputeThreads(int threads) {
    std::call_once(defaultThreads, [] {});  // an explicit choice wins over the default
    policy::setComputeThreads(threads);
}

struct TorchPolicySolver::Model {
    // The module holder is a shared handle: inference through a const Model is fine (eval mode,
    // no gradients, nothing cached in the module).
    policy::AttentionModel net{nullptr};
};

TorchPolicySolver::TorchPolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                                     const std::vector<std::filesystem::path>& regionModelFiles,
                                     const std::vector<std::filesystem::path>& wideRegionModelFiles)
    : name_(std::move(name)), decode_(decode) {
    if (decode_.wideCutMagazines < 0 || (decode_.wideCutMagazines > 0 && wideRegionModelFiles.empty()))
        throw InputError(name_ + ": a cut of " + std::to_string(decode_.wideCutMagazines) +
                         " magazines per region needs its own region models (none given)");
    std::call_once(defaultThreads, [] { policy::setComputeThreads(1); });
    std::call_once(allocatorSettings, keepFreedMemoryForTheNextBatch);
    auto load = [](const std::filesystem::path& file) {
        auto m = std::make_shared<Model>();
        m->net = policy::loadModel(file);
        m->net->eval();
        return m;
    };
    model_ = load(modelFile);
    for (const std::filesystem::path& file : regionModelFiles) regionModels_.push_back(file == modelFile ? model_ : load(file));
    if (regionModels_.empty()) regionModels_.push_back(model_);
    if (decode_.wideCutMagazines > 0)
        for (const std::filesystem::path& file : wideRegionModelFiles) wideRegionModels_.push_back(load(file));
}

TorchPolicySolver::~TorchPolicySolver() = default;

SolveResult TorchPolicySolver::solve(const Instance& instance, const SolveOptions& options) const {
    return solveBatch({&instance}, options).front();
}

namespace {
// The first moves a multistart rollout may begin with: to every task owed nails, at most
// `maxStarts` of them (0 = all) evenly spread over the task order (generators number tasks along
// the frame, so the spread covers the frame), and from a continued plan's start also straight to
// the storage (only that when the magazine is empty).
std::vector<int64_t> startTasks(const Instance& instance, int maxStarts) {
    std::vector<int64_t> s;
    if (instance.hasStart()) s.push_back(0);
    for (int i = 1; i <= instance.numTasks() && instance.firstTourCapacity() > 0; ++i)
        if (instance.demand(i) > 0) s.push_back(i);
    if (maxStarts <= 0 || static_cast<int>(s.size()) <= maxStarts) return s;
    std::vector<int64_t> spread;
    for (int k = 0; k < maxStarts; ++k) spread.push_back(s[static_cast<size_t>(k) * s.size() / static_cast<size_t>(maxStarts)]);
    return spread;
}

// A rollout's tours; from a start state the first tour is the one from the start, empty when the
// rollout went to the storage first.
Solution decodeFor(const Instance& instance, const policy::Rollout& r, int row) {
    Solution solution = policy::decodeSolution(r, row);
    if (instance.hasStart() && r.actions.front()[row].item<int64_t>() == 0) solution.tours.insert(solution.tours.begin(), Tour{});
    return solution;
}

// Rows per instance stay together: instance i owns rows [i * perInstance, (i + 1) * perInstance).
struct Best {
    double cost = std::numeric_limits<double>::infinity();
    Solution solution;
};

// The rollout's rows from `offset` on are those of `batch` (a stacked rollout's model).
void keepBest(const policy::Rollout& r, int64_t offset, const policy::PolicyBatch& batch,
              const std::vector<const Instance*>& instances, int perInstance, std::vector<Best>& best) {
    const torch::Tensor metres =
        (r.cost.narrow(0, offset, batch.size()) * batch.scale).view({static_cast<int64_t>(instances.size()), perInstance});
    const torch::Tensor rows = metres.argmin(1);
    for (size_t i = 0; i < instances.size(); ++i) {
        const int row = static_cast<int>(offset) + static_cast<int>(i) * perInstance +
                        static_cast<int>(rows[static_cast<int64_t>(i)].item<int64_t>());
        Solution candidate = decodeFor(*instances[i], r, row);
        const double c = solutionCost(*instances[i], candidate);
        if (c < best[i].cost) best[i].cost = c, best[i].solution = std::move(candidate);
    }
}
}  // namespace

std::vector<SolveResult> TorchPolicySolver::solveBatch(const std::vector<const Instance*>& instances,
                                                       const SolveOptions& options) const {
    // Turned copies where the models read an instance turned; the plans are the same node sequences.
    std::vector<Instance> turned;
    turned.reserve(instances.size());
    std::vector<const Instance*> oriented = instances;
    for (const Instance*& instance : oriented)
        if (decode_.turnRowsAlongX && policyReadsTurned(*instance)) {
            turned.push_back(instance->withAxesSwapped());
            instance = &turned.back();
        }
    return solveOriented(oriented, options);
}

std::vector<SolveResult> TorchPolicySolver::solveOriented(const std::vector<const Instance*>& instances,
                                                          const SolveOptions& options) const {
    // Frames decoded whole read under wholeFrameAugmentations symmetries from their size or their
    // path costs on (and so are the regions of a frame decoded both ways, below).
    auto readWholeMore = [&](const Instance& frame) {
        return decode_.wholeFrameAugmentations > 0 &&
               (frame.numTasks() >= decode_.wholeFrameAugmentationsFromTasks || !frame.isEuclideanFromCoordinates());
    };
    auto wholeRequest = [&](std::vector<const Instance*> frames) {
        DecodeRequest request{model_.get(), std::move(frames), {}, {}, {}};
        for (const Instance* frame : request.instances) {
            request.maxStarts.push_back(decode_.maxStarts);
            request.augmentations.push_back(readWholeMore(*frame) ? decode_.wholeFrameAugmentations : decode_.augmentations);
        }
        return request;
    };
    if (decode_.regionsFromTasks <= 0) return decodeWhole({wholeRequest(instances)}, options).front();
    Stopwatch clock;
    // Every instance as its regions (of each of its cuts) and/or itself, all decoded in one call:
    // regions of one size share batches.
    struct Cut {
        size_t instance;
        std::vector<Region> regions;
        bool further;  // not the frame's first cut
        bool wide;     // of wideCutMagazines magazines per region, for the wide region models alone
        bool strip;    // along one of stripOrders
    };
    std::vector<std::vector<Cut>> cutsOf(instances.size());
    std::vector<Instance> parts;         // the regions, in `owner` order
    std::vector<int> partStarts;         // their multistart bounds: regionMaxStarts where the frame has several
    std::vector<int> partPadding;        // their padded node counts (0 = unpadded)
    std::vector<int> partAugmentations;  // the symmetries they are read under
    std::vector<const Instance*> whole;
    std::vector<int> wholeIndex(instances.size(), -1);  // the instance's row in `whole`, -1 if not decoded whole
    std::vector<const Cut*> cuts;                       // every instance's cuts, instance by instance
    std::vector<std::pair<size_t, int>> owner;          // (cut, region) of each part
    // Path-cost frames decoded in regions alone, read fully (DecodeOptions::pathCostFramesReadFully).
    auto readFully = [&](const Instance& frame) {
        return decode_.pathCostFramesReadFully && !frame.isEuclideanFromCoordinates() &&
               decodesInRegions(frame, decode_.regionsFromTasks);
    };
    auto cut = [&](const Instance& instance) {
        return decodesInRegions(instance, decode_.regionsFromTasks) || (decode_.regionsBelowToo && instance.hasCoordinates());
    };
    // One magazine per region; a frame of one magazine is one region, still the region model's.
    parallelFor(instances.size(), decode_.threads, [&](size_t i, int) {
        if (!cut(*instances[i])) return;
        const int count = std::max(1, instances[i]->minimumTours());
        // Further cuts only for frames decoded in regions alone (smaller ones are also decoded whole).
        const bool alone = decodesInRegions(*instances[i], decode_.regionsFromTasks);
        const int cutCount = alone ? std::max(1, decode_.cuts) : 1;
        std::vector<std::vector<int>> orders = regionOrders(*instances[i], cutCount);
        const size_t tourOrders = orders.size();
        const int stripsFrom = readFully(*instances[i]) ? decode_.regionsFromTasks : decode_.stripCutsFromTasks;
        if (alone && count > 1 && stripsFrom > 0 && instances[i]->numTasks() >= stripsFrom)
            for (std::vector<int>& order : stripOrders(*instances[i])) orders.push_back(std::move(order));
        for (const std::vector<int>& order : orders)
            cutsOf[i].push_back(
                {i, cutRegions(*instances[i], count, order), !cutsOf[i].empty(), false, cutsOf[i].size() >= tourOrders});
        const int wide = decode_.wideCutMagazines;
        if (wide > 1 && count > 1 && alone)
            cutsOf[i].push_back({i, cutRegions(*instances[i], (count + wide - 1) / wide, orders.front()), true, true, false});
    });
    const int regionAugmentationsFrom =
        decode_.regionAugmentationsFromTasks > 0 ? decode_.regionAugmentationsFromTasks : decode_.regionsFromTasks;
    for (size_t i = 0; i < instances.size(); ++i) {
        const Instance& instance = *instances[i];
        const bool both = cut(instance) && !decodesInRegions(instance, decode_.regionsFromTasks);
        int augmentations = decode_.regionAugmentations > 0 && instance.numTasks() >= regionAugmentationsFrom
                                ? decode_.regionAugmentations
                                : decode_.augmentations;
        if ((both && readWholeMore(instance)) || (readFully(instance) && decode_.wholeFrameAugmentations > 0))
            augmentations = decode_.wholeFrameAugmentations;
        if (cutsOf[i].empty() || both) {
            wholeIndex[i] = static_cast<int>(whole.size());
            whole.push_back(&instance);
        }
        // A frame decoded in regions alone: the regions of its one-magazine cuts padded to their
        // largest, one batch per model, and those of its wide cut to theirs. Not in multistart,
        // whose regions' start sets differ anyway (each would be padded alone).
        for (const bool wide : {false, true}) {
            const size_t firstPart = parts.size();
            for (const Cut& c : cutsOf[i]) {
                if (c.wide != wide) continue;
                for (size_t r = 0; r < c.regions.size(); ++r) {
                    parts.push_back(regionInstance(instance, c.regions[r], static_cast<int>(r)));
                    partStarts.push_back(c.regions.size() > 1 && decode_.regionMaxStarts > 0 ? decode_.regionMaxStarts
                                                                                             : decode_.maxStarts);
                    owner.emplace_back(cuts.size(), static_cast<int>(r));
                }
                cuts.push_back(&c);
            }
            int largest = 0;
            if (decode_.padRegions && !decode_.multiStart && wholeIndex[i] < 0 && parts.size() - firstPart > 1)
                for (size_t k = firstPart; k < parts.size(); ++k) largest = std::max(largest, policy::policyNodes(parts[k]));
            partPadding.resize(parts.size(), largest);
        }
        partAugmentations.resize(parts.size(), augmentations);
    }
    // Whole frames by the model, regions by every region model (the first is often the model
    // itself), each region's shortest tours kept: a region's tours serve its nails alone, so the
    // shortest per region is the shortest combination.
    // The regions of small frames (decoded both ways, so also whole: wholeIndex set) only by the
    // first regionModelsBelow models.
    std::vector<DecodeRequest> requests{wholeRequest(whole)};
    // The wide cut's regions only by the wide region models.
    std::vector<std::vector<size_t>> partsOfModel;  // per request after the first, its parts (indices into parts)
    const size_t models = regionModels_.size() + wideRegionModels_.size();
    for (size_t m = 0; m < models && !parts.empty(); ++m) {
        const bool wideModel = m >= regionModels_.size();
        const bool takesSmall = decode_.regionModelsBelow <= 0 || static_cast<int>(m) < decode_.regionModelsBelow;
        const bool takesFurther = decode_.furtherCutModels <= 0 || static_cast<int>(m) < decode_.furtherCutModels;
        const bool takesStrips = takesFurther && (decode_.stripCutModels <= 0 || static_cast<int>(m) < decode_.stripCutModels);
        DecodeRequest request{(wideModel ? wideRegionModels_[m - regionModels_.size()] : regionModels_[m]).get(), {}, {}, {}, {}};
        std::vector<size_t> indices;
        for (size_t k = 0; k < parts.size(); ++k) {
            const Cut& c = *cuts[owner[k].first];
            const bool bounded = (takesFurther || !c.further) && (takesStrips || !c.strip);
            const bool takes = wideModel ? c.wide
                                         : !c.wide && (takesSmall || wholeIndex[c.instance] < 0) &&
                                               (bounded || readFully(*instances[c.instance]));
            if (!takes) continue;
            indices.push_back(k);
            request.instances.push_back(&parts[k]);
            request.maxStarts.push_back(partStarts[k]);
            request.paddedNodes.push_back(partPadding[k]);
            request.augmentations.push_back(partAugmentations[k]);
        }
        if (indices.empty()) continue;
        partsOfModel.push_back(std::move(indices));
        requests.push_back(std::move(request));
    }
    std::vector<std::vector<SolveResult>> decoded = decodeWhole(requests, options);
    const std::vector<SolveResult>& wholeResults = decoded.front();
    // Every part is decoded by at least one model (the first region model takes every one-magazine
    // part: regionModelsBelow and furtherCutModels 0 or at least 1; the first wide one every wide part).
    std::vector<SolveResult> regionResults(parts.size());
    std::vector<bool> decodedPart(parts.size(), false);
    for (size_t m = 0; m < partsOfModel.size(); ++m)
        for (size_t j = 0; j < partsOfModel[m].size(); ++j) {
            const size_t k = partsOfModel[m][j];
            if (!decodedPart[k] || decoded[m + 1][j].cost < regionResults[k].cost - 1e-9)
                regionResults[k] = std::move(decoded[m + 1][j]), decodedPart[k] = true;
        }
    std::vector<Solution> cutSolutions(cuts.size());
    for (size_t k = 0; k < owner.size(); ++k) {
        const auto [c, r] = owner[k];
        const Cut& frameCut = *cuts[c];
        // A continued plan's first tour is the start's: empty when its magazine was (no region continues it).
        if (r == 0 && instances[frameCut.instance]->hasStart() && !frameCut.regions.front().continuesStart)
            cutSolutions[c].tours.emplace_back();
        for (Tour& tour : liftRegionSolution(frameCut.regions[static_cast<size_t>(r)], regionResults[k].solution).tours)
            cutSolutions[c].tours.push_back(std::move(tour));
    }
    const double seconds = clock.seconds() / std::max<size_t>(1, instances.size());
    std::vector<SolveResult> results(instances.size());
    std::vector<bool> planned(instances.size(), false);
    for (size_t i = 0; i < instances.size(); ++i)
        if (wholeIndex[i] >= 0) results[i] = wholeResults[static_cast<size_t>(wholeIndex[i])], planned[i] = true;
    // Each frame's shortest plan: its whole decode or one of its cuts (the earlier one on a tie).
    for (size_t c = 0; c < cuts.size(); ++c) {
        const size_t i = cuts[c]->instance;
        const double cutCost = solutionCost(*instances[i], cutSolutions[c]);
        if (planned[i] && cutCost >= results[i].cost - 1e-9) continue;
        const size_t count = cuts[c]->regions.size();
        results[i].solution = std::move(cutSolutions[c]);
        results[i].cost = cutCost;
        results[i].stats.solver = name_ + " (" + std::to_string(count) + (count == 1 ? " region)" : " regions)");
        results[i].stats.status = SolveStatus::Feasible;
        planned[i] = true;
    }
    for (SolveResult& result : results) result.stats.seconds = seconds;
    return results;
}

std::vector<std::vector<SolveResult>> TorchPolicySolver::decodeWhole(const std::vector<DecodeRequest>& requests,
                                                                     const SolveOptions& options) const {
    Stopwatch clock;
    // A job: instances of one request that decode together because their rows line up (the same
    // number of nodes, symmetries and start tasks), at most a chunk of rollout rows. Small chunks keep
    // a decoding step's tensors in cache: on 1024 paper frames (one thread) greedy decoded 1233 /s
    // in chunks of 4096 rows, 1973 /s in chunks of 256 (128: the same), greedy8 51 -> 246 /s; the
    // tours do not depend on it (docs/experiments/policy-decoding.md, "Decoding on two threads").
    constexpr size_t kChunkRows = 256;
    struct Job {
        size_t request;
        std::vector<size_t> members;
        std::vector<int64_t> starts;  // multistart's; empty otherwise
        size_t rowsPerInstance;
        double work;      // rows x nodes^2, to start the largest first
        int paddedNodes;  // 0: the members' own size
        int augmentations;
    };
    std::vector<Job> groups;  // each request's instances of one size and start set
    double totalWork = 0;
    for (size_t q = 0; q < requests.size(); ++q) {
        const DecodeRequest& request = requests[q];
        // Instances decode together with the same node count, padded or not, the same symmetries,
        // and in multistart the same start set. Key: (nodes, padded, symmetries, starts).
        std::map<std::tuple<int, bool, int, std::vector<int64_t>>, std::vector<size_t>> byKey;
        for (size_t i = 0; i < request.instances.size(); ++i) {
            std::vector<int64_t> starts = startTasks(*request.instances[i], request.maxStarts[i]);
            if (starts.empty()) continue;  // nothing to deliver: no tours
            const int padded = request.paddedNodes.empty() ? 0 : request.paddedNodes[i];
            const int augmentations =
                std::max(1, request.augmentations.empty() ? decode_.augmentations : request.augmentations[i]);
            byKey[{padded > 0 ? padded : policy::policyNodes(*request.instances[i]), padded > 0, augmentations,
                   decode_.multiStart ? std::move(starts) : std::vector<int64_t>{}}]
                .push_back(i);
        }
        for (auto& [key, members] : byKey) {
            const auto& [nodes, padded, A, starts] = key;
            // Rollout rows per instance: greedy A, multistart A x starts, sampling A x samples.
            const int rows = A * std::max({1, decode_.multiStart ? static_cast<int>(starts.size()) : 1, decode_.samples});
            const double work = static_cast<double>(members.size()) * rows * nodes * nodes;
            totalWork += work;
            groups.push_back({q, std::move(members), starts, static_cast<size_t>(rows), work, padded ? nodes : 0, A});
        }
    }
    // A group decodes in even pieces of at most a chunk of rows each and, with several threads, of
    // at most a thread's share of all the work, so that no one job holds the others up (an
    // instance's tours do not depend on the batch it decodes in).
    std::vector<Job> pieces;
    for (const Job& group : groups) {
        const size_t n = group.members.size();
        const size_t perChunk = std::max<size_t>(1, kChunkRows / group.rowsPerInstance);
        const size_t forThreads =
            decode_.threads > 1 ? static_cast<size_t>(std::ceil(group.work * decode_.threads / std::max(totalWork, 1e-9) - 1e-9))
                                : 1;
        const size_t count = std::max((n + perChunk - 1) / perChunk, std::min(n, forThreads));
        for (size_t p = 0; p < count; ++p) {
            const size_t from = n * p / count, to = n * (p + 1) / count;
            pieces.push_back({group.request,
                              std::vector<size_t>(group.members.begin() + static_cast<std::ptrdiff_t>(from),
                                                  group.members.begin() + static_cast<std::ptrdiff_t>(to)),
                              group.starts, group.rowsPerInstance,
                              group.work * static_cast<double>(to - from) / static_cast<double>(n), group.paddedNodes,
                              group.augmentations});
        }
    }
    // Pieces of different models on the same instances (the regions models on a frame's regions)
    // decode as one stack: each model encodes the batch, and their greedy steps run as one
    // (stackedInferenceRollout), up to a thread's share of the models in a stack. Multistart and
    // sampling rollouts stay per model.
    struct Stack {
        std::vector<size_t> pieces;  // into `pieces`, one per model
        double work = 0;
    };
    std::vector<Stack> stacks;
    {
        std::map<std::tuple<std::vector<const Instance*>, int, int, std::vector<int64_t>>, std::vector<size_t>> alike;
        std::vector<std::vector<size_t>> order;  // each key's pieces, by their first piece (the map orders by pointers)
        for (size_t j = 0; j < pieces.size(); ++j) {
            std::vector<const Instance*> members;
            for (size_t i : pieces[j].members) members.push_back(requests[pieces[j].request].instances[i]);
            alike[{std::move(members), pieces[j].paddedNodes, pieces[j].augmentations, pieces[j].starts}].push_back(j);
        }
        for (auto& [key, js] : alike) order.push_back(js);
        std::sort(order.begin(), order.end());
        for (const std::vector<size_t>& js : order) {
            // Models of one architecture stack; others (a hand-made mix of files) decode alone.
            std::vector<std::vector<size_t>> byArchitecture;
            for (size_t j : js) {
                const policy::AttentionModelImpl& net = *requests[pieces[j].request].model->net;
                auto same = std::find_if(byArchitecture.begin(), byArchitecture.end(), [&](const std::vector<size_t>& a) {
                    return requests[pieces[a.front()].request].model->net->decodesAlike(net);
                });
                if (same == byArchitecture.end())
                    byArchitecture.push_back({j});
                else
                    same->push_back(j);
            }
            for (const std::vector<size_t>& a : byArchitecture) {
                const size_t perStack = (a.size() + static_cast<size_t>(std::max(1, decode_.threads)) - 1) /
                                        static_cast<size_t>(std::max(1, decode_.threads));
                for (size_t from = 0; from < a.size(); from += perStack) {
                    Stack stack;
                    for (size_t k = from; k < std::min(a.size(), from + perStack); ++k)
                        stack.pieces.push_back(a[k]), stack.work += pieces[a[k]].work;
                    stacks.push_back(std::move(stack));
                }
            }
        }
    }
    if (decode_.threads > 1)
        std::stable_sort(stacks.begin(), stacks.end(), [](const Stack& a, const Stack& b) { return a.work > b.work; });
    std::vector<std::vector<Best>> best(requests.size());
    for (size_t q = 0; q < requests.size(); ++q) best[q].resize(requests[q].instances.size());
    parallelFor(stacks.size(), decode_.threads, [&](size_t s, int) {
        // Inference mode (thread-local): no autograd bookkeeping (version counters, views) on any tensor of the decode.
        c10::InferenceMode inference;
        const Stack& stack = stacks[s];
        const Job& first = pieces[stack.pieces.front()];
        const int A = first.augmentations;
        std::vector<const Instance*> part;  // the same instances for every piece of the stack
        for (size_t i : first.members) part.push_back(requests[first.request].instances[i]);
        const policy::PolicyBatch batch = policy::makeAugmentedBatch(part, A, first.paddedNodes);  // row i * A + a
        std::vector<policy::AttentionModel> handles;  // shared handles of the stack's models
        std::vector<policy::AttentionModelImpl*> nets;
        std::vector<policy::EncodedBatch> encoded;
        std::vector<std::vector<Best>> partBest(stack.pieces.size(), std::vector<Best>(part.size()));
        for (size_t j : stack.pieces) {
            handles.push_back(requests[pieces[j].request].model->net);
            nets.push_back(handles.back().get());
            encoded.push_back(nets.back()->encode(batch));  // one encoder pass per model
        }
        policy::RolloutOptions greedy;
        greedy.candidates = decode_.candidates;
        const policy::Rollout greedyRollout = policy::stackedInferenceRollout(nets, encoded, batch, greedy);
        const int64_t rows = batch.size();
        for (size_t m = 0; m < nets.size(); ++m) {
            policy::AttentionModel& net = handles[m];
            keepBest(greedyRollout, static_cast<int64_t>(m) * rows, batch, part, A, partBest[m]);
            if (decode_.multiStart) {
                const int R = static_cast<int>(first.starts.size());
                policy::RolloutOptions o = greedy;
                o.forcedFirst = torch::tensor(first.starts, torch::kLong).repeat({static_cast<int64_t>(part.size()) * A});
                keepBest(policy::inferenceRollout(net, policy::repeatEach(encoded[m], R), batch.repeatEach(R), o), 0,
                         batch.repeatEach(R), part, A * R, partBest[m]);
            }
            if (decode_.samples > 0) {
                // One random stream per rollout of an instance (seeded by the options and the decode
                // seed), so an instance samples the same tours alone or in any batch.
                const int S = decode_.samples;
                policy::RolloutRandomStreams streams = policy::RolloutRandomStreams::perBlock(
                    options.seed ^ decode_.seed, static_cast<int64_t>(part.size()), int64_t{A} * S);
                policy::RolloutOptions o = greedy;
                o.choice = policy::Choice::Sample;
                o.topP = decode_.topP;
                o.streams = &streams;
                keepBest(policy::inferenceRollout(net, policy::repeatEach(encoded[m], S), batch.repeatEach(S), o), 0,
                         batch.repeatEach(S), part, A * S, partBest[m]);
            }
            const Job& piece = pieces[stack.pieces[m]];
            for (size_t i = 0; i < part.size(); ++i) best[piece.request][piece.members[i]] = std::move(partBest[m][i]);
        }
    });
    size_t count = 0;
    for (const DecodeRequest& request : requests) count += request.instances.size();
    const double seconds = clock.seconds() / std::max<size_t>(1, count);
    std::vector<std::vector<SolveResult>> results(requests.size());
    for (size_t q = 0; q < requests.size(); ++q) {
        results[q].resize(requests[q].instances.size());
        for (size_t i = 0; i < results[q].size(); ++i) {
            SolveResult& r = results[q][i];
            r.stats.solver = name_;
            r.stats.status = SolveStatus::Feasible;
            r.stats.seconds = seconds;
            r.solution = std::move(best[q][i].solution);
            r.cost = std::isfinite(best[q][i].cost) ? best[q][i].cost : 0.0;
        }
    }
    return results;
}

namespace {
std::unique_ptr<Solver> makeDecoder(const std::string& name, const std::filesystem::path& modelFile, const DecodeOptions& decode,
                                    const std::vector<std::filesystem::path>& regionModelFiles,
                                    const std::vector<std::filesystem::path>& wideRegionModelFiles) {
    return std::make_unique<TorchPolicySolver>(name, modelFile, decode, regionModelFiles, wideRegionModelFiles);
}

const PolicyPluginApi kPlugin{kPolicyPluginVersion, makeDecoder, setTorchComputeThreads, trainPolicyWithTorch,
                              exportPolicyWithTorch};
}  // namespace

}  // namespace gantryplan

extern "C" const gantryplan::PolicyPluginApi* gantryplan_policy_plugin() { return &gantryplan::kPlugin; }
