#include "highlevel/policy/Trainer.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ComputeThreads.h"
#include "ModelFile.h"
#include "Rollout.h"
#include "TrainingLog.h"
#include "core/Error.h"
#include "core/Stopwatch.h"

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
    torch::NoGradGuard noGrad;
    model->eval();
    double sum = 0;
    for (size_t from = 0; from < instances.size(); from += 256) {
        const size_t to = std::min(instances.size(), from + 256);
        const PolicyBatch batch = makeBatch(pointers(instances, from, to));
        const Rollout r = rollout(model, model->encode(batch), batch, {});
        const torch::Tensor metres = r.cost * batch.scale;
        sum += metres.sum().item<double>();
        if (costs)
            for (int64_t i = 0; i < metres.size(0); ++i) costs->push_back(metres[i].item<double>());
    }
    model->train();
    return sum / static_cast<double>(instances.size());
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
}  // namespace

void exportPolicy(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile) {
    AttentionModel model = loadModel(checkpoint);
    saveModel(model, modelFile);
}

TrainSummary trainPolicy(const TrainOptions& o) {
    if (!o.generate) throw InputError("training needs an instance generator");
    if (o.batchSize <= 0 || o.learningRate <= 0) throw InputError("batch size and learning rate must be positive");
    o.config.validate();
    setComputeThreads(o.threads);
    torch::manual_seed(o.seed);
    Stopwatch clock;
    const bool resuming = o.resume && std::filesystem::exists(o.checkpoint);
    torch::serialize::InputArchive archive;
    if (resuming) {
        try {
            archive.load_from(o.checkpoint.string());
        } catch (const c10::Error&) {
            throw InputError(o.checkpoint.string() + ": cannot read checkpoint");
        }
    }
    AttentionModel model = resuming                     ? readModule(archive, o.checkpoint.string(), o.config)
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
        if (o.log) o.log("resumed " + o.checkpoint.string() + " at step " + std::to_string(state.step));
    } else {
        if (baseline) copyWeights(model, baseline);
        if (!o.initialModel.empty() && o.log) o.log("fine-tuning from " + o.initialModel.string());
    }
    model->train();
    if (baseline) baseline->eval();

    std::ofstream csv;
    if (!o.logCsv.empty()) csv = openTrainingLog(o.logCsv, state.step);
    double lastCheckpoint = clock.seconds();
    double windowCost = 0, windowBaseline = 0;
    int windowSteps = 0;
    TrainSummary summary;
    const long long startInstances = state.instances;
    while (state.step < o.maxSteps && clock.seconds() < o.maxSeconds) {
        // Instances and sampling depend only on (seed, step): a resumed run continues identically.
        torch::manual_seed(o.seed * 1000003ULL + static_cast<std::uint64_t>(state.step));
        const std::vector<Instance> instances = o.generate(o.seed * 7919ULL + static_cast<std::uint64_t>(state.step), o.batchSize);
        const PolicyBatch batch = makeBatch(pointers(instances, 0, instances.size()));
        torch::Tensor loss;
        double trainCost = 0, baselineCost = 0;  // metres, batch means
        RolloutOptions sampling;
        sampling.choice = Choice::Sample;
        if (o.baseline == BaselineKind::Pomo) {
            const int R = batch.nodes() - 1;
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
                base = rollout(baseline, baseline->encode(batch), batch, {}).cost;
            }
            loss = ((r.cost - base).detach() * r.logProb).mean();
            trainCost = (r.cost * batch.scale).mean().item<double>();
            baselineCost = (base * batch.scale).mean().item<double>();
        }
        optimizer.zero_grad();
        loss.backward();
        torch::nn::utils::clip_grad_norm_(model->parameters(), 1.0);
        optimizer.step();
        ++state.step;
        state.instances += o.batchSize;
        windowCost += trainCost;
        windowBaseline += baselineCost;
        ++windowSteps;

        const bool evalNow = state.step % o.evalEvery == 0 || state.step == o.maxSteps;
        if (evalNow) {
            std::vector<double> valCosts;
            const double val = o.validation.empty() ? NAN : greedyCost(model, o.validation, &valCosts);
            double gap = NAN;
            if (!o.validationReference.empty() && o.validationReference.size() == valCosts.size()) {
                gap = 0;
                for (size_t i = 0; i < valCosts.size(); ++i) gap += valCosts[i] / o.validationReference[i] - 1.0;
                gap /= valCosts.size();
            }
            if (baseline && !o.validation.empty()) {
                std::vector<double> baseCosts;
                greedyCost(baseline, o.validation, &baseCosts);
                if (pairedImprovementPValue(valCosts, baseCosts) < 0.05) {
                    copyWeights(model, baseline);
                    if (o.log) o.log("baseline replaced at step " + std::to_string(state.step));
                }
            }
            const double elapsed = clock.seconds();
            const double rate = (state.instances - startInstances) / std::max(elapsed, 1e-9);
            std::ostringstream line;
            line << std::fixed << std::setprecision(4) << "step " << state.step << "  instances " << state.instances
                 << "  " << std::setprecision(1) << rate << " inst/s  train " << std::setprecision(4)
                 << windowCost / windowSteps << "  baseline " << windowBaseline / windowSteps << "  val greedy " << val;
            if (!std::isnan(gap)) line << "  gap " << std::setprecision(2) << 100 * gap << " %";
            if (o.log) o.log(line.str());
            if (csv) {
                csv << state.step << "," << state.instances << "," << elapsed << "," << rate << ","
                    << windowCost / windowSteps << "," << windowBaseline / windowSteps << "," << val << "," << gap << "\n";
                csv.flush();
            }
            summary.validationCost = val;
            windowCost = windowBaseline = 0;
            windowSteps = 0;
        }
        if (!o.checkpoint.empty() && clock.seconds() - lastCheckpoint > 60.0 * o.checkpointMinutes) {
            saveCheckpoint(o.checkpoint, model, baseline ? &baseline : nullptr, optimizer, state);
            lastCheckpoint = clock.seconds();
        }
    }
    if (!o.checkpoint.empty()) saveCheckpoint(o.checkpoint, model, baseline ? &baseline : nullptr, optimizer, state);
    summary.steps = state.step;
    summary.instances = state.instances;
    return summary;
}

}  // namespace gantryplan
