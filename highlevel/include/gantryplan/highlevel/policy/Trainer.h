#pragma once
// REINFORCE training of the attention policy on CPU. No torch in this header.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Solution.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan {

enum class BaselineKind {
    Pomo,     // shared baseline: mean over one rollout from every start task (Kwon et al. 2020)
    Rollout,  // Kool et al.: greedy rollout of a frozen copy, replaced after a paired t-test
};

// Where the random draws of the sampled rollouts come from.
enum class SamplingStreams {
    // Torch's generator, seeded by (seed, step): the draws depend on the batch's layout. The
    // shipped models were trained with it; single-process runs keep it by default.
    Batch,
    // One generator per rollout, seeded by (seed, step, global rollout index): a rollout draws the
    // same numbers whichever rank and batch position it gets, so N ranks of batch B follow one
    // process of batch N*B (docs/distributed-training.md). Required when worldSize > 1.
    PerRollout,
};

// Data-parallel training over several processes, one rank each, on libtorch's c10d Gloo process
// group (docs/distributed-training.md). World size 1 is the single-process trainer.
struct DistributedOptions {
    int worldSize = 1;
    int rank = 0;
    // Rank 0 serves the rendezvous (a TCP store) here; the others connect to it. Port 0 on rank 0:
    // any free port, named in the log (the others must be given the real one).
    std::string masterAddress = "127.0.0.1";
    int masterPort = 29500;
    // Instead of TCP: a file every rank can reach (a shared filesystem; tests). It must not exist
    // when the run starts.
    std::filesystem::path rendezvousFile;
    double timeoutSeconds = 60;          // a collective waiting longer for a peer ends the run
    double connectTimeoutSeconds = 300;  // how long the ranks wait for each other at the start
};

// A peer rank died, hung past the timeout or could not be reached (category io: the network
// failed, not the input). The message is one line.
struct DistributedTrainingError : IoError {
    using IoError::IoError;
};

// (batch seed, first, count) -> instances first .. first + count - 1 of that batch.
using InstanceGenerator = std::function<std::vector<Instance>(std::uint64_t seed, int first, int count)>;

struct TrainOptions {
    PolicyConfig config;
    // Training distribution: instances first .. first + count - 1 of the stream of batch seed `seed`
    // (same number of tasks). A range is the same instances whatever else is asked for: a rank
    // draws its own slice of the global batch.
    InstanceGenerator generate;
    // Greedy cost logged every evalEvery steps. With worldSize > 1 each rank holds its share
    // (validationShare); the trainer gathers the costs, so the log and the rollout baseline's
    // test see the whole set.
    std::vector<Instance> validation;
    std::vector<double> validationReference;  // optional: reference costs for a gap column (same share)
    BaselineKind baseline = BaselineKind::Pomo;
    // Imitation instead of REINFORCE when set: each instance's solution from the teacher (e.g. ls,
    // its labels cached by the caller), and the loss the cross-entropy of the teacher's next node,
    // step by step (docs/policy.md "Imitation"); `baseline` is then unused. Called from up to
    // `threads` threads at once. Needs config.candidates 0 (a teacher's move may lie beyond them).
    std::function<Solution(const Instance&)> teacher;
    int batchSize = 64;  // instances per step and rank (POMO: x tasks rollouts)
    double learningRate = 1e-4;
    long long maxSteps = 1000;         // total, counting steps of a resumed run
    double maxSeconds = 1e18;          // wall time of this run
    std::filesystem::path checkpoint;  // written atomically; the final model too
    bool resume = false;
    std::filesystem::path initialModel;  // fresh runs only: start from these weights (fine-tuning)
    double checkpointMinutes = 5.0;
    std::filesystem::path logCsv;  // appended
    int evalEvery = 50;
    std::uint64_t seed = 1;
    int threads = 1;
    SamplingStreams sampling = SamplingStreams::Batch;
    DistributedOptions distributed;
    std::function<void(const std::string&)> log;  // rank 0 logs the run; other ranks only their connection
};

struct TrainSummary {
    long long steps = 0;
    long long instances = 0;
    double validationCost = 0;  // mean greedy cost on the validation set, metres
    // FNV-1a of the final parameters and buffers (the model's, then the rollout baseline's): the
    // same on every rank of a distributed run.
    std::uint64_t weightsFingerprint = 0;
};

// Rank 0 writes the checkpoint and the log. Throws DistributedTrainingError when a peer fails.
TrainSummary trainPolicy(const TrainOptions& options);

// The slice of `total` validation instances that `rank` evaluates: consecutive, in rank order,
// sizes differing by at most one.
struct IndexRange {
    int first = 0, count = 0;
};
IndexRange validationShare(int total, int rank, int worldSize);

// The instances `share` of a validation set of `total` drawn as `batches` batches of `generate`
// (as equal as the total allows, in batch order), batch k from seed `seed` + k * 2^40. Distributions
// whose batches each hold one frame kind and size (general, regions, magazines) need several
// batches for a set that spans them; one batch is the set of a single `generate(seed, ...)` call.
std::vector<Instance> validationInstances(const InstanceGenerator& generate, std::uint64_t seed, int total, int batches,
                                          IndexRange share);
// The same with batch k drawn from batchStreams[k] (as many batches as streams): a set whose
// batches are chosen, not drawn, e.g. one per frame kind.
std::vector<Instance> validationInstances(const std::vector<InstanceGenerator>& batchStreams, std::uint64_t seed, int total,
                                          IndexRange share);

// Exports the model inside a checkpoint as a plain policy file.
void exportPolicy(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile);

}  // namespace gantryplan
