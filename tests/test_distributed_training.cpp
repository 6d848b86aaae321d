// Data-parallel training: the c10d rank group, batch statistics across ranks, and the trainer with
// several ranks against one process. Ranks run as threads of the test process, each with its own
// process group; they meet through a file store in a fresh folder (no ports to collide with tests
// running beside) except where the TCP rendezvous itself is under test (port 0: any free port).
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "AttentionModel.h"
#include "ModelFile.h"
#include "PolicyTestHelpers.h"
#include "RankGroup.h"
#include "Rollout.h"
#include "SynchronizedBatchNorm.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/policy/Trainer.h"

using namespace gantryplan;
using namespace gantryplan::policy;
namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Runs body(rank) on one thread per rank; the first failure is rethrown once all have ended.
template <typename Body>
void onRanks(int worldSize, Body body) {
    std::vector<std::exception_ptr> errors(worldSize);
    std::vector<std::thread> threads;
    for (int r = 0; r < worldSize; ++r)
        threads.emplace_back([&, r] {
            try {
                body(r);
            } catch (...) {
                errors[r] = std::current_exception();
            }
        });
    for (auto& t : threads) t.join();
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

DistributedOptions fileRendezvous(const fs::path& dir, int rank, int worldSize, double timeoutSeconds = 30) {
    DistributedOptions d;
    d.worldSize = worldSize;
    d.rank = rank;
    d.rendezvousFile = dir / "rendezvous";
    d.timeoutSeconds = timeoutSeconds;
    d.connectTimeoutSeconds = 30;
    return d;
}

double maxDifference(const torch::Tensor& a, const torch::Tensor& b) {
    return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

bool endsWith(const std::string& text, const std::string& tail) {
    return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// The biases of the layers whose outputs go straight into a batch normalisation (the skip
// connection adds them before it): normalisation subtracts any constant they add, so their
// gradient is zero in exact arithmetic and what a run computes for it is float rounding noise.
// Adam divides by the gradient's own size, so that noise moves them by up to about a learning
// rate per step, differently in every summation order. The running means absorb them.
bool isNormalisedAway(const std::string& name) {
    return endsWith(name, "attn_out.bias") || endsWith(name, "ff2.bias") || endsWith(name, "running_mean");
}

// Largest difference over the parameters (and, if asked, buffers) of two models of one
// architecture, among those normalised away or the others.
double maxDifference(AttentionModel& a, AttentionModel& b, bool normalisedAway, bool withBuffers = true) {
    double worst = 0;
    const auto pa = a->named_parameters(), pb = b->named_parameters();
    for (const auto& p : pa)
        if (isNormalisedAway(p.key()) == normalisedAway) worst = std::max(worst, maxDifference(p.value(), pb[p.key()]));
    if (!withBuffers) return worst;
    const auto ba = a->named_buffers(), bb = b->named_buffers();
    for (const auto& buffer : ba)
        if (isNormalisedAway(buffer.key()) == normalisedAway)
            worst = std::max(worst, maxDifference(buffer.value(), bb[buffer.key()]));
    return worst;
}

constexpr std::uint64_t kTrainSeed = 9;

TrainOptions tinyRun(BaselineKind baseline, int batchSize, const fs::path& checkpoint) {
    TrainOptions o;
    o.config = test::tinyPolicyConfig();
    o.generate = [](std::uint64_t seed, int first, int count) { return test::randomBatchSlice(seed, first, count, 7, 12, 6); };
    o.baseline = baseline;
    o.batchSize = batchSize;
    o.learningRate = 3e-3;
    o.maxSteps = 4;
    o.evalEvery = 1;
    o.checkpoint = checkpoint;
    o.seed = kTrainSeed;
    o.sampling = SamplingStreams::PerRollout;
    return o;
}

std::vector<std::string> baselineReplacements(const std::vector<std::string>& log) {
    std::vector<std::string> out;
    for (const auto& line : log)
        if (line.find("baseline replaced") != std::string::npos) out.push_back(line);
    return out;
}
}  // namespace

TEST(SynchronizedBatchNorm, TwoRanksOfHalfTheRowsNormaliseAndDifferentiateLikeOneBatchNormOfAllRows) {
    const fs::path dir = test::freshTempDir("syncbn");
    torch::manual_seed(4);
    const int64_t M = 24, D = 5, half = M / 2;
    // Rank 1's rows come from another distribution, so statistics per rank would be far off.
    torch::Tensor rows = torch::randn({M, D});
    rows.slice(0, half).mul_(2.0).add_(3.0);
    const torch::Tensor outputGradient = torch::randn({M, D});
    torch::nn::BatchNorm1d reference(D);
    {
        torch::NoGradGuard noGrad;
        reference->weight.uniform_(0.5, 1.5);
        reference->bias.uniform_(-0.5, 0.5);
    }
    const torch::Tensor weight = reference->weight.detach().clone(), bias = reference->bias.detach().clone();
    const torch::Tensor referenceInput = rows.clone().requires_grad_(true);
    const torch::Tensor referenceOutput = reference->forward(referenceInput);
    (referenceOutput * outputGradient).sum().backward();

    struct RankResult {
        torch::Tensor output, inputGradient, weightGradient, biasGradient, runningMean, runningVar;
        int64_t batchesTracked = 0;
    };
    std::vector<RankResult> results(2);
    onRanks(2, [&](int rank) {
        const auto group = RankGroup::join(fileRendezvous(dir, rank, 2), nullptr);
        torch::nn::BatchNorm1d norm(D);
        {
            torch::NoGradGuard noGrad;
            norm->weight.copy_(weight);
            norm->bias.copy_(bias);
        }
        const torch::Tensor input = rows.slice(0, rank * half, (rank + 1) * half).clone().requires_grad_(true);
        const torch::Tensor output = synchronizedBatchNorm(input, *norm, group);
        (output * outputGradient.slice(0, rank * half, (rank + 1) * half)).sum().backward();
        results[rank] = {output.detach(), input.grad(), norm->weight.grad(), norm->bias.grad(),
                         norm->running_mean.clone(), norm->running_var.clone(), norm->num_batches_tracked.item<int64_t>()};
    });

    // Float results of order 1 computed in another order (statistics summed in double): a few ulps.
    const double tolerance = 1e-5;
    EXPECT_LE(maxDifference(torch::cat({results[0].output, results[1].output}), referenceOutput), tolerance);
    EXPECT_LE(maxDifference(torch::cat({results[0].inputGradient, results[1].inputGradient}), referenceInput.grad()), tolerance);
    // The ranks' parameter gradients add up to the whole batch's (what the gradient all-reduce forms).
    EXPECT_LE(maxDifference(results[0].weightGradient + results[1].weightGradient, reference->weight.grad()), tolerance);
    EXPECT_LE(maxDifference(results[0].biasGradient + results[1].biasGradient, reference->bias.grad()), tolerance);
    EXPECT_LE(maxDifference(results[0].runningMean, reference->running_mean), tolerance);
    EXPECT_LE(maxDifference(results[0].runningVar, reference->running_var), tolerance);
    EXPECT_EQ(results[0].batchesTracked, 1);
    EXPECT_TRUE(torch::equal(results[0].runningMean, results[1].runningMean));
    EXPECT_TRUE(torch::equal(results[0].runningVar, results[1].runningVar));

    // The test can tell: per-rank statistics put rank 1's outputs far from the whole batch's.
    torch::nn::BatchNorm1d perRank(D);
    {
        torch::NoGradGuard noGrad;
        perRank->weight.copy_(weight);
        perRank->bias.copy_(bias);
    }
    EXPECT_GT(maxDifference(perRank->forward(rows.slice(0, half)), referenceOutput.slice(0, half)), 0.5);
}

TEST(RankGroup, MeetsOnAnyFreePortAndAPeerThatLeavesEndsTheOthersCollectiveAtOnce) {
    std::promise<int> port;
    std::promise<void> rankOneLeft;
    std::vector<torch::Tensor> sums(2);
    std::vector<std::vector<double>> gathered(2);
    std::vector<std::string> broadcast(2);
    std::string failure;
    double failureSeconds = -1;
    constexpr double kTimeout = 20;
    onRanks(2, [&](int rank) {
        DistributedOptions d;
        d.worldSize = 2;
        d.rank = rank;
        d.timeoutSeconds = kTimeout;
        d.connectTimeoutSeconds = 20;
        d.masterPort = 0;
        if (rank == 1) {
            auto chosen = port.get_future();
            ASSERT_EQ(chosen.wait_for(std::chrono::seconds(20)), std::future_status::ready);
            d.masterPort = chosen.get();
        }
        auto group = RankGroup::join(d, [&](const std::string& line) {
            const std::string marker = "rendezvous at 127.0.0.1:";
            if (const size_t at = line.find(marker); rank == 0 && at != std::string::npos)
                port.set_value(std::stoi(line.substr(at + marker.size())));
        });
        sums[rank] = torch::tensor({1.0 + rank, 10.0}, torch::kDouble);
        group->sumInPlace(sums[rank]);
        gathered[rank] = group->gatherConcatenated(rank == 0 ? std::vector<double>{1, 2} : std::vector<double>{3});
        broadcast[rank] = group->broadcastFromRankZero(rank == 0 ? "from rank 0" : "ignored");
        if (rank == 1) {
            group.reset();
            rankOneLeft.set_value();
            return;
        }
        rankOneLeft.get_future().wait();
        torch::Tensor t = torch::ones({3});
        const auto start = Clock::now();
        try {
            group->sumInPlace(t);
        } catch (const DistributedTrainingError& e) {
            failure = e.what();
            failureSeconds = secondsSince(start);
        }
    });
    for (int rank = 0; rank < 2; ++rank) {
        EXPECT_TRUE(torch::equal(sums[rank], torch::tensor({3.0, 20.0}, torch::kDouble)));
        EXPECT_EQ(gathered[rank], (std::vector<double>{1, 2, 3}));
        EXPECT_EQ(broadcast[rank], "from rank 0");
    }
    ASSERT_FALSE(failure.empty()) << "the all-reduce without its peer did not fail";
    EXPECT_LT(failureSeconds, kTimeout / 2) << "a peer that closed its connection is noticed at once";
    EXPECT_NE(failure.find("rank 0 of 2: all-reduce failed"), std::string::npos) << failure;
    EXPECT_EQ(failure.find('\n'), std::string::npos) << failure;
}

TEST(RankGroup, ARankWhosePeersNeverComeGivesUpAfterTheConnectTimeoutNotTheCollectiveOne) {
    for (const bool tcp : {true, false}) {
        const fs::path dir = test::freshTempDir("lonely");
        DistributedOptions d = fileRendezvous(dir, 0, 2, 600);
        d.connectTimeoutSeconds = 2;
        if (tcp) d.rendezvousFile.clear(), d.masterPort = 0;
        const auto start = std::chrono::steady_clock::now();
        try {
            RankGroup::join(d, {});
            FAIL() << "joined without its peer";
        } catch (const DistributedTrainingError& e) {
            EXPECT_NE(std::string(e.what()).find("cannot join the other ranks"), std::string::npos) << e.what();
        }
        // Far below the 600 s collective timeout (the join once waited for it).
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 60.0) << (tcp ? "tcp" : "file");
    }
}

TEST(RankGroup, APeerThatHangsEndsTheOthersCollectiveAfterTheTimeout) {
    const fs::path dir = test::freshTempDir("hang");
    constexpr double kTimeout = 1.0;
    std::promise<void> rankZeroDone;
    std::string failure;
    double failureSeconds = -1;
    onRanks(2, [&](int rank) {
        const auto group = RankGroup::join(fileRendezvous(dir, rank, 2, kTimeout), nullptr);
        if (rank == 1) {  // joins, then never takes part in the collective
            rankZeroDone.get_future().wait();
            return;
        }
        torch::Tensor t = torch::ones({3});
        const auto start = Clock::now();
        try {
            group->sumInPlace(t);
        } catch (const DistributedTrainingError& e) {
            failure = e.what();
            failureSeconds = secondsSince(start);
        }
        rankZeroDone.set_value();
    });
    ASSERT_FALSE(failure.empty()) << "the all-reduce with a silent peer did not fail";
    EXPECT_GE(failureSeconds, 0.9 * kTimeout);
    EXPECT_LT(failureSeconds, kTimeout + 10);
    EXPECT_NE(failure.find("1.0 s timeout"), std::string::npos) << failure;
}

class DistributedTraining : public ::testing::TestWithParam<BaselineKind> {};

TEST_P(DistributedTraining, TwoRanksOfBatchBEndWhereOneProcessOfBatch2BEnds) {
    const fs::path dir = test::freshTempDir("equivalence");
    constexpr int B = 6, kValidation = 11;
    const std::vector<Instance> validation = test::randomBatch(4242, kValidation, 7, 12, 6);

    TrainOptions one = tinyRun(GetParam(), 2 * B, dir / "one.ckpt");
    one.validation = validation;
    std::vector<std::string> oneLog;
    one.log = [&](const std::string& line) { oneLog.push_back(line); };
    const TrainSummary single = trainPolicy(one);

    std::vector<TrainSummary> summaries(2);
    std::vector<std::vector<std::string>> logs(2);
    onRanks(2, [&](int rank) {
        TrainOptions o = tinyRun(GetParam(), B, dir / ("rank" + std::to_string(rank) + ".ckpt"));
        o.distributed = fileRendezvous(dir, rank, 2);
        const IndexRange share = validationShare(kValidation, rank, 2);
        o.validation.assign(validation.begin() + share.first, validation.begin() + share.first + share.count);
        o.log = [&logs, rank](const std::string& line) { logs[rank].push_back(line); };
        summaries[rank] = trainPolicy(o);
    });

    EXPECT_EQ(summaries[0].steps, 4);
    EXPECT_EQ(summaries[0].instances, single.instances);
    EXPECT_EQ(summaries[0].weightsFingerprint, summaries[1].weightsFingerprint) << "the ranks' weights differ";
    EXPECT_TRUE(fs::exists(dir / "rank0.ckpt"));
    EXPECT_FALSE(fs::exists(dir / "rank1.ckpt")) << "only rank 0 writes";

    AttentionModel oneProcess = loadModel(dir / "one.ckpt"), twoRanks = loadModel(dir / "rank0.ckpt");
    torch::manual_seed(kTrainSeed);
    AttentionModel initial(test::tinyPolicyConfig());  // the trainer's initial weights
    // The runs sum the same numbers in another order (gradients of two half batches, statistics
    // in double): float rounding of about 1e-7 relative. Measured: 1.2e-7 (POMO) and 2.5e-7
    // (rollout) after 4 steps; with per-rank batch statistics instead, 2e-2. The bound, 1e-5, is
    // 1/300 of one Adam step (about the learning rate, 3e-3).
    const double tolerance = 1e-5;
    EXPECT_LE(maxDifference(oneProcess, twoRanks, false), tolerance);
    EXPECT_GT(maxDifference(oneProcess, initial, false, /*withBuffers=*/false), 100 * tolerance)
        << "training did not move the weights";
    // What is normalised away moves by rounding noise (isNormalisedAway): each run by at most
    // about a learning rate per step.
    EXPECT_LE(maxDifference(oneProcess, twoRanks, true), 2 * 4 * one.learningRate);
    EXPECT_NEAR(summaries[0].validationCost, single.validationCost, 1e-5 * single.validationCost);
    // The rollout baseline's test saw the gathered validation set: the same decisions.
    EXPECT_EQ(baselineReplacements(logs[0]), baselineReplacements(oneLog));
    if (GetParam() == BaselineKind::Rollout) {
        EXPECT_FALSE(baselineReplacements(oneLog).empty()) << "no baseline decision was tested";
    }
}

INSTANTIATE_TEST_SUITE_P(Baselines, DistributedTraining, ::testing::Values(BaselineKind::Pomo, BaselineKind::Rollout),
                         [](const ::testing::TestParamInfo<BaselineKind>& info) {
                             return info.param == BaselineKind::Pomo ? std::string("Pomo") : std::string("Rollout");
                         });

TEST(DistributedTrainingResume, ResumedRanksContinueExactlyAsAnUninterruptedRunFromRankZerosCheckpoint) {
    const fs::path dir = test::freshTempDir("resume");
    constexpr int B = 4;
    const std::vector<Instance> validation = test::randomBatch(77, 8, 7, 12, 6);
    auto run = [&](const std::string& name, long long steps, bool resume) {
        std::vector<TrainSummary> summaries(2);
        const fs::path rendezvous = dir / name;
        fs::create_directories(rendezvous);
        onRanks(2, [&](int rank) {
            // Rank 1's checkpoint path never holds a file: it resumes from what rank 0 sends.
            TrainOptions o = tinyRun(BaselineKind::Pomo, B, rank == 0 ? dir / (name + ".ckpt") : dir / "none.ckpt");
            o.maxSteps = steps;
            o.evalEvery = 2;
            o.resume = resume;
            o.distributed = fileRendezvous(rendezvous, rank, 2);
            const IndexRange share = validationShare(8, rank, 2);
            o.validation.assign(validation.begin() + share.first, validation.begin() + share.first + share.count);
            summaries[rank] = trainPolicy(o);
        });
        EXPECT_EQ(summaries[0].weightsFingerprint, summaries[1].weightsFingerprint) << name;
        return summaries[0];
    };
    const TrainSummary straight = run("straight", 4, false);
    EXPECT_EQ(run("split", 2, false).steps, 2);
    fs::copy_file(dir / "split.ckpt", dir / "split-resumed.ckpt");
    const TrainSummary resumed = run("split-resumed", 4, true);
    EXPECT_EQ(resumed.steps, 4);
    EXPECT_EQ(resumed.instances, straight.instances);
    EXPECT_EQ(resumed.weightsFingerprint, straight.weightsFingerprint) << "the resumed run went elsewhere";
    EXPECT_FALSE(fs::exists(dir / "none.ckpt"));
}

TEST(DistributedTrainingSettings, RanksStartedWithDifferentSettingsAllRefuseNamingTheRank) {
    const fs::path dir = test::freshTempDir("settings");
    std::vector<std::string> errors(2);
    onRanks(2, [&](int rank) {
        TrainOptions o = tinyRun(BaselineKind::Pomo, rank == 1 ? 5 : 4, dir / "never.ckpt");
        o.distributed = fileRendezvous(dir, rank, 2);
        try {
            trainPolicy(o);
        } catch (const InputError& e) {
            errors[rank] = e.what();
        }
    });
    for (const std::string& e : errors) EXPECT_NE(e.find("rank(s) 1 differ from rank 0"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir / "never.ckpt"));
}

// The single-process loop as it was before distributed training, written out: the trainer's
// default (world size 1, torch's generator for sampling) must still follow it bit for bit, since
// the shipped models' logs came from it.
class ClassicTraining : public ::testing::TestWithParam<BaselineKind> {};

TEST_P(ClassicTraining, OneProcessWithBatchSamplingFollowsTheClassicLoopBitForBit) {
    const fs::path dir = test::freshTempDir("classic");
    constexpr int B = 5, kSteps = 3;
    TrainOptions o = tinyRun(GetParam(), B, dir / "t.ckpt");
    o.sampling = SamplingStreams::Batch;
    o.maxSteps = kSteps;
    o.evalEvery = 1000;
    trainPolicy(o);
    AttentionModel trained = loadModel(dir / "t.ckpt");

    torch::manual_seed(o.seed);
    AttentionModel model(o.config);
    AttentionModel baseline{nullptr};
    if (GetParam() == BaselineKind::Rollout) {
        baseline = AttentionModel(o.config);
        std::stringstream buffer;
        torch::serialize::OutputArchive out;
        model->save(out);
        out.save_to(buffer);
        torch::serialize::InputArchive in;
        in.load_from(buffer);
        baseline->load(in);
        baseline->eval();
    }
    torch::optim::Adam optimizer(model->parameters(), torch::optim::AdamOptions(o.learningRate));
    model->train();
    for (int step = 0; step < kSteps; ++step) {
        torch::manual_seed(o.seed * 1000003ULL + step);
        const std::vector<Instance> instances = o.generate(o.seed * 7919ULL + step, 0, B);
        std::vector<const Instance*> pointers;
        for (const Instance& i : instances) pointers.push_back(&i);
        const PolicyBatch batch = makeBatch(pointers);
        RolloutOptions sampling;
        sampling.choice = Choice::Sample;
        torch::Tensor loss;
        if (GetParam() == BaselineKind::Pomo) {
            const int R = batch.nodes() - 1;
            sampling.forcedFirst = torch::arange(1, R + 1, torch::kLong).repeat({batch.size()});
            const Rollout r = rollout(model, repeatEach(model->encode(batch), R), batch.repeatEach(R), sampling);
            const torch::Tensor cost = r.cost.view({batch.size(), R});
            loss = ((cost - cost.mean(1, true)).detach() * r.logProb.view({batch.size(), R})).mean();
        } else {
            const Rollout r = rollout(model, model->encode(batch), batch, sampling);
            torch::Tensor base;
            {
                torch::NoGradGuard noGrad;
                base = rollout(baseline, baseline->encode(batch), batch, {}).cost;
            }
            loss = ((r.cost - base).detach() * r.logProb).mean();
        }
        optimizer.zero_grad();
        loss.backward();
        torch::nn::utils::clip_grad_norm_(model->parameters(), 1.0);
        optimizer.step();
    }
    const auto expected = model->named_parameters();
    for (const auto& p : trained->named_parameters()) EXPECT_TRUE(torch::equal(p.value(), expected[p.key()])) << p.key();
    const auto expectedBuffers = model->named_buffers();
    for (const auto& b : trained->named_buffers()) EXPECT_TRUE(torch::equal(b.value(), expectedBuffers[b.key()])) << b.key();
}

INSTANTIATE_TEST_SUITE_P(Baselines, ClassicTraining, ::testing::Values(BaselineKind::Pomo, BaselineKind::Rollout),
                         [](const ::testing::TestParamInfo<BaselineKind>& info) {
                             return info.param == BaselineKind::Pomo ? std::string("Pomo") : std::string("Rollout");
                         });
