#pragma once
// REINFORCE training of the attention policy on CPU. No torch in this header.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "highlevel/Instance.h"
#include "highlevel/policy/PolicyConfig.h"

namespace gantryplan {

enum class BaselineKind {
    Pomo,     // shared baseline: mean over one rollout from every start task (Kwon et al. 2020)
    Rollout,  // Kool et al.: greedy rollout of a frozen copy, replaced after a paired t-test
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

// A peer rank died, hung past the timeout or could not be reached. The message is one line.
class DistributedTrainingError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct TrainOptions {
    PolicyConfig config;
    // Training distribution: `count` instances for batch seed `seed` (same number of tasks).
    std::function<std::vector<Instance>(std::uint64_t seed, int count)> generate;
    std::vector<Instance> validation;             // greedy cost logged every evalEvery steps
    std::vector<double> validationReference;      // optional: reference costs for a gap column
    BaselineKind baseline = BaselineKind::Pomo;
    int batchSize = 64;              // instances per step (POMO: x tasks rollouts)
    double learningRate = 1e-4;
    long long maxSteps = 1000;       // total, counting steps of a resumed run
    double maxSeconds = 1e18;        // wall time of this run
    std::filesystem::path checkpoint;  // written atomically; the final model too
    bool resume = false;
    std::filesystem::path initialModel;  // fresh runs only: start from these weights (fine-tuning)
    double checkpointMinutes = 5.0;
    std::filesystem::path logCsv;    // appended
    int evalEvery = 50;
    std::uint64_t seed = 1;
    int threads = 1;
    std::function<void(const std::string&)> log;
};

struct TrainSummary {
    long long steps = 0;
    long long instances = 0;
    double validationCost = 0;  // mean greedy cost on the validation set, metres
};

TrainSummary trainPolicy(const TrainOptions& options);

// Exports the model inside a checkpoint as a plain policy file.
void exportPolicy(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile);

}  // namespace gantryplan
