// `gantryplan train`: REINFORCE training of the attention policy on generated floor frames.
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "core/AtomicFile.h"
#include "core/Error.h"
#include "highlevel/policy/Trainer.h"
#include "pipeline/TrainingDistributions.h"

namespace gantryplan::cli {


void addTrainCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        std::string distribution = "paper", out = "models/paper-q100", baseline = "pomo", reference = "ls", init;
        // Every family but open; the hold-down arms twice: theirs are the long detours that change the best order.
        std::string families = "columns,stacks,clamps,mixed,beams,beams";
        long long steps = 1000;
        int batch = 64, validation = 200, evalEvery = 50, threads = 1;
        double lr = 1e-4, minutes = 1e9, checkpointMinutes = 5;
        std::uint64_t seed = 1;
        bool resume = false, exportOnly = false;
        PolicyConfig config;
        GeneralDistribution general;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("train", "train the attention policy (REINFORCE, CPU); checkpoints and resumes");
    a->generator.addTo(*cmd);
    cmd->add_option("--distribution", a->distribution,
                    "paper (the §4.1 rules, --capacity) | broad (Q 50..150, demands 2..20) | cluttered (oracle "
                    "path costs of random cluttered workcells) | general (floor, wall and multi frames of --min-tasks.."
                    "--max-tasks tasks, open and cluttered, Q 50..150)")
        ->capture_default_str();
    cmd->add_option("--min-tasks", a->general.minTasks, "general: fewest tasks per batch")->capture_default_str()->check(integerIn(10, 300));
    cmd->add_option("--max-tasks", a->general.maxTasks, "general: most tasks per batch")->capture_default_str()->check(integerIn(10, 300));
    cmd->add_option("--cluttered-share", a->general.clutteredShare, "general: share of instances with obstacles (oracle path costs)")
        ->capture_default_str()
        ->check(numberIn(0, 1));
    cmd->add_option("--candidates", a->config.candidates, "decode among this many nearest tasks (0 = all); saved with the model")
        ->capture_default_str()
        ->check(integerIn(0, InstanceBounds::maxTasks));
    cmd->add_option("--families", a->families, "cluttered: comma-separated workcell families to draw from (repeats weigh more)")
        ->capture_default_str();
    cmd->add_option("--out", a->out, "prefix: PREFIX.pt (model), PREFIX.ckpt (checkpoint), PREFIX.log.csv")->capture_default_str();
    cmd->add_option("--baseline", a->baseline, "pomo (shared multi-start) | rollout (Kool's greedy rollout + t-test)")
        ->capture_default_str();
    cmd->add_option("--steps", a->steps, "total optimisation steps (a resumed run counts earlier ones)")
        ->capture_default_str()
        ->check(integerIn(1, 1000000000));
    cmd->add_option("--minutes", a->minutes, "stop after this much wall time (checkpoint kept)")->check(numberIn(1e-6, 1e9));
    cmd->add_option("--batch", a->batch, "instances per step")->capture_default_str()->check(integerIn(1, 4096));
    cmd->add_option("--lr", a->lr, "Adam learning rate")->capture_default_str()->check(numberIn(1e-12, 1));
    cmd->add_option("--validation", a->validation, "validation instances (greedy cost logged)")->capture_default_str()->check(integerIn(0, 100000));
    cmd->add_option("--reference", a->reference, "solver giving validation reference costs for the gap column, or 'none'")
        ->capture_default_str();
    cmd->add_option("--eval-every", a->evalEvery, "steps between validation lines")->capture_default_str()->check(integerIn(1, 1000000000));
    cmd->add_option("--checkpoint-minutes", a->checkpointMinutes, "minutes between checkpoints")->capture_default_str()->check(numberIn(1e-6, 1e9));
    cmd->add_option("--threads", a->threads, "torch CPU threads")->capture_default_str()->check(threadCount());
    cmd->add_option("--train-seed", a->seed, "training seed (instances, sampling, initial weights)")
        ->capture_default_str()
        ->check(seedValue());
    cmd->add_flag("--resume", a->resume, "continue from PREFIX.ckpt if it exists");
    cmd->add_flag("--export", a->exportOnly, "only write PREFIX.pt from PREFIX.ckpt (e.g. while a run goes on)");
    cmd->add_option("--init", a->init, "a fresh run starts from this policy file (fine-tuning; same architecture, or one without the detour bias)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--embedding", a->config.embeddingDim, "embedding width")->capture_default_str()->check(integerIn(1, 1024));
    cmd->add_option("--heads", a->config.heads, "attention heads")->capture_default_str()->check(integerIn(1, 64));
    cmd->add_option("--layers", a->config.encoderLayers, "encoder layers")->capture_default_str()->check(integerIn(0, 16));
    cmd->add_option("--feed-forward", a->config.feedForwardDim, "feed-forward width")->capture_default_str()->check(integerIn(1, 8192));
    cmd->add_option("--matrix-bias", a->config.matrixBias, "cost-matrix bias in encoder and decoder (true/false)")
        ->capture_default_str();
    cmd->add_option("--detour-bias", a->config.detourBias,
                    "bias on path cost minus straight-line distance in encoder and decoder (true/false)")
        ->capture_default_str();
    cmd->callback([a, &exitCode] {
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
            TrainOptions o;
            o.config = a->config;
            std::vector<WorkcellFamily> families;
            for (const auto& f : splitCommaList(a->families, "--families")) families.push_back(parseWorkcellFamily(f));
            o.generate = trainingDistribution(a->distribution, a->generator.rules(), families, a->general);
            // Every setting is checked above; only now may files appear (the folder first: a
            // path that cannot be created fails before the validation set is drawn and solved).
            createFolders(std::filesystem::path(a->out).parent_path());
            o.baseline = a->baseline == "pomo" ? BaselineKind::Pomo : BaselineKind::Rollout;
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
            // Validation: a fixed batch from a seed no training step uses.
            o.validation = o.generate(0xFFFFFFFFULL + a->seed, a->validation);
            if (a->reference != "none") {
                const auto solver = solverRegistry().create(a->reference);
                for (const Instance& inst : o.validation) o.validationReference.push_back(solver->solve(inst, {}).cost);
            }
            const TrainSummary s = trainPolicy(o);
            exportPolicy(o.checkpoint, a->out + ".pt");
            std::cout << "trained " << s.steps << " steps (" << s.instances << " instances); validation greedy cost "
                      << s.validationCost << " m; wrote " << a->out << ".pt\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
