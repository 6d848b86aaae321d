#include "TorchPolicySolver.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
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
#include "gantryplan/highlevel/policy/DecodePlan.h"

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
                                     const std::vector<std::filesystem::path>& regionModelFiles)
    : name_(std::move(name)), decode_(decode) {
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
    Stopwatch clock;
    // Each instance's plan (DecodePlan.h), run all together: the readings of every instance by one
    // model are one request, whose instances of one size share batches.
    std::vector<DecodePlan> plans(instances.size());
    parallelFor(instances.size(), decode_.threads,
                [&](size_t i, int) { plans[i] = planDecode(*instances[i], decode_, static_cast<int>(regionModels_.size())); });
    std::vector<Instance> turned;  // the turned copies the plans read (the plans are the same node sequences)
    turned.reserve(instances.size());
    std::vector<const Instance*> frames = instances;
    for (size_t i = 0; i < instances.size(); ++i)
        if (plans[i].turned) {
            turned.push_back(instances[i]->withAxesSwapped());
            frames[i] = &turned.back();
        }
    // The parts to decode: whole frames and the regions of every cut, each with the readings' models.
    struct Part {
        size_t instance;
        size_t reading;  // into plans[instance].readings
        int region;      // -1: the whole frame
    };
    std::deque<Instance> regionParts;  // the regions' instances (stable addresses)
    std::vector<Part> parts;
    std::vector<const Instance*> partInstance;
    std::vector<int> partPadding;
    for (size_t i = 0; i < instances.size(); ++i) {
        const size_t first = parts.size();
        int largest = 0;
        for (size_t r = 0; r < plans[i].readings.size(); ++r) {
            const DecodeReading& reading = plans[i].readings[r];
            if (reading.kind == DecodeReading::Kind::Whole) {
                parts.push_back({i, r, -1});
                partInstance.push_back(frames[i]);
                continue;
            }
            for (size_t k = 0; k < reading.regions.size(); ++k) {
                regionParts.push_back(regionInstance(*frames[i], reading.regions[k], static_cast<int>(k)));
                parts.push_back({i, r, static_cast<int>(k)});
                partInstance.push_back(&regionParts.back());
                if (reading.padded) largest = std::max(largest, policyNodes(regionParts.back()));
            }
        }
        for (size_t k = first; k < parts.size(); ++k) partPadding.push_back(parts[k].region >= 0 ? largest : 0);
    }
    // Request 0: whole frames by the frame model; request 1 + m: the regions region model m decodes.
    std::vector<DecodeRequest> requests(1 + regionModels_.size());
    requests[0].model = model_.get();
    for (size_t m = 0; m < regionModels_.size(); ++m) requests[1 + m].model = regionModels_[m].get();
    std::vector<std::vector<size_t>> partsOf(requests.size());
    for (size_t k = 0; k < parts.size(); ++k) {
        const DecodeReading& reading = plans[parts[k].instance].readings[parts[k].reading];
        for (const int m : reading.models) {
            const size_t q = parts[k].region < 0 ? 0 : 1 + static_cast<size_t>(m);
            partsOf[q].push_back(k);
            requests[q].instances.push_back(partInstance[k]);
            requests[q].maxStarts.push_back(reading.maxStarts);
            requests[q].paddedNodes.push_back(partPadding[k]);
            requests[q].augmentations.push_back(reading.symmetries);
        }
    }
    std::vector<std::vector<SolveResult>> decoded = decodeWhole(requests, options);
    // Each part's shortest tours over its models (the first on a tie): a region's tours serve its
    // nails alone, so the shortest per region is the shortest combination.
    std::vector<SolveResult> partResults(parts.size());
    std::vector<bool> decodedPart(parts.size(), false);
    for (size_t q = 0; q < requests.size(); ++q)
        for (size_t j = 0; j < partsOf[q].size(); ++j) {
            const size_t k = partsOf[q][j];
            if (!decodedPart[k] || decoded[q][j].cost < partResults[k].cost - 1e-9)
                partResults[k] = std::move(decoded[q][j]), decodedPart[k] = true;
        }
    // Each reading's plan: the whole decode, or its regions' tours lifted into the frame.
    std::vector<std::vector<Solution>> readingPlans(instances.size());
    for (size_t i = 0; i < instances.size(); ++i) readingPlans[i].resize(plans[i].readings.size());
    for (size_t k = 0; k < parts.size(); ++k) {
        const Part& part = parts[k];
        Solution& plan = readingPlans[part.instance][part.reading];
        if (part.region < 0) {
            plan = std::move(partResults[k].solution);
            continue;
        }
        const DecodeReading& reading = plans[part.instance].readings[part.reading];
        // A continued plan's first tour is the start's: empty when its magazine was (no region continues it).
        if (part.region == 0 && instances[part.instance]->hasStart() && !reading.regions.front().continuesStart)
            plan.tours.emplace_back();
        for (Tour& tour : liftRegionSolution(reading.regions[static_cast<size_t>(part.region)], partResults[k].solution).tours)
            plan.tours.push_back(std::move(tour));
    }
    // Each frame's shortest plan over its readings (the earlier one on a tie).
    const double seconds = clock.seconds() / std::max<size_t>(1, instances.size());
    std::vector<SolveResult> results(instances.size());
    for (size_t i = 0; i < instances.size(); ++i) {
        SolveResult& result = results[i];
        result.stats.solver = name_;
        result.stats.status = SolveStatus::Feasible;
        bool planned = false;
        for (size_t r = 0; r < readingPlans[i].size(); ++r) {
            const double cost = solutionCost(*instances[i], readingPlans[i][r]);
            if (planned && cost >= result.cost - 1e-9) continue;
            result.solution = std::move(readingPlans[i][r]);
            result.cost = cost;
            planned = true;
            if (plans[i].readings[r].kind != DecodeReading::Kind::Whole) {
                const size_t count = plans[i].readings[r].regions.size();
                result.stats.solver = name_ + " (" + std::to_string(count) + (count == 1 ? " region)" : " regions)");
            } else
                result.stats.solver = name_;
        }
        result.stats.seconds = seconds;
    }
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
            byKey[{padded > 0 ? padded : policyNodes(*request.instances[i]), padded > 0, augmentations,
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
                                    const std::vector<std::filesystem::path>& regionModelFiles) {
    return std::make_unique<TorchPolicySolver>(name, modelFile, decode, regionModelFiles);
}

const PolicyPluginApi kPlugin{kPolicyPluginVersion, makeDecoder, setTorchComputeThreads, trainPolicyWithTorch,
                              exportPolicyWithTorch};
}  // namespace

}  // namespace gantryplan

extern "C" const gantryplan::PolicyPluginApi* gantryplan_policy_plugin() { return &gantryplan::kPlugin; }
