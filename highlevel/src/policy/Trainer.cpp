#include "gantryplan/highlevel/policy/Trainer.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <optional>
#include <sstream>

#include "ComputeThreads.h"
#include "ModelFile.h"
#include "PolicyPlugin.h"
#include "RankGroup.h"
#include "Rollout.h"
#include "TeacherActions.h"
#include "TrainingLog.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/ParallelFor.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/highlevel/CostEvaluator.h"

namespace gantryplan {

namespace {
using namespace policy;

std::vector<const Instance*> pointers(const std::vector<Instance>& v, size_t from, size_t to) {
    std::vector<const Instance*> out;
    for (size_t i = from; i < to; ++i) out.push_back(&v[i]);
    return out;
}

// Mean greedy cost in metres (per instance in `costs` if given).
double greedyCost(AttentionModel& model, const std::vector<Instance>& instances, std::vector<double>* costs = nullptr) {
    if (instances.empty()) return NAN;  // a rank's share of a validation set smaller than the world
    torch::NoGradGuard noGrad;
    model->eval();
    double sum = 0;
    // Chunks of at most 256 instances of one size (a validation set of several batches mixes sizes).
    for (size_t from = 0, to = 0; from < instances.size(); from = to) {
        to = from + 1;
        while (to < instances.size() && to - from < 256 && policyNodes(instances[to]) == policyNodes(instances[from])) ++to;
        const PolicyBatch batch = makeBatch(pointers(instances, from, to));
        // Greedy without gradients: the solvers' decoder (the same tours and costs, bit for bit).
        const Rollout r = inferenceRollout(model, model->encode(batch), batch, {});
        const torch::Tensor metres = r.cost * batch.scale;
        sum += metres.sum().item<double>();
        if (costs)
            for (int64_t i = 0; i < metres.size(0); ++i) costs->push_back(metres[i].item<double>());
    }
    model->train();
    return sum / static_cast<double>(instances.size());
}

// The greedy costs of the whole validation set in order, and their mean: this process's set, or
// every rank's share gathered (the same numbers on every rank).
double validationCosts(AttentionModel& model, const std::vector<Instance>& share, RankGroup* group,
                       std::vector<double>& costs) {
    costs.clear();
    if (!group) return share.empty() ? NAN : greedyCost(model, share, &costs);
    std::vector<double> mine;
    greedyCost(model, share, &mine);
    costs = group->gatherConcatenated(mine);
    if (costs.empty()) return NAN;
    double sum = 0;
    for (double c : costs) sum += c;
    return sum / static_cast<double>(costs.size());
}

void copyWeights(AttentionModel& from, AttentionModel& to) {
    std::stringstream buffer;
    torch::serialize::OutputArchive out;
    from->save(out);
    out.save_to(buffer);
    torch::serialize::InputArchive in;
    in.load_from(buffer);
    to->load(in);
}

// One-sided paired t-test p-value that `candidate` < `baseline` (normal approximation: the
// evaluation sets have hundreds of instances).
double pairedImprovementPValue(const std::vector<double>& candidate, const std::vector<double>& baseline) {
    const size_t n = candidate.size();
    double mean = 0, sq = 0;
    for (size_t i = 0; i < n; ++i) mean += candidate[i] - baseline[i];
    mean /= n;
    for (size_t i = 0; i < n; ++i) sq += std::pow(candidate[i] - baseline[i] - mean, 2);
    const double sd = std::sqrt(sq / std::max<size_t>(1, n - 1));
    if (sd == 0) return mean < 0 ? 0.0 : 1.0;
    const double t = mean / (sd / std::sqrt(static_cast<double>(n)));
    return 0.5 * std::erfc(-t / std::sqrt(2.0));
}

struct Checkpoint {
    long long step = 0, instances = 0;
};

void saveCheckpoint(const std::filesystem::path& path, AttentionModel& model, AttentionModel* baseline,
                    torch::optim::Adam& optimizer, const Checkpoint& c) {
    torch::serialize::OutputArchive archive;
    writeModule(model, archive);
    archive.write("step", c10::IValue(static_cast<int64_t>(c.step)));
    archive.write("instances", c10::IValue(static_cast<int64_t>(c.instances)));
    torch::serialize::OutputArchive opt;
    optimizer.save(opt);
    archive.write("optimizer", opt);
    if (baseline) {
        torch::serialize::OutputArchive b;
        writeModule(*baseline, b);
        archive.write("baseline", b);
    }
    writeArchive(archive, path);
}

// FNV-1a over the bytes of every parameter and buffer.
void mixFingerprint(std::uint64_t& hash, AttentionModel& model) {
    auto mix = [&hash](const torch::Tensor& t) {
        const torch::Tensor bytes = t.contiguous();
        const auto* p = static_cast<const unsigned char*>(bytes.data_ptr());
        for (size_t i = 0; i < bytes.nbytes(); ++i) hash = (hash ^ p[i]) * 1099511628211ULL;
    };
    for (const torch::Tensor& p : model->parameters()) mix(p);
    for (const torch::Tensor& b : model->buffers()) mix(b);
}

// Ranks started with different settings would silently train something else than either asked
// for: every rank refuses to start, naming the ranks that differ from rank 0.
void requireSameSettings(RankGroup& group, const TrainOptions& o) {
    std::ostringstream settings;
    settings << std::setprecision(17) << o.config.toJson() << " baseline " << static_cast<int>(o.baseline) << " batch "
             << o.batchSize << " lr " << o.learningRate << " steps " << o.maxSteps << " seed " << o.seed << " eval-every "
             << o.evalEvery << " sampling " << static_cast<int>(o.sampling);
    const std::string mine = settings.str();
    const bool differs = group.broadcastFromRankZero(mine) != mine;
    const std::vector<double> flags = group.gatherConcatenated({differs ? 1.0 : 0.0});
    std::string ranks;
    for (size_t r = 0; r < flags.size(); ++r)
        if (flags[r] != 0) ranks += (ranks.empty() ? "" : ", ") + std::to_string(r);
    if (!ranks.empty())
        throw InputError("the ranks were started with different training settings: rank(s) " + ranks +
                         " differ from rank 0 (architecture, baseline, batch, lr, steps, seed, eval-every, sampling)");
}

// A distributed run starts from rank 0's state, so only rank 0 needs the checkpoint or the --init
// file (machines without a shared filesystem): a tag byte and the archive, or rank 0's error,
// which every rank then reports.
enum class StartFrom { Fresh, Checkpoint };
StartFrom shareStartState(RankGroup& group, const TrainOptions& o, torch::serialize::InputArchive& archive) {
    std::string message;
    if (group.rank() == 0) {
        try {
            if (o.resume && std::filesystem::exists(o.checkpoint)) {
                message = "C" + readTextFile(o.checkpoint);
            } else {
                AttentionModel model = !o.initialModel.empty() ? loadModelForFineTuning(o.initialModel, o.config)
                                                               : AttentionModel(o.config);
                torch::serialize::OutputArchive out;
                writeModule(model, out);
                std::ostringstream bytes;
                out.save_to(bytes);
                message = "F" + bytes.str();
            }
        } catch (const InputError& e) {
            message = std::string("E") + e.what();
        }
    }
    message = group.broadcastFromRankZero(message);
    if (message.empty()) throw InternalError("rank 0 sent no start state");
    if (message[0] == 'E') throw InputError(message.substr(1));
    try {
        archive.load_from(message.data() + 1, message.size() - 1);
    } catch (const c10::Error&) {
        throw InputError(o.checkpoint.string() + ": cannot read checkpoint");
    }
    return message[0] == 'C' ? StartFrom::Checkpoint : StartFrom::Fresh;
}

// Sums every rank's gradients, with the step's batch-mean costs and a time-is-up flag, in one
// all-reduce and divides by the world size: each rank then holds the gradient of the global
// batch's mean loss and applies the same Adam step. All ranks stop after the step in which any
// rank's wall time ran out.
struct StepTotals {
    double trainCost = 0, baselineCost = 0;
    bool timeUp = false;
};
StepTotals averageOverRanks(RankGroup& group, const std::vector<torch::Tensor>& parameters, const StepTotals& mine) {
    std::vector<torch::Tensor> parts;
    for (const torch::Tensor& p : parameters)
        parts.push_back(p.grad().defined() ? p.grad().reshape({-1}) : torch::zeros({p.numel()}));
    parts.push_back(torch::tensor({mine.trainCost, mine.baselineCost, mine.timeUp ? 1.0 : 0.0}, torch::kFloat));
    torch::Tensor flat = torch::cat(parts);
    group.sumInPlace(flat);
    flat.div_(group.size());
    int64_t offset = 0;
    for (const torch::Tensor& p : parameters) {
        if (p.grad().defined()) p.grad().copy_(flat.slice(0, offset, offset + p.numel()).view_as(p));
        offset += p.numel();
    }
    StepTotals all;
    all.trainCost = flat[offset].item<double>();
    all.baselineCost = flat[offset + 1].item<double>();
    all.timeUp = flat[offset + 2].item<double>() > 0;
    return all;
}
}  // namespace

void exportPolicyWithTorch(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile) {
    AttentionModel model = loadModel(checkpoint);
    saveModel(model, modelFile);
}

namespace {
// The teacher's tours as the actions of each row, step by step (padded with the storage, where a
// finished row stays), and each step's tour (a tour ends with its return; padding: `tours`).
struct TaughtSteps {
    std::vector<torch::Tensor> actions;  // per step, (B) long
    torch::Tensor tourOfStep;            // (steps, B) long
    std::vector<int> tours;              // per row
    long long count = 0;                 // actions, all rows
};
TaughtSteps taughtSteps(const std::vector<std::vector<int64_t>>& rows, int64_t padTour) {
    TaughtSteps t;
    size_t steps = 0;
    for (const auto& a : rows) steps = std::max(steps, a.size()), t.count += static_cast<long long>(a.size());
    std::vector<int64_t> tour(steps * rows.size(), padTour);
    for (size_t i = 0; i < rows.size(); ++i) {
        int k = 0;
        for (size_t s = 0; s < rows[i].size(); ++s) {
            tour[s * rows.size() + i] = k;
            k += rows[i][s] == 0;
        }
        t.tours.push_back(k);
    }
    for (size_t s = 0; s < steps; ++s) {
        std::vector<int64_t> column(rows.size(), 0);
        for (size_t i = 0; i < rows.size(); ++i)
            if (s < rows[i].size()) column[i] = rows[i][s];
        t.actions.push_back(torch::tensor(column, torch::kLong));
    }
    t.tourOfStep = torch::tensor(tour, torch::kLong).view({static_cast<int64_t>(steps), static_cast<int64_t>(rows.size())});
    return t;
}

// (B, padTour + 1): each row's negative log-likelihood of each of its tours.
torch::Tensor tourLosses(AttentionModel& model, const EncodedBatch& encoded, const PolicyBatch& batch, const TaughtSteps& t,
                         int64_t padTour) {
    RolloutOptions forced;
    forced.teacher = &t.actions;
    const Rollout r = rollout(model, encoded, batch, forced);
    const torch::Tensor steps = torch::stack(r.stepLogProb, 0);  // (steps, B); the rollout may run past the longest row
    const torch::Tensor tours = t.tourOfStep.narrow(0, 0, std::min(steps.size(0), t.tourOfStep.size(0)));
    return -torch::zeros({batch.size(), padTour + 1}).scatter_add(1, tours.t(), steps.narrow(0, 0, tours.size(0)).t());
}

// Imitation (TrainOptions::teacher): the teacher's tours driven either way are the same tours, so
// each tour costs the model the likelihood of the direction it finds likelier (docs/policy.md "Imitation").
torch::Tensor imitationLoss(AttentionModel& model, const PolicyBatch& batch, const std::vector<Instance>& instances,
                            const TrainOptions& o, double& trainCost, double& teacherCost) {
    std::vector<std::vector<int64_t>> forward(instances.size()), backward(instances.size());
    std::vector<double> costs(instances.size());
    parallelFor(instances.size(), o.threads, [&](size_t i, int) {
        const Solution solution = o.teacher(instances[i]);
        costs[i] = solutionCost(instances[i], solution);
        forward[i] = teacherActions(instances[i], solution);
        backward[i] = teacherActions(instances[i], solution, true);
    });
    int64_t padTour = 0;
    for (size_t i = 0; i < instances.size(); ++i)
        padTour = std::max<int64_t>(padTour, static_cast<int64_t>(std::max(forward[i].size(), backward[i].size())));
    const TaughtSteps f = taughtSteps(forward, padTour), b = taughtSteps(backward, padTour);
    const EncodedBatch encoded = model->encode(batch);
    const torch::Tensor lf = tourLosses(model, encoded, batch, f, padTour), lb = tourLosses(model, encoded, batch, b, padTour);
    // Per tour where both replays cut the same tours, else per row; the padding column is zero.
    std::vector<torch::Tensor> rows;
    for (size_t i = 0; i < instances.size(); ++i) {
        const auto row = static_cast<int64_t>(i);
        rows.push_back(f.tours[i] == b.tours[i] ? torch::minimum(lf[row], lb[row]).sum()
                                                : torch::minimum(lf[row].sum(), lb[row].sum()));
    }
    const torch::Tensor loss = torch::stack(rows).sum() / static_cast<double>(std::max<long long>(1, std::min(f.count, b.count)));
    trainCost = loss.item<double>();  // nats per step
    teacherCost = std::accumulate(costs.begin(), costs.end(), 0.0) / std::max<size_t>(1, costs.size());
    return loss;
}
}  // namespace

TrainSummary trainPolicyWithTorch(const TrainOptions& o) {
    if (!o.generate) throw InputError("training needs an instance generator");
    if (o.batchSize <= 0 || o.learningRate <= 0) throw InputError("batch size and learning rate must be positive");
    o.config.validate();
    if (o.teacher && o.config.candidates > 0)
        throw InputError("imitation decodes among every task (candidates 0): a teacher's move may lie beyond the nearest " +
                         std::to_string(o.config.candidates));
    const DistributedOptions& d = o.distributed;
    if (d.worldSize < 1 || d.rank < 0 || d.rank >= d.worldSize)
        throw InputError("the rank must be in 0 .. world size - 1");
    if (d.worldSize > 1 && o.sampling != SamplingStreams::PerRollout)
        throw InputError("a distributed run needs per-rollout sampling streams");
    if (d.worldSize > 1 && (d.masterPort < 0 || d.masterPort > 65535 || !(d.timeoutSeconds > 0) || !(d.connectTimeoutSeconds > 0)))
        throw InputError("the master port must be 0..65535 and the timeouts positive");
    setComputeThreads(o.threads);
    torch::manual_seed(o.seed);
    Stopwatch clock;
    const bool rankZero = d.rank == 0;
    auto log = [&](const std::string& line) {
        if (rankZero && o.log) o.log(line);
    };
    c10::intrusive_ptr<RankGroup> group;
    if (d.worldSize > 1) {
        group = RankGroup::join(d, o.log);
        requireSameSettings(*group, o);
    }
    torch::serialize::InputArchive archive;
    bool resuming = false;
    if (group) {
        resuming = shareStartState(*group, o, archive) == StartFrom::Checkpoint;
    } else if (o.resume && std::filesystem::exists(o.checkpoint)) {
        resuming = true;
        try {
            archive.load_from(o.checkpoint.string());
        } catch (const c10::Error&) {
            throw InputError(o.checkpoint.string() + ": cannot read checkpoint");
        }
    }
    AttentionModel model = resuming                  ? readModule(archive, o.checkpoint.string(), o.config)
                           : group                   ? readModule(archive, "rank 0's initial weights", o.config)
                           : !o.initialModel.empty() ? loadModelForFineTuning(o.initialModel, o.config)
                                                     : AttentionModel(o.config);
    AttentionModel baseline{nullptr};
    if (o.baseline == BaselineKind::Rollout) baseline = AttentionModel(o.config);
    torch::optim::Adam optimizer(model->parameters(), torch::optim::AdamOptions(o.learningRate));
    Checkpoint state;
    if (resuming) {
        torch::serialize::InputArchive opt;
        if (archive.try_read("optimizer", opt)) optimizer.load(opt);
        // The saved state carries the old learning rate; the command's wins (schedules across sessions).
        for (auto& group : optimizer.param_groups())
            static_cast<torch::optim::AdamOptions&>(group.options()).lr(o.learningRate);
        c10::IValue v;
        if (archive.try_read("step", v)) state.step = v.toInt();
        if (archive.try_read("instances", v)) state.instances = v.toInt();
        torch::serialize::InputArchive b;
        if (baseline) {
            if (archive.try_read("baseline", b)) baseline = readModule(b, o.checkpoint.string(), o.config);
            else copyWeights(model, baseline);
        }
        log("resumed " + o.checkpoint.string() + " at step " + std::to_string(state.step));
    } else {
        if (baseline) copyWeights(model, baseline);
        if (!o.initialModel.empty()) log("fine-tuning from " + o.initialModel.string());
    }
    model->train();
    if (baseline) baseline->eval();
    if (group) {
        model->synchronizeBatchStatistics(group);
        // greedyCost leaves a model in training mode, so from the first validation on the
        // baseline's rollouts normalise with their batch's statistics too (as every single-process
        // run so far has done): those must span the ranks as well.
        if (baseline) baseline->synchronizeBatchStatistics(group);
    }

    // The reference costs of the whole validation set, in the order validationCosts returns.
    const std::vector<double> reference = group ? group->gatherConcatenated(o.validationReference) : o.validationReference;

    std::ofstream csv;
    if (!o.logCsv.empty() && rankZero) csv = openTrainingLog(o.logCsv, state.step);
    double lastCheckpoint = clock.seconds();
    double windowCost = 0, windowBaseline = 0;
    int windowSteps = 0;
    // Where the steps' wall time went (distributed runs log it): all collectives, and the gradient
    // all-reduce among them.
    double windowStart = clock.seconds(), windowCollectives = group ? group->secondsInCollectives() : 0,
           windowGradientSync = 0;
    TrainSummary summary;
    const long long startInstances = state.instances;
    const int firstInstance = d.rank * o.batchSize;  // this rank's slice of the global batch
    bool timeUp = false;
    while (state.step < o.maxSteps && !timeUp) {
        // Single process: the clock is checked before a step. Distributed: every rank's clock rides
        // on the gradient all-reduce, so that all stop after the same step.
        if (!group && clock.seconds() >= o.maxSeconds) break;
        // Instances and sampling depend only on (seed, step): a resumed run continues identically.
        const std::uint64_t samplingSeed = o.seed * 1000003ULL + static_cast<std::uint64_t>(state.step);
        if (o.sampling == SamplingStreams::Batch) torch::manual_seed(samplingSeed);
        const std::vector<Instance> instances =
            o.generate(o.seed * 7919ULL + static_cast<std::uint64_t>(state.step), firstInstance, o.batchSize);
        const PolicyBatch batch = makeBatch(pointers(instances, 0, instances.size()));
        // Rollout j of global instance k is global rollout k * rolloutsPerInstance + j.
        const int rolloutsPerInstance = o.baseline == BaselineKind::Pomo ? batch.nodes() - 1 : 1;
        std::optional<RolloutRandomStreams> streams;
        if (o.sampling == SamplingStreams::PerRollout)
            streams.emplace(samplingSeed, static_cast<int64_t>(firstInstance) * rolloutsPerInstance,
                            static_cast<int64_t>(batch.size()) * rolloutsPerInstance);
        torch::Tensor loss;
        double trainCost = 0, baselineCost = 0;  // metres, batch means
        RolloutOptions sampling;
        sampling.choice = Choice::Sample;
        sampling.streams = streams ? &*streams : nullptr;
        if (o.teacher) {
            loss = imitationLoss(model, batch, instances, o, trainCost, baselineCost);
        } else if (o.baseline == BaselineKind::Pomo) {
            const int R = rolloutsPerInstance;
            sampling.forcedFirst = torch::arange(1, R + 1, torch::kLong).repeat({batch.size()});
            const PolicyBatch many = batch.repeatEach(R);
            const Rollout r = rollout(model, repeatEach(model->encode(batch), R), many, sampling);
            const torch::Tensor cost = r.cost.view({batch.size(), R});
            const torch::Tensor base = cost.mean(1, true);
            loss = ((cost - base).detach() * r.logProb.view({batch.size(), R})).mean();
            trainCost = (cost * batch.scale.unsqueeze(1)).mean().item<double>();
            baselineCost = (base.squeeze(1) * batch.scale).mean().item<double>();
        } else {
            const Rollout r = rollout(model, model->encode(batch), batch, sampling);
            torch::Tensor base;
            {
                torch::NoGradGuard noGrad;
                base = inferenceRollout(baseline, baseline->encode(batch), batch, {}).cost;
            }
            loss = ((r.cost - base).detach() * r.logProb).mean();
            trainCost = (r.cost * batch.scale).mean().item<double>();
            baselineCost = (base * batch.scale).mean().item<double>();
        }
        optimizer.zero_grad();
        loss.backward();
        if (group) {
            const double before = group->secondsInCollectives();
            const StepTotals all =
                averageOverRanks(*group, model->parameters(), {trainCost, baselineCost, clock.seconds() >= o.maxSeconds});
            windowGradientSync += group->secondsInCollectives() - before;
            trainCost = all.trainCost;
            baselineCost = all.baselineCost;
            timeUp = all.timeUp;
        }
        torch::nn::utils::clip_grad_norm_(model->parameters(), 1.0);
        optimizer.step();
        ++state.step;
        state.instances += static_cast<long long>(o.batchSize) * d.worldSize;
        windowCost += trainCost;
        windowBaseline += baselineCost;
        ++windowSteps;

        const bool evalNow = state.step % o.evalEvery == 0 || state.step == o.maxSteps;
        if (evalNow) {
            const double stepSeconds = (clock.seconds() - windowStart) / windowSteps;
            const double collectiveSeconds =
                group ? (group->secondsInCollectives() - windowCollectives) / windowSteps : 0.0;
            std::vector<double> valCosts;
            const double val = validationCosts(model, o.validation, group.get(), valCosts);
            double gap = NAN;
            if (!reference.empty() && reference.size() == valCosts.size()) {
                gap = 0;
                for (size_t i = 0; i < valCosts.size(); ++i) gap += valCosts[i] / reference[i] - 1.0;
                gap /= valCosts.size();
            }
            if (baseline && !valCosts.empty()) {
                std::vector<double> baseCosts;
                validationCosts(baseline, o.validation, group.get(), baseCosts);
                // The same gathered costs on every rank: every rank takes the same decision.
                if (pairedImprovementPValue(valCosts, baseCosts) < 0.05) {
                    copyWeights(model, baseline);
                    log("baseline replaced at step " + std::to_string(state.step));
                }
            }
            const double elapsed = clock.seconds();
            const double rate = (state.instances - startInstances) / std::max(elapsed, 1e-9);
            std::ostringstream line;
            line << std::fixed << std::setprecision(4) << "step " << state.step << "  instances " << state.instances
                 << "  " << std::setprecision(1) << rate << " inst/s  train " << std::setprecision(4)
                 << windowCost / windowSteps << "  baseline " << windowBaseline / windowSteps << "  val greedy " << val;
            if (!std::isnan(gap)) line << "  gap " << std::setprecision(2) << 100 * gap << " %";
            if (group)
                line << std::setprecision(1) << "  per step " << 1000 * stepSeconds << " ms, in collectives "
                     << 1000 * collectiveSeconds << " ms (gradient all-reduce " << 1000 * windowGradientSync / windowSteps
                     << " ms)";
            log(line.str());
            if (csv) {
                csv << state.step << "," << state.instances << "," << elapsed << "," << rate << ","
                    << windowCost / windowSteps << "," << windowBaseline / windowSteps << "," << val << "," << gap << "\n";
                csv.flush();
            }
            summary.validationCost = val;
            windowCost = windowBaseline = 0;
            windowSteps = 0;
            windowGradientSync = 0;
        }
        if (rankZero && !o.checkpoint.empty() && clock.seconds() - lastCheckpoint > 60.0 * o.checkpointMinutes) {
            saveCheckpoint(o.checkpoint, model, baseline ? &baseline : nullptr, optimizer, state);
            lastCheckpoint = clock.seconds();
        }
        if (evalNow) {
            windowStart = clock.seconds();
            if (group) windowCollectives = group->secondsInCollectives();
        }
    }
    if (rankZero && !o.checkpoint.empty())
        saveCheckpoint(o.checkpoint, model, baseline ? &baseline : nullptr, optimizer, state);
    summary.steps = state.step;
    summary.instances = state.instances;
    summary.weightsFingerprint = 1469598103934665603ULL;
    mixFingerprint(summary.weightsFingerprint, model);
    if (baseline) mixFingerprint(summary.weightsFingerprint, baseline);
    return summary;
}

}  // namespace gantryplan
