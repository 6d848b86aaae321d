// `gantryplan train`: REINFORCE training of the attention policy on generated floor frames.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/Fingerprint.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/highlevel/policy/Trainer.h"
#include "gantryplan/pipeline/SizeSweep.h"
#include "gantryplan/pipeline/Solvers.h"
#include "gantryplan/pipeline/TrainingDistributions.h"

namespace gantryplan::cli {

namespace {
// The distributed settings from the command line, else from the variables torch's launchers set
// (WORLD_SIZE, RANK, MASTER_ADDR, MASTER_PORT).
struct DistributedArgs {
    int worldSize = 1, rank = 0;
    std::string master;  // HOST:PORT
    double timeoutSeconds = 60, connectTimeoutSeconds = 300;
    std::string sampling = "auto";
};

int wholeNumber(const std::string& text, const std::string& name) {
    std::size_t used = 0;
    long long value = -1;
    try {
        value = std::stoll(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (text.empty() || used != text.size() || value < 0 || value > 1000000)
        throw InputError(name + ": expected a whole number, got '" + text + "'");
    return static_cast<int>(value);
}

std::optional<std::string> environment(const char* name) {
    const char* value = std::getenv(name);
    if (!value) return std::nullopt;
    return std::string(value);
}

// "host:port" or "[v6 address]:port".
void parseMaster(const std::string& text, const std::string& name, DistributedOptions& d) {
    const size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0)
        throw InputError(name + ": expected HOST:PORT, got '" + text + "'");
    std::string host = text.substr(0, colon);
    if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
    const int port = wholeNumber(text.substr(colon + 1), name + " port");
    if (port > 65535) throw InputError(name + ": port must be 0..65535, got " + std::to_string(port));
    d.masterAddress = host;
    d.masterPort = port;
}

DistributedOptions distributedOptions(const DistributedArgs& a, const CLI::App& cmd) {
    DistributedOptions d;
    d.worldSize = a.worldSize;
    d.rank = a.rank;
    if (cmd.count("--world-size") == 0)
        if (auto v = environment("WORLD_SIZE")) d.worldSize = wholeNumber(*v, "WORLD_SIZE");
    if (cmd.count("--rank") == 0)
        if (auto v = environment("RANK")) d.rank = wholeNumber(*v, "RANK");
    const std::string worldName = cmd.count("--world-size") ? "--world-size" : "WORLD_SIZE";
    const std::string rankName = cmd.count("--rank") ? "--rank" : "RANK";
    if (d.worldSize < 1) throw InputError(worldName + ": must be at least 1, got " + std::to_string(d.worldSize));
    if (d.rank < 0 || d.rank >= d.worldSize)
        throw InputError(rankName + ": must be in 0.." + std::to_string(d.worldSize - 1) + " for world size " +
                         std::to_string(d.worldSize) + ", got " + std::to_string(d.rank));
    std::string masterName = "--master";
    if (cmd.count("--master")) {
        parseMaster(a.master, "--master", d);
    } else {
        masterName = "MASTER_PORT";
        if (auto host = environment("MASTER_ADDR")) {
            if (host->empty()) throw InputError("MASTER_ADDR: empty");
            d.masterAddress = *host;
        }
        if (auto port = environment("MASTER_PORT")) {
            d.masterPort = wholeNumber(*port, "MASTER_PORT");
            if (d.masterPort > 65535) throw InputError("MASTER_PORT: must be 0..65535, got " + *port);
        }
    }
    if (d.worldSize > 1 && d.masterPort == 0 && d.rank != 0)
        throw InputError(masterName + ": port 0 (any free port) is for rank 0; give the other ranks the port rank 0 logs");
    if (!(a.timeoutSeconds > 0)) throw InputError("--timeout-seconds: must be positive");
    if (!(a.connectTimeoutSeconds > 0)) throw InputError("--connect-timeout-seconds: must be positive");
    d.timeoutSeconds = a.timeoutSeconds;
    d.connectTimeoutSeconds = a.connectTimeoutSeconds;
    return d;
}

SamplingStreams samplingStreams(const std::string& name, int worldSize) {
    if (name == "auto") return worldSize > 1 ? SamplingStreams::PerRollout : SamplingStreams::Batch;
    if (name == "per-rollout") return SamplingStreams::PerRollout;
    if (name != "batch") throw InputError("--sampling must be auto, batch or per-rollout, got '" + name + "'");
    if (worldSize > 1)
        throw InputError("--sampling batch: a distributed run (world size " + std::to_string(worldSize) +
                         ") needs per-rollout streams");
    return SamplingStreams::Batch;
}
// The imitation teacher of `spec` (SOLVER@SECONDS): each instance solved once, its solution kept in
// `labels` by the instance's fingerprint and read back by later steps and runs (docs/policy.md
// "Imitation"); a damaged or foreign label is solved again.
std::function<Solution(const Instance&)> cachedTeacher(const std::string& spec, const std::filesystem::path& labels,
                                                       std::uint64_t seed) {
    const std::vector<BudgetedSolver> solvers = budgetedSolvers({spec}, solverRegistry(), 0);
    if (solvers.front().seconds <= 0) throw InputError("--teacher must be SOLVER@SECONDS, e.g. ls@0.5, not '" + spec + "'");
    createFolders(labels);
    return [teacher = solvers.front(), labels, seed](const Instance& instance) {
        const std::filesystem::path file =
            labels / (fingerprintHex(fnv1a(instanceToJson(instance).dump())) + "." + teacher.label + ".solution.json");
        std::error_code ec;
        if (std::filesystem::exists(file, ec)) {
            try {
                Solution cached = readSolutionFile(file);
                if (validateSolution(instance, cached).valid()) return cached;
            } catch (const Error&) {
            }
        }
        SolveOptions options;
        options.timeLimitSeconds = teacher.seconds;
        options.seed = seed;
        const SolveResult result = solveValidated(*teacher.solver, instance, options);
        writeSolutionFile(file, instance, result);
        return result.solution;
    };
}
}  // namespace

void addTrainCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        std::string distribution = "paper", out = "models/paper-q100", baseline = "pomo", reference = "ls", init,
                    teacher = "none";
        // Every family but open; the hold-down arms twice: theirs are the long detours that change the best order.
        std::string families = "columns,stacks,clamps,mixed,beams,beams";
        long long steps = 1000;
        int batch = 64, validation = 200, validationBatches = 0, evalEvery = 50, threads = 1;
        double lr = 1e-4, minutes = 1e9, checkpointMinutes = 5, clutteredShare = 0;
        std::uint64_t seed = 1;
        bool resume = false, exportOnly = false;
        PolicyConfig config;
        GeneralDistribution general;
        DistributedArgs distributed;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("train", "train the attention policy (REINFORCE, CPU); checkpoints and resumes");
    a->generator.addTo(*cmd);
    cmd->add_option("--distribution", a->distribution,
                    "paper (the §4.1 rules, --capacity) | broad (Q 50..150, demands 2..20) | cluttered (oracle "
                    "path costs of random cluttered workcells) | general (floor, wall and multi frames of --min-tasks.."
                    "--max-tasks tasks, open and cluttered, Q 50..150) | regions (runs of 22..40 consecutive tasks of the closed tour "
                    "of frames of --min-tasks..--max-tasks tasks, open unless --cluttered-share) | magazines (one magazine of "
                    "15..50 such tasks, as region decoding hands it the policy)")
        ->capture_default_str();
    cmd->add_option("--min-tasks", a->general.minTasks, "general: fewest tasks per batch; regions, magazines: of the frames cut")->capture_default_str()->check(integerIn(10, 300));
    cmd->add_option("--max-tasks", a->general.maxTasks, "general: most tasks per batch; regions, magazines: of the frames cut")->capture_default_str()->check(integerIn(10, 300));
    cmd->add_option("--frame-weights", a->general.frameWeights,
                    "general, regions, magazines: how often a batch is of floor, wall and multi frames (three relative weights)")
        ->expected(3)
        ->capture_default_str();
    cmd->add_option("--run-magazines", a->general.runMagazines,
                    "magazines: full magazines per run (1 = one magazine of 15..50 tasks; m: 15m..50m tasks, Q their nails / m), "
                    "for a cut of that many magazines per region")
        ->capture_default_str()
        ->check(integerIn(1, 4));
    cmd->add_option("--cluttered-share", a->clutteredShare,
                    "general, regions, magazines: share of instances with obstacles (oracle path costs; default general 0.3, "
                    "regions and magazines 0)")
        ->check(numberIn(0, 1));
    cmd->add_option("--candidates", a->config.candidates, "decode among this many nearest tasks (0 = all); saved with the model")
        ->capture_default_str()
        ->check(integerIn(0, InstanceBounds::maxTasks));
    cmd->add_option("--families", a->families, "cluttered: comma-separated workcell families to draw from (repeats weigh more)")
        ->capture_default_str();
    cmd->add_option("--out", a->out, "prefix: PREFIX.pt (model), PREFIX.ckpt (checkpoint), PREFIX.log.csv")->capture_default_str();
    cmd->add_option("--baseline", a->baseline, "pomo (shared multi-start) | rollout (Kool's greedy rollout + t-test)")
        ->capture_default_str();
    cmd->add_option("--teacher", a->teacher,
                    "imitation instead of REINFORCE: SOLVER@SECONDS (e.g. ls@0.5) solves each training instance once, its "
                    "tours cached in PREFIX.labels/, and the policy learns to reproduce them step by step; none: REINFORCE")
        ->capture_default_str();
    cmd->add_option("--steps", a->steps, "total optimisation steps (a resumed run counts earlier ones)")
        ->capture_default_str()
        ->check(integerIn(1, 1000000000));
    cmd->add_option("--minutes", a->minutes, "stop after this much wall time (checkpoint kept)")->check(numberIn(1e-6, 1e9));
    cmd->add_option("--batch", a->batch, "instances per step")->capture_default_str()->check(integerIn(1, 4096));
    cmd->add_option("--lr", a->lr, "Adam learning rate")->capture_default_str()->check(numberIn(1e-12, 1));
    cmd->add_option("--validation", a->validation, "validation instances (greedy cost logged)")->capture_default_str()->check(integerIn(0, 100000));
    cmd->add_option("--validation-batches", a->validationBatches,
                    "batches the validation set is drawn as (0: 10 for general, regions and magazines, whose batches are each of one "
                    "frame kind and size; else 1)")
        ->capture_default_str()
        ->check(integerIn(0, 100000));
    cmd->add_option("--reference", a->reference, "solver giving validation reference costs for the gap column, or 'none'")
        ->capture_default_str();
    cmd->add_option("--eval-every", a->evalEvery, "steps between validation lines")->capture_default_str()->check(integerIn(1, 1000000000));
    cmd->add_option("--checkpoint-minutes", a->checkpointMinutes, "minutes between checkpoints (0: after every step)")->capture_default_str()->check(numberIn(0, 1e9));
    cmd->add_option("--threads", a->threads, "torch CPU threads")->capture_default_str()->check(threadCount());
    cmd->add_option("--train-seed", a->seed, "training seed (instances, sampling, initial weights)")
        ->capture_default_str()
        ->check(seedValue());
    cmd->add_flag("--resume", a->resume, "continue from PREFIX.ckpt if it exists");
    cmd->add_flag("--export", a->exportOnly, "only write PREFIX.pt from PREFIX.ckpt (e.g. while a run goes on)");
    // No existence check here: in a distributed run only rank 0 reads it (and names it if missing).
    cmd->add_option("--init", a->init, "a fresh run starts from this policy file (fine-tuning; same architecture, or one without the detour bias)");
    cmd->add_option("--sampling", a->distributed.sampling,
                    "random streams of the sampled rollouts: batch (torch's generator; single process) | per-rollout "
                    "(one stream per rollout: independent of how the batch is split over ranks) | auto (batch for one "
                    "rank, per-rollout for several)")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "batch", "per-rollout"}));
    cmd->add_option("--world-size", a->distributed.worldSize,
                    "data-parallel training: number of ranks (default $WORLD_SIZE, else 1); --batch is per rank")
        ->capture_default_str()
        ->check(integerIn(1, 4096));
    cmd->add_option("--rank", a->distributed.rank, "this process's rank, 0..world size - 1 (default $RANK, else 0)")
        ->capture_default_str()
        ->check(integerIn(0, 4095));
    cmd->add_option("--master", a->distributed.master,
                    "HOST:PORT where rank 0 serves the rendezvous (default $MASTER_ADDR:$MASTER_PORT, else 127.0.0.1:29500; "
                    "port 0 on rank 0: any free port, logged)");
    cmd->add_option("--timeout-seconds", a->distributed.timeoutSeconds,
                    "a collective waiting longer for a peer rank ends the run")
        ->capture_default_str()
        ->check(numberIn(1e-3, 1e6));
    cmd->add_option("--connect-timeout-seconds", a->distributed.connectTimeoutSeconds,
                    "how long the ranks wait for each other at the start")
        ->capture_default_str()
        ->check(numberIn(1e-3, 1e6));
    cmd->add_option("--embedding", a->config.embeddingDim, "embedding width")->capture_default_str()->check(integerIn(1, 1024));
    cmd->add_option("--heads", a->config.heads, "attention heads")->capture_default_str()->check(integerIn(1, 64));
    cmd->add_option("--layers", a->config.encoderLayers, "encoder layers")->capture_default_str()->check(integerIn(0, 16));
    cmd->add_option("--feed-forward", a->config.feedForwardDim, "feed-forward width")->capture_default_str()->check(integerIn(1, 8192));
    cmd->add_option("--matrix-bias", a->config.matrixBias, "cost-matrix bias in encoder and decoder (true/false)")
        ->capture_default_str();
    cmd->add_option("--detour-bias", a->config.detourBias,
                    "bias on path cost minus straight-line distance in encoder and decoder (true/false)")
        ->capture_default_str();
    cmd->callback([a, cmd, &exitCode] {
        exitCode = runGuarded([&] {
            if (a->exportOnly) {
                if (!std::filesystem::exists(a->out + ".ckpt")) throw InputError(a->out + ".ckpt: no such checkpoint");
                exportPolicy(a->out + ".ckpt", a->out + ".pt");
                std::cout << "wrote " << a->out << ".pt\n";
                return 0;
            }
            if (a->config.embeddingDim % a->config.heads != 0) throw InputError("--embedding must be a multiple of --heads");
            a->config.validate();
            if (a->baseline != "pomo" && a->baseline != "rollout") throw InputError("--baseline must be pomo or rollout");
            if (a->teacher != "none" && a->config.candidates > 0)
                throw InputError(
                    "--teacher: imitation decodes among every task (--candidates 0): a teacher's move may lie beyond the " +
                    std::to_string(a->config.candidates) + " nearest");
            TrainOptions o;
            o.distributed = distributedOptions(a->distributed, *cmd);
            o.sampling = samplingStreams(a->distributed.sampling, o.distributed.worldSize);
            const int rank = o.distributed.rank, ranks = o.distributed.worldSize;
            o.config = a->config;
            std::vector<WorkcellFamily> families;
            for (const auto& f : splitCommaList(a->families, "--families")) families.push_back(parseWorkcellFamily(f));
            if (cmd->count("--cluttered-share") > 0) a->general.clutteredShare = a->clutteredShare;
            o.generate = trainingDistribution(a->distribution, a->generator.rules(), families, a->general);
            const int validationBatches =
                a->validationBatches > 0 ? a->validationBatches : std::min(defaultValidationBatches(a->distribution), std::max(1, a->validation));
            if (validationBatches > std::max(1, a->validation)) throw InputError("--validation-batches must not exceed --validation");
            // Every setting is checked above; only now may files appear (the folder first: a
            // path that cannot be created fails before the validation set is drawn and solved).
            createFolders(std::filesystem::path(a->out).parent_path());
            o.baseline = a->baseline == "pomo" ? BaselineKind::Pomo : BaselineKind::Rollout;
            if (a->teacher != "none") o.teacher = cachedTeacher(a->teacher, a->out + ".labels", a->seed);
            o.batchSize = a->batch;
            o.learningRate = a->lr;
            o.maxSteps = a->steps;
            o.maxSeconds = a->minutes * 60.0;
            o.checkpoint = a->out + ".ckpt";
            o.resume = a->resume;
            o.initialModel = a->init;
            o.checkpointMinutes = a->checkpointMinutes;
            o.logCsv = a->out + ".log.csv";
            o.evalEvery = std::max(1, a->evalEvery);
            o.seed = a->seed;
            o.threads = a->threads;
            o.log = [](const std::string& line) { std::cerr << line << std::endl; };
            // Validation: fixed batches from seeds no training step uses; each rank evaluates
            // (and solves the references of) its share.
            const IndexRange share = validationShare(a->validation, rank, ranks);
            o.validation = validationInstances(
                validationBatchStreams(a->distribution, a->generator.rules(), families, a->general, validationBatches), 0xFFFFFFFFULL + a->seed,
                a->validation, share);
            if (a->reference != "none") {
                const auto solver = solverRegistry().create(a->reference);
                for (const Instance& inst : o.validation) o.validationReference.push_back(solver->solve(inst, {}).cost);
            }
            const TrainSummary s = trainPolicy(o);  // a lost peer rank: DistributedTrainingError (io)
            if (rank != 0) {
                std::cout << "rank " << rank << " of " << ranks << ": trained " << s.steps << " steps; weights fingerprint "
                          << std::hex << s.weightsFingerprint << std::dec << "\n";
                return 0;
            }
            exportPolicy(o.checkpoint, a->out + ".pt");
            std::cout << "trained " << s.steps << " steps (" << s.instances << " instances); validation greedy cost "
                      << s.validationCost << " m; wrote " << a->out << ".pt; weights fingerprint " << std::hex
                      << s.weightsFingerprint << std::dec << "\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
