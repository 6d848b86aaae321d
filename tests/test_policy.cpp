#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>

#include "AttentionModel.h"
#include "ModelFile.h"
#include "PolicyTestHelpers.h"
#include "Rollout.h"
#include "RolloutRandomStreams.h"
#include "SdvrpState.h"
#include "TeacherActions.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/ExactSolver.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/highlevel/policy/Trainer.h"

using namespace gantryplan;
using namespace gantryplan::policy;

namespace {
using test::randomBatch;
PolicyConfig tinyConfig() { return test::tinyPolicyConfig(); }

// Both rollouts took the same action at every step.
void expectSameActions(const Rollout& a, const Rollout& b) {
    ASSERT_EQ(a.actions.size(), b.actions.size());
    for (size_t s = 0; s < a.actions.size(); ++s) EXPECT_TRUE(torch::equal(a.actions[s], b.actions[s]));
}

std::vector<const Instance*> ptrs(const std::vector<Instance>& v) {
    std::vector<const Instance*> p;
    for (const auto& i : v) p.push_back(&i);
    return p;
}
}  // namespace

TEST(SdvrpState, MasksAndTransitionsOnAHandBuiltInstance) {
    // Depot + 3 tasks with demands 4, 7, 0 and Q = 5.
    const Instance inst = Instance::fromCoordinates("h", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {4, 7, 0}, 5);
    const PolicyBatch batch = makeBatch({&inst});
    SdvrpState s(batch);
    auto mask = [&] { return s.infeasible()[0]; };
    // Start at the depot: depot masked (tasks are feasible), task 3 has no demand.
    EXPECT_TRUE(mask()[0].item<bool>());
    EXPECT_FALSE(mask()[1].item<bool>());
    EXPECT_FALSE(mask()[2].item<bool>());
    EXPECT_TRUE(mask()[3].item<bool>());
    s.step(torch::tensor({2}, torch::kLong));  // deliver min(7, 5) = 5 to task 2
    EXPECT_FLOAT_EQ(s.lastDelivered()[0].item<float>(), 5.0f);
    EXPECT_FLOAT_EQ(s.remaining()[0][2].item<float>(), 2.0f);
    EXPECT_FLOAT_EQ(s.magazine()[0].item<float>(), 0.0f);
    // Empty magazine: every task masked, only the depot is allowed.
    EXPECT_FALSE(mask()[0].item<bool>());
    EXPECT_TRUE(mask()[1].item<bool>());
    EXPECT_TRUE(mask()[2].item<bool>());
    s.step(torch::tensor({0}, torch::kLong));  // refill
    EXPECT_FLOAT_EQ(s.magazine()[0].item<float>(), 5.0f);
    EXPECT_TRUE(mask()[0].item<bool>());       // depot twice in a row is not allowed
    s.step(torch::tensor({1}, torch::kLong));  // 4 nails to task 1, magazine 1 left
    EXPECT_FLOAT_EQ(s.magazine()[0].item<float>(), 1.0f);
    EXPECT_FALSE(mask()[0].item<bool>());      // away from the depot: going back is allowed
    EXPECT_TRUE(mask()[1].item<bool>());       // task 1 is done
    s.step(torch::tensor({2}, torch::kLong));  // 1 nail to task 2
    EXPECT_FLOAT_EQ(s.remaining()[0][2].item<float>(), 1.0f);
    EXPECT_FALSE(s.allDone());
    s.step(torch::tensor({0}, torch::kLong));
    s.step(torch::tensor({2}, torch::kLong));
    s.step(torch::tensor({0}, torch::kLong));
    EXPECT_TRUE(s.allDone());
    // Travelled: 0-2 (1) 2-0 (1) 0-1 (1) 1-2 (sqrt 2) 2-0 (1) 0-2 (1) 2-0 (1), scaled by the 1 m extent.
    EXPECT_NEAR(s.cost()[0].item<float>(), 6 + std::sqrt(2.0), 1e-5);
}

TEST(Policy, EveryDecodedSolutionIsValidIncludingForcedSplits) {
    torch::manual_seed(3);
    AttentionModel model(tinyConfig());
    model->eval();
    torch::NoGradGuard noGrad;
    for (int trial = 0; trial < 20; ++trial) {
        const int capacity = 3 + trial % 8;
        const auto instances = randomBatch(100 + trial, 8, 2 + trial % 7, capacity, 12);  // demands up to 12 > Q
        const PolicyBatch batch = makeBatch(ptrs(instances), trial % 8);
        for (Choice choice : {Choice::Greedy, Choice::Sample}) {
            RolloutOptions o;
            o.choice = choice;
            o.topP = 0.9;
            const Rollout r = rollout(model, model->encode(batch), batch, o);
            for (int b = 0; b < batch.size(); ++b) {
                const Solution sol = decodeSolution(r, b);
                const ValidationReport rep = validateSolution(instances[b], sol);
                ASSERT_TRUE(rep.valid()) << rep.summary();
                EXPECT_NEAR(solutionCost(instances[b], sol), (r.cost[b] * batch.scale[b]).item<double>(), 1e-3);
            }
        }
    }
}

TEST(Policy, SaveLoadGivesIdenticalOutputsAndOtherArchitecturesAreRefused) {
    const auto dir = test::freshTempDir("policy");
    torch::manual_seed(11);
    AttentionModel model(tinyConfig());
    model->eval();
    saveModel(model, dir / "m.pt");
    AttentionModel loaded = loadModel(dir / "m.pt", tinyConfig());
    loaded->eval();
    const auto instances = randomBatch(5, 4, 6, 10, 8);
    const PolicyBatch batch = makeBatch(ptrs(instances));
    torch::NoGradGuard noGrad;
    const Rollout a = rollout(model, model->encode(batch), batch, {});
    const Rollout b = rollout(loaded, loaded->encode(batch), batch, {});
    EXPECT_TRUE(torch::equal(a.cost, b.cost));
    ASSERT_NO_FATAL_FAILURE(expectSameActions(a, b));

    PolicyConfig other = tinyConfig();
    other.embeddingDim = 32;
    try {
        loadModel(dir / "m.pt", other);
        FAIL() << "expected refusal";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "junk.pt") << "not a model";
    EXPECT_THROW(loadModel(dir / "junk.pt"), InputError);
    EXPECT_THROW(loadModel(dir / "missing.pt"), InputError);
}

TEST(Policy, SolverIsDeterministicBySeedAndValid) {
    const auto dir = test::freshTempDir("policysolver");
    torch::manual_seed(2);
    AttentionModel model(tinyConfig());
    saveModel(model, dir / "m.pt");
    const auto instances = randomBatch(9, 3, 7, 9, 6);
    DecodeOptions d;
    d.samples = 8;
    d.augmentations = 8;
    d.multiStart = true;
    const PolicySolver solver("policy-test", dir / "m.pt", d);
    for (const Instance& inst : instances) {
        SolveOptions o;
        o.seed = 4;
        const SolveResult a = solver.solve(inst, o), b = solver.solve(inst, o);
        EXPECT_EQ(a.solution, b.solution);
        EXPECT_TRUE(validateSolution(inst, a.solution).valid());
        const SolveResult greedy = PolicySolver("g", dir / "m.pt", DecodeOptions{}).solve(inst, o);
        EXPECT_LE(a.cost, greedy.cost + 1e-9);  // the best-of set contains the greedy rollout
    }
}

TEST(Policy, ShortTrainingRunClearlyLowersGreedyCost) {
    const auto dir = test::freshTempDir("train");
    TrainOptions o;
    o.config = tinyConfig();
    o.generate = [](std::uint64_t seed, int first, int count) { return test::randomBatchSlice(seed, first, count, 8, 15, 6); };
    o.validation = randomBatch(424242, 128, 8, 15, 6);
    o.batchSize = 32;
    o.learningRate = 1e-3;
    o.maxSteps = 0;
    o.checkpoint = dir / "t.ckpt";
    o.seed = 5;
    trainPolicy(o);  // 0 steps: writes the initial weights to the checkpoint
    AttentionModel initial = loadModel(dir / "t.ckpt");
    std::vector<const Instance*> val = ptrs(o.validation);
    auto greedyMean = [&](AttentionModel& m) {
        torch::NoGradGuard g;
        m->eval();
        const PolicyBatch b = makeBatch(val);
        return (rollout(m, m->encode(b), b, {}).cost * b.scale).mean().item<double>();
    };
    const double before = greedyMean(initial);
    o.maxSteps = 300;
    o.evalEvery = 100;
    o.resume = true;
    const TrainSummary s = trainPolicy(o);
    EXPECT_EQ(s.steps, 300);
    AttentionModel trained = loadModel(dir / "t.ckpt");
    const double after = greedyMean(trained);
    EXPECT_LT(after, 0.85 * before) << "before " << before << " after " << after;
}

TEST(Policy, ATeachersToursReplayIntoTheEnvironmentsActionsEitherWay) {
    AttentionModel model(tinyConfig());
    model->eval();
    const ExactSolver exact;
    for (const Instance& instance : randomBatch(71, 6, 8, 15, 6)) {
        SCOPED_TRACE(instance.name());
        const SolveResult teacher = exact.solve(instance, {});
        for (const bool reversed : {false, true}) {
            const std::vector<int64_t> actions = teacherActions(instance, teacher.solution, reversed);
            ASSERT_EQ(actions.back(), 0);
            // Forced through the environment: every action allowed, every nail served when they end.
            std::vector<torch::Tensor> steps;
            for (const int64_t a : actions) steps.push_back(torch::tensor({a}, torch::kLong));
            RolloutOptions forced;
            forced.teacher = &steps;
            const PolicyBatch batch = makeBatch({&instance});
            const Rollout r = rollout(model, model->encode(batch), batch, forced);
            EXPECT_EQ(r.actions.size(), actions.size());
            EXPECT_TRUE(std::isfinite(r.logProb.item<double>()));
            // The environment delivers all it can at a visit: with its split visits driven last
            // each tour delivers what the teacher's does, at the teacher's length.
            EXPECT_NEAR((r.cost * batch.scale).item<double>(), teacher.cost, 0.001 * teacher.cost);
        }
    }
    // One tour (a magazine for everything): the actions are the tour's tasks in its order or reversed.
    const Instance single = randomBatch(72, 1, 6, 1000, 6).front();
    Solution tour;
    tour.tours.push_back({{{3, single.demand(3)},
                           {1, single.demand(1)},
                           {6, single.demand(6)},
                           {2, single.demand(2)},
                           {5, single.demand(5)},
                           {4, single.demand(4)}}});
    EXPECT_EQ(teacherActions(single, tour), (std::vector<int64_t>{3, 1, 6, 2, 5, 4, 0}));
    EXPECT_EQ(teacherActions(single, tour, true), (std::vector<int64_t>{4, 5, 2, 6, 1, 3, 0}));
    // A tour that leaves nails owed: the replay delivers them, nearest first, before the storage.
    Solution partial;
    partial.tours.push_back({{{3, single.demand(3)}}});
    const std::vector<int64_t> completed = teacherActions(single, partial);
    EXPECT_EQ(completed.front(), 3);
    EXPECT_EQ(completed.size(), 8u);  // the storage after 3, then the five others and the storage
}

TEST(Policy, ImitationTeachesAModelToDecodeItsTeachersTours) {
    // The teacher is nearest neighbour, a policy a small model can learn: after a short imitation
    // run the teacher's next node is far likelier and the greedy tours' lengths closer to its.
    const auto dir = test::freshTempDir("imitate");
    const NearestNeighbourSolver nn;
    TrainOptions o;
    o.config = tinyConfig();
    o.generate = [](std::uint64_t seed, int first, int count) { return test::randomBatchSlice(seed, first, count, 8, 15, 6); };
    o.validation = randomBatch(424243, 64, 8, 15, 6);
    o.teacher = [&nn](const Instance& instance) { return nn.solve(instance, {}).solution; };
    o.batchSize = 32;
    o.learningRate = 1e-3;
    o.maxSteps = 0;
    o.checkpoint = dir / "t.ckpt";
    o.seed = 9;
    trainPolicy(o);
    AttentionModel initial = loadModel(dir / "t.ckpt");
    std::vector<const Instance*> val = ptrs(o.validation);
    auto distanceToTeacher = [&](AttentionModel& m) {
        torch::NoGradGuard g;
        m->eval();
        const PolicyBatch b = makeBatch(val);
        const Rollout r = rollout(m, m->encode(b), b, {});
        double gap = 0;
        for (size_t i = 0; i < val.size(); ++i)
            gap += std::abs((r.cost[static_cast<int64_t>(i)] * b.scale[static_cast<int64_t>(i)]).item<double>() -
                            nn.solve(*val[i], {}).cost);
        return gap / static_cast<double>(val.size());
    };
    // The teacher's next node's negative log-likelihood per step, on the validation frames.
    auto nllPerStep = [&](AttentionModel& m) {
        torch::NoGradGuard g;
        m->eval();
        double nll = 0;
        size_t count = 0;
        for (const Instance* instance : val) {
            const std::vector<int64_t> actions = teacherActions(*instance, nn.solve(*instance, {}).solution);
            std::vector<torch::Tensor> steps;
            for (const int64_t a : actions) steps.push_back(torch::tensor({a}, torch::kLong));
            RolloutOptions forced;
            forced.teacher = &steps;
            const PolicyBatch b = makeBatch({instance});
            nll -= rollout(m, m->encode(b), b, forced).logProb.item<double>();
            count += actions.size();
        }
        return nll / static_cast<double>(count);
    };
    const double before = distanceToTeacher(initial), nllBefore = nllPerStep(initial);
    o.maxSteps = 300;
    o.evalEvery = 100;
    o.resume = true;
    EXPECT_EQ(trainPolicy(o).steps, 300);
    AttentionModel trained = loadModel(dir / "t.ckpt");
    const double after = distanceToTeacher(trained), nllAfter = nllPerStep(trained);
    EXPECT_LT(nllAfter, 0.4 * nllBefore) << nllBefore << " -> " << nllAfter;
    EXPECT_LT(after, 0.8 * before) << "before " << before << " after " << after;
    // A teacher's move may lie beyond the nearest candidates: refused before any step.
    o.config.candidates = 3;
    o.resume = false;
    o.checkpoint = dir / "c.ckpt";
    EXPECT_THROW(trainPolicy(o), InputError);
}

TEST(Policy, AValidationSetOfSeveralBatchesIsTheirSlicesInOrderSharedByRanksAndEvaluatesAcrossSizes) {
    // Batch k of seed s has 6 + s % 3 tasks: the three batches below are of three sizes.
    auto generate = [](std::uint64_t seed, int first, int count) {
        return test::randomBatchSlice(seed, first, count, 6 + static_cast<int>(seed % 3), 15, 6);
    };
    auto matrices = [](const std::vector<Instance>& set) {
        std::vector<std::vector<double>> out;
        for (const Instance& i : set) out.push_back(i.flatMatrix());
        return out;
    };
    EXPECT_EQ(matrices(validationInstances(generate, 7, 10, 1, {0, 10})), matrices(generate(7, 0, 10)));
    const std::vector<Instance> three = validationInstances(generate, 7, 10, 3, {0, 10});
    std::vector<Instance> expected = generate(7, 0, 4);  // 10 = 4 + 3 + 3
    for (const Instance& i : generate(7 + (1ULL << 40), 0, 3)) expected.push_back(i);
    for (const Instance& i : generate(7 + (2ULL << 40), 0, 3)) expected.push_back(i);
    EXPECT_EQ(matrices(three), matrices(expected));
    std::set<int> sizes;
    for (const Instance& i : three) sizes.insert(i.numTasks());
    EXPECT_EQ(sizes.size(), 3u);
    std::vector<Instance> shared = validationInstances(generate, 7, 10, 3, validationShare(10, 0, 2));
    for (const Instance& i : validationInstances(generate, 7, 10, 3, validationShare(10, 1, 2))) shared.push_back(i);
    EXPECT_EQ(matrices(shared), matrices(three));
    EXPECT_THROW(validationInstances(generate, 7, 10, 0, {0, 10}), InputError);
    EXPECT_THROW(validationInstances(generate, 7, 10, 11, {0, 10}), InputError);

    // Training validates on a set of several sizes.
    const auto dir = test::freshTempDir("train-mixed-validation");
    TrainOptions o;
    o.config = tinyConfig();
    o.generate = generate;
    o.validation = three;
    o.batchSize = 8;
    o.maxSteps = 2;
    o.evalEvery = 1;
    o.checkpoint = dir / "t.ckpt";
    const TrainSummary s = trainPolicy(o);
    EXPECT_EQ(s.steps, 2);
    EXPECT_TRUE(std::isfinite(s.validationCost));
    EXPECT_GT(s.validationCost, 0);
}

TEST(Policy, DetoursAreZeroOnEuclideanMatricesAndAPathDetourFlipsAGreedyChoice) {
    torch::manual_seed(21);
    AttentionModel model(tinyConfig());
    model->eval();
    torch::NoGradGuard noGrad;
    const Instance open = Instance::fromCoordinates(
        "open", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}, {0.3, 0.8, 0}}, {3, 3, 3, 3, 3}, 30);
    const PolicyBatch openBatch = makeBatch({&open});
    EXPECT_LT(openBatch.detour.abs().max().item<float>(), 1e-6f);
    const int first = static_cast<int>(rollout(model, model->encode(openBatch), openBatch, {}).actions[0][0].item<int64_t>());
    ASSERT_GE(first, 1);

    // Same geometry, but the straight move between storage and that task is blocked: its path
    // cost is three scene extents longer. The bounded (tanh-clipped) logits cannot outweigh it.
    auto rows = open.matrixRows();
    rows[0][first] = rows[first][0] = rows[0][first] + 3.0;
    const Instance blocked = Instance::fromMatrix("blocked", rows, {3, 3, 3, 3, 3}, 30, open.coordinates());
    const PolicyBatch blockedBatch = makeBatch({&blocked});
    EXPECT_NEAR(blockedBatch.detour[0][0][first].item<float>(), 3.0f, 1e-5f);
    EXPECT_NEAR(blockedBatch.detour[0][first][0].item<float>(), 3.0f, 1e-5f);
    const int detoured =
        static_cast<int>(rollout(model, model->encode(blockedBatch), blockedBatch, {}).actions[0][0].item<int64_t>());
    EXPECT_NE(detoured, first);

    // A coordinate-only model (both biases off) cannot tell the two instances apart: the flip
    // above comes from the matrix inputs.
    PolicyConfig plain = tinyConfig();
    plain.detourBias = false;
    plain.matrixBias = false;
    torch::manual_seed(21);
    AttentionModel coordinatesOnly(plain);
    coordinatesOnly->eval();
    const auto a = rollout(coordinatesOnly, coordinatesOnly->encode(openBatch), openBatch, {}).actions[0][0];
    const auto b = rollout(coordinatesOnly, coordinatesOnly->encode(blockedBatch), blockedBatch, {}).actions[0][0];
    EXPECT_EQ(a.item<int64_t>(), b.item<int64_t>()) << "a coordinate-only model cannot see the matrix";
}

TEST(Policy, FineTuningStartsADetourModelFromAnOlderArchitectureWithIdenticalOpenOutputs) {
    const auto dir = test::freshTempDir("finetune");
    PolicyConfig old = tinyConfig();
    old.detourBias = false;
    torch::manual_seed(3);
    AttentionModel oldModel(old);
    oldModel->eval();
    saveModel(oldModel, dir / "old.pt");
    AttentionModel widened = loadModelForFineTuning(dir / "old.pt", tinyConfig());
    widened->eval();
    EXPECT_TRUE(widened->config().detourBias);
    // On Euclidean matrices every detour is zero, so the widened model decodes exactly as the old one.
    const auto instances = randomBatch(8, 6, 7, 12, 6);
    const PolicyBatch batch = makeBatch(ptrs(instances));
    torch::NoGradGuard noGrad;
    const Rollout a = rollout(oldModel, oldModel->encode(batch), batch, {});
    const Rollout b = rollout(widened, widened->encode(batch), batch, {});
    EXPECT_TRUE(torch::allclose(a.cost, b.cost));
    ASSERT_NO_FATAL_FAILURE(expectSameActions(a, b));
    // Other differences are still refused.
    PolicyConfig wider = tinyConfig();
    wider.feedForwardDim = 64;
    EXPECT_THROW(loadModelForFineTuning(dir / "old.pt", wider), InputError);
    // An old file loads as what it is: detour bias off.
    EXPECT_FALSE(loadModel(dir / "old.pt")->config().detourBias);
}

TEST(Policy, BatchedDecodingGivesTheToursOfOneAtATime) {
    const auto dir = test::freshTempDir("policybatch");
    torch::manual_seed(5);
    AttentionModel model(tinyConfig());
    saveModel(model, dir / "m.pt");
    // Two sizes mixed, so the batch splits into groups; one instance with a task owed nothing.
    std::vector<Instance> instances = randomBatch(21, 5, 9, 12, 8);
    for (const Instance& i : randomBatch(22, 4, 6, 10, 8)) instances.push_back(i);
    std::vector<int> demands = instances[2].demands();
    demands.erase(demands.begin());
    demands[3] = 0;
    instances[2] = Instance::fromMatrix("zero", instances[2].matrixRows(), demands, instances[2].capacity(), instances[2].coordinates());
    torch::manual_seed(6);
    AttentionModel other(tinyConfig());
    saveModel(other, dir / "other.pt");
    for (int variant = 0; variant < 5; ++variant) {
        DecodeOptions d;
        d.augmentations = 8;
        d.multiStart = variant == 1;
        d.samples = variant == 2 ? 6 : 0;
        d.regionsFromTasks = variant == 3 ? 4 : 0;  // 9-12 tasks: a region per magazine
        std::vector<std::filesystem::path> regionModels;
        if (variant == 4) {
            // Frames below 11 tasks both ways, the others in regions only; two regions models.
            d.regionsFromTasks = 11;
            d.regionsBelowToo = true;
            regionModels = {dir / "m.pt", dir / "other.pt"};
        }
        const PolicySolver solver("p", dir / "m.pt", d, regionModels);
        // The decode's jobs shared out over threads (and large ones split): the same tours.
        d.threads = 3;
        const PolicySolver threaded("p", dir / "m.pt", d, regionModels);
        SolveOptions o;
        o.seed = 3;
        const auto batched = solver.solveBatch(ptrs(instances), o);
        const auto onThreads = threaded.solveBatch(ptrs(instances), o);
        ASSERT_EQ(batched.size(), instances.size());
        ASSERT_EQ(onThreads.size(), instances.size());
        for (size_t i = 0; i < instances.size(); ++i) {
            const SolveResult alone = solver.solve(instances[i], o);
            EXPECT_EQ(batched[i].solution, alone.solution) << "variant " << variant << " instance " << i;
            EXPECT_DOUBLE_EQ(batched[i].cost, alone.cost);
            EXPECT_EQ(onThreads[i].solution, alone.solution) << "variant " << variant << " instance " << i << " on threads";
            EXPECT_EQ(threaded.solve(instances[i], o).solution, alone.solution) << "variant " << variant << " instance " << i;
            EXPECT_TRUE(validateSolution(instances[i], batched[i].solution).valid());
        }
    }
}

TEST(Policy, CandidatesRestrictTheChoiceToTheNearestOwedTasks) {
    torch::manual_seed(8);
    PolicyConfig c = tinyConfig();
    AttentionModel model(c);
    model->eval();
    torch::NoGradGuard noGrad;
    const auto instances = randomBatch(31, 6, 15, 30, 6);
    const PolicyBatch batch = makeBatch(ptrs(instances));
    for (int k : {1, 3}) {
        RolloutOptions o;
        o.candidates = k;
        const Rollout r = rollout(model, model->encode(batch), batch, o);
        // Replay: every task chosen was among the k nearest tasks still owed nails.
        SdvrpState state(batch);
        for (size_t s = 0; s < r.actions.size(); ++s) {
            const torch::Tensor owed = state.remaining() > 0;
            for (int b = 0; b < batch.size(); ++b) {
                const int64_t at = state.current()[b].item<int64_t>(), next = r.actions[s][b].item<int64_t>();
                if (next == 0) continue;
                const double chosen = batch.dist[b][at][next].item<double>();
                int nearer = 0;
                for (int j = 1; j < batch.nodes(); ++j)
                    nearer += owed[b][j].item<bool>() && batch.dist[b][at][j].item<double>() < chosen - 1e-7;
                EXPECT_LT(nearer, k) << "step " << s << " row " << b;
            }
            state.step(r.actions[s]);
        }
        for (int b = 0; b < batch.size(); ++b) EXPECT_TRUE(validateSolution(instances[static_cast<size_t>(b)], decodeSolution(r, b)).valid());
    }
}

TEST(Policy, LargeInstancesAndMagazinesSmallerThanOneTaskDecodeValidly) {
    torch::manual_seed(9);
    const auto dir = test::freshTempDir("policylarge");
    AttentionModel model(tinyConfig());
    saveModel(model, dir / "m.pt");
    Rng rng(77);
    const Instance big = test::randomInstance(rng, 200, 40, 15);
    const Instance tight = test::randomInstance(rng, 30, 4, 11);  // demands up to 11 > Q = 4: forced splits
    for (const Instance* inst : {&big, &tight}) {
        DecodeOptions d;
        d.augmentations = 2;
        const SolveResult r = PolicySolver("p", dir / "m.pt", d).solve(*inst, {});
        const ValidationReport report = validateSolution(*inst, r.solution);
        EXPECT_TRUE(report.valid()) << report.summary();
        EXPECT_NEAR(r.cost, solutionCost(*inst, r.solution), 1e-9);
    }
}

namespace {
// Fresh tiny models drawn after torch::manual_seed(seed), saved in a fresh folder as `files`.
std::filesystem::path savedTinyModels(std::uint64_t seed, const std::string& folder, const std::vector<std::string>& files) {
    torch::manual_seed(seed);
    const auto dir = test::freshTempDir(folder);
    for (const std::string& file : files) {
        AttentionModel model(tinyConfig());
        saveModel(model, dir / file);
    }
    return dir;
}

// Frames of 45 tasks and more decoded in regions alone, padded (as the shipped decoders do).
DecodeOptions paddedRegionsFrom45() {
    DecodeOptions d;
    d.regionsFromTasks = 45;
    d.padRegions = true;
    return d;
}
// The same, frames below 45 tasks decoded both whole and in regions.
DecodeOptions bothWaysBelow45() {
    DecodeOptions d = paddedRegionsFrom45();
    d.regionsBelowToo = true;
    return d;
}
// The tours of `frame` cut as region decoding cuts it (one magazine a region; along `order`, by
// default regionOrder's), each region decoded by each of `solvers` as an instance of its own and
// the shortest tours kept (the first solver's on a tie), in region order: what region decoding by
// those models must return.
Solution regionByRegion(const Instance& frame, const std::vector<const PolicySolver*>& solvers, const std::vector<int>& order = {},
                        int regions = 0) {
    Solution tours;
    const int count = regions > 0 ? regions : frame.minimumTours();
    const auto cut = order.empty() ? cutRegions(frame, count) : cutRegions(frame, count, order);
    for (size_t k = 0; k < cut.size(); ++k) {
        const Instance region = regionInstance(frame, cut[k], static_cast<int>(k));
        SolveResult shortest = solvers.front()->solve(region, {});
        for (size_t s = 1; s < solvers.size(); ++s)
            if (SolveResult r = solvers[s]->solve(region, {}); r.cost < shortest.cost - 1e-9) shortest = std::move(r);
        for (const Tour& t : liftRegionSolution(cut[k], shortest.solution).tours) tours.tours.push_back(t);
    }
    return tours;
}
Solution regionByRegion(const Instance& frame, const PolicySolver& solver, const std::vector<int>& order = {}, int regions = 0) {
    return regionByRegion(frame, std::vector<const PolicySolver*>{&solver}, order, regions);
}
}  // namespace

TEST(PolicySolver, RegionDecodingIsEachRegionDecodedAloneByTheRegionModelAndLeavesSmallFramesWholeOrTriesBoth) {
    const auto dir = savedTinyModels(12, "policyregions", {"m.pt", "r.pt"});
    Rng rng(78);
    const Instance big = test::randomInstance(rng, 150, 40, 15);
    DecodeOptions whole, regions;
    whole.augmentations = regions.augmentations = 2;
    regions.regionsFromTasks = 45;
    // Regions are decoded by the region model, whole frames by the other.
    const PolicySolver wholeSolver("p", dir / "m.pt", whole), regionSolver("p", dir / "m.pt", regions, {dir / "r.pt"}),
        regionModelSolver("p", dir / "r.pt", whole);
    const SolveResult r = regionSolver.solve(big, {});
    const ValidationReport report = validateSolution(big, r.solution);
    EXPECT_TRUE(report.valid()) << report.summary();
    EXPECT_NEAR(r.cost, solutionCost(big, r.solution), 1e-9);
    // The tours are those of every region decoded as an instance of its own, in region order.
    const auto cut = cutRegions(big, big.minimumTours());
    ASSERT_EQ(static_cast<int>(cut.size()), big.minimumTours());  // one magazine each
    ASSERT_GT(cut.size(), 2u);
    EXPECT_EQ(r.stats.solver, "p (" + std::to_string(cut.size()) + " regions)");
    const Solution expected = regionByRegion(big, regionModelSolver);
    EXPECT_EQ(r.solution, expected);
    EXPECT_FALSE(r.solution == PolicySolver("p", dir / "m.pt", regions).solve(big, {}).solution);  // the two models differ
    // A large frame of one magazine is one region, still decoded by the region model.
    const Instance oneMagazine = test::randomInstance(rng, 50, 1000, 15);
    ASSERT_EQ(oneMagazine.minimumTours(), 1);
    const SolveResult single = regionSolver.solve(oneMagazine, {});
    EXPECT_EQ(single.stats.solver, "p (1 region)");
    EXPECT_EQ(single.solution, regionModelSolver.solve(oneMagazine, {}).solution);
    // Under 45 tasks the frame is decoded whole.
    const Instance small = test::randomInstance(rng, 40, 40, 15);
    EXPECT_EQ(regionSolver.solve(small, {}).solution, wholeSolver.solve(small, {}).solution);
    // With regionsBelowToo a small frame is decoded both ways, the shorter plan kept; a large one
    // still in regions only.
    DecodeOptions bothWays = regions;
    bothWays.regionsBelowToo = true;
    const PolicySolver bothSolver("p", dir / "m.pt", bothWays, {dir / "r.pt"});
    EXPECT_EQ(bothSolver.solve(big, {}).solution, expected);
    int cutWon = 0;  // both branches are taken on these frames (seeded)
    for (int k = 0; k < 6; ++k) {
        const Instance frame = test::randomInstance(rng, 20 + 4 * k, 40, 15);
        const SolveResult w = wholeSolver.solve(frame, {});
        const Solution inRegions = regionByRegion(frame, regionModelSolver);
        const double cutCost = solutionCost(frame, inRegions);
        const SolveResult b = bothSolver.solve(frame, {});
        EXPECT_NEAR(b.cost, std::min(w.cost, cutCost), 1e-9);
        const bool cutShorter = cutCost < w.cost - 1e-9;
        EXPECT_EQ(b.solution, cutShorter ? inRegions : w.solution);
        EXPECT_EQ(b.stats.solver.find("region") != std::string::npos, cutShorter) << b.stats.solver;
        cutWon += cutShorter;
    }
    EXPECT_GT(cutWon, 0);
    EXPECT_LT(cutWon, 6);
    // A continued plan: its first region (the start's magazine) begins at the start; an empty
    // magazine goes straight to the storage first.
    for (const int magazine : {7, 0}) {
        SCOPED_TRACE("magazine " + std::to_string(magazine));
        const Instance continued = test::withStartAt(big, big.coordinates()[3], magazine);
        const SolveResult fromStart = regionSolver.solve(continued, {});
        const ValidationReport continuedReport = validateSolution(continued, fromStart.solution);
        EXPECT_TRUE(continuedReport.valid()) << continuedReport.summary();
        EXPECT_NEAR(fromStart.cost, solutionCost(continued, fromStart.solution), 1e-9);
        const auto continuedCut = cutRegions(continued, continued.minimumTours());
        EXPECT_EQ(fromStart.stats.solver, "p (" + std::to_string(continuedCut.size()) + " regions)");
        const Solution first = regionModelSolver.solve(regionInstance(continued, continuedCut[0], 0), {}).solution;
        ASSERT_FALSE(fromStart.solution.tours.empty());
        if (magazine > 0) EXPECT_EQ(fromStart.solution.tours.front(), liftRegionSolution(continuedCut[0], first).tours.front());
        else EXPECT_TRUE(fromStart.solution.tours.front().visits.empty());
    }
}

TEST(PolicySolver, WithTwoRegionModelsEachRegionKeepsTheShorterOfTheirTours) {
    const auto dir = savedTinyModels(14, "policytworegionmodels", {"m.pt", "a.pt", "b.pt"});
    Rng rng(80);
    DecodeOptions regions, whole;
    regions.regionsFromTasks = 45;
    const PolicySolver both("p", dir / "m.pt", regions, {dir / "a.pt", dir / "b.pt"});
    const PolicySolver firstAlone("p", dir / "a.pt", whole), secondAlone("p", dir / "b.pt", whole);
    int secondWon = 0, firstWon = 0;
    for (int k = 0; k < 3; ++k) {
        const Instance frame = test::randomInstance(rng, 120 + 20 * k, 40, 15);
        const SolveResult r = both.solve(frame, {});
        const ValidationReport report = validateSolution(frame, r.solution);
        EXPECT_TRUE(report.valid()) << report.summary();
        // Region by region: the tours of the model whose decode of that region is shorter (the first on a tie).
        Solution expected;
        const auto cut = cutRegions(frame, frame.minimumTours());
        for (size_t j = 0; j < cut.size(); ++j) {
            const Instance region = regionInstance(frame, cut[j], static_cast<int>(j));
            const SolveResult a = firstAlone.solve(region, {}), b = secondAlone.solve(region, {});
            const bool secondShorter = b.cost < a.cost - 1e-9;
            secondWon += secondShorter;
            firstWon += a.cost < b.cost - 1e-9;
            for (const Tour& t : liftRegionSolution(cut[j], secondShorter ? b.solution : a.solution).tours) expected.tours.push_back(t);
        }
        EXPECT_EQ(r.solution, expected);
        EXPECT_NEAR(r.cost, solutionCost(frame, expected), 1e-9);
        EXPECT_LE(r.cost, solutionCost(frame, regionByRegion(frame, firstAlone)) + 1e-9);
        EXPECT_LE(r.cost, solutionCost(frame, regionByRegion(frame, secondAlone)) + 1e-9);
    }
    // Both models win some regions (seeded), so the choice is exercised both ways.
    EXPECT_GT(secondWon, 0);
    EXPECT_GT(firstWon, 0);
    // A frame decoded both whole and in regions: its regions too keep the shorter of the two.
    DecodeOptions bothWays = regions;
    bothWays.regionsBelowToo = true;
    const PolicySolver bothWaysTwo("p", dir / "m.pt", bothWays, {dir / "a.pt", dir / "b.pt"}),
        bothWaysFirst("p", dir / "m.pt", bothWays, {dir / "a.pt"}), bothWaysSecond("p", dir / "m.pt", bothWays, {dir / "b.pt"});
    int shorterThanEither = 0;
    for (int k = 0; k < 6; ++k) {
        const Instance small = test::randomInstance(rng, 24 + 4 * k, 30, 15);
        const double two = bothWaysTwo.solve(small, {}).cost, first = bothWaysFirst.solve(small, {}).cost,
                     second = bothWaysSecond.solve(small, {}).cost;
        EXPECT_LE(two, std::min(first, second) + 1e-9);
        shorterThanEither += two < std::min(first, second) - 1e-9;
    }
    EXPECT_GT(shorterThanEither, 0);  // regions of one frame won by different models
    // regionModelsBelow = 1: the regions of frames below regionsFromTasks by the first model alone,
    // those of larger frames by both; in one batch as one at a time.
    DecodeOptions firstBelow = bothWays;
    firstBelow.regionModelsBelow = 1;
    const PolicySolver limited("p", dir / "m.pt", firstBelow, {dir / "a.pt", dir / "b.pt"});
    Rng again(81);
    std::vector<Instance> mixed;
    for (int k = 0; k < 6; ++k) mixed.push_back(test::randomInstance(again, 24 + 4 * k, 30, 15));
    mixed.push_back(test::randomInstance(again, 120, 40, 15));
    std::vector<const Instance*> pointers;
    for (const Instance& i : mixed) pointers.push_back(&i);
    const std::vector<SolveResult> batch = limited.solveBatch(pointers, {});
    int differFromTwo = 0;
    for (size_t k = 0; k < mixed.size(); ++k) {
        const bool small = k + 1 < mixed.size();
        const SolveResult alone = limited.solve(mixed[k], {});
        EXPECT_EQ(batch[k].solution, alone.solution) << k;
        const SolveResult reference = (small ? bothWaysFirst : bothWaysTwo).solve(mixed[k], {});
        EXPECT_EQ(alone.solution, reference.solution) << k;
        differFromTwo += small && !(alone.solution == bothWaysTwo.solve(mixed[k], {}).solution);
    }
    EXPECT_GT(differFromTwo, 0);  // the limit changed some small frame's plan
}

TEST(PolicySolver, SeveralCutsGiveTheShortestOfEachCutDecodedRegionByRegion) {
    const auto dir = savedTinyModels(16, "policycuts", {"m.pt", "r.pt", "r2.pt"});
    const DecodeOptions oneCut = paddedRegionsFrom45();
    DecodeOptions threeCuts = oneCut;
    threeCuts.cuts = 3;
    const PolicySolver single("p", dir / "m.pt", oneCut, {dir / "r.pt"}), several("p", dir / "m.pt", threeCuts, {dir / "r.pt"}),
        regionAlone("p", dir / "r.pt", DecodeOptions{});
    Rng rng(83);
    std::vector<Instance> frames;
    for (int k = 0; k < 4; ++k) frames.push_back(test::randomInstance(rng, 100 + 10 * k, 40, 15));
    std::vector<const Instance*> pointers;
    for (const Instance& frame : frames) pointers.push_back(&frame);
    const std::vector<SolveResult> batch = several.solveBatch(pointers, {});
    int shorter = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
        SCOPED_TRACE(k);
        const std::vector<std::vector<int>> orders = regionOrders(frames[k], 3);
        ASSERT_GE(orders.size(), 2u);
        double best = std::numeric_limits<double>::infinity();
        Solution expected;
        for (const std::vector<int>& order : orders) {
            Solution tours = regionByRegion(frames[k], regionAlone, order);
            const double cost = solutionCost(frames[k], tours);
            if (cost < best - 1e-9) best = cost, expected = std::move(tours);
        }
        const SolveResult alone = several.solve(frames[k], {});
        EXPECT_EQ(alone.solution, expected);
        EXPECT_EQ(batch[k].solution, alone.solution);
        EXPECT_TRUE(validateSolution(frames[k], alone.solution).valid());
        // The first cut is the one cut of a single-cut decode, so more cuts are never longer.
        const double oneCutCost = single.solve(frames[k], {}).cost;
        EXPECT_LE(alone.cost, oneCutCost + 1e-9);
        shorter += alone.cost < oneCutCost - 1e-9;
    }
    EXPECT_GT(shorter, 0);  // some frame's shortest plan came from a further cut
    // A continued plan is cut every way from its start: valid, never longer than one cut.
    const Instance continued = test::withStartAt(frames[0], frames[0].coordinates()[5], 7);
    const SolveResult fromStart = several.solve(continued, {});
    EXPECT_TRUE(validateSolution(continued, fromStart.solution).valid());
    EXPECT_LE(fromStart.cost, single.solve(continued, {}).cost + 1e-9);
    // Frames below regionsFromTasks, decoded both ways, keep one cut.
    DecodeOptions bothWays = oneCut, bothWaysCuts = threeCuts;
    bothWays.regionsBelowToo = bothWaysCuts.regionsBelowToo = true;
    const PolicySolver smallOneCut("p", dir / "m.pt", bothWays, {dir / "r.pt"}), smallCuts("p", dir / "m.pt", bothWaysCuts, {dir / "r.pt"});
    for (int k = 0; k < 3; ++k) {
        const Instance small = test::randomInstance(rng, 30 + 4 * k, 30, 15);
        ASSERT_GE(regionOrders(small, 3).size(), 2u);
        EXPECT_EQ(smallCuts.solve(small, {}).solution, smallOneCut.solve(small, {}).solution) << k;
    }
    // Fewer region models for small frames (regionModelsBelow) leave a large frame's every cut to
    // all of them, whatever else is in the batch.
    DecodeOptions fewerBelow = bothWaysCuts, allBelow = bothWaysCuts;
    fewerBelow.regionModelsBelow = 1;
    const PolicySolver fewer("p", dir / "m.pt", fewerBelow, {dir / "r.pt", dir / "r2.pt"}),
        all("p", dir / "m.pt", allBelow, {dir / "r.pt", dir / "r2.pt"});
    const Instance small = test::randomInstance(rng, 30, 30, 15);
    const std::vector<SolveResult> mixed = fewer.solveBatch({&small, &frames[1], &small, &frames[2]}, {});
    for (const size_t k : {size_t{1}, size_t{2}}) {
        const SolveResult byAll = all.solve(frames[k], {});
        EXPECT_EQ(fewer.solve(frames[k], {}).solution, byAll.solution) << k;
        EXPECT_EQ(mixed[k == 1 ? 1 : 3].solution, byAll.solution) << k;
    }
    EXPECT_EQ(mixed[0].solution, fewer.solve(small, {}).solution);
    // The second cut by the first model only (furtherCutModels): the shorter of the first cut by
    // both models and the second by the first alone (the first on a tie).
    DecodeOptions twoCuts = oneCut, twoCutsFewer = oneCut;
    twoCuts.cuts = twoCutsFewer.cuts = 2;
    twoCutsFewer.furtherCutModels = 1;
    const PolicySolver firstCutByBoth("p", dir / "m.pt", oneCut, {dir / "r.pt", dir / "r2.pt"}),
        secondByFirst("p", dir / "m.pt", twoCutsFewer, {dir / "r.pt", dir / "r2.pt"}),
        secondByBoth("p", dir / "m.pt", twoCuts, {dir / "r.pt", dir / "r2.pt"});
    const PolicySolver secondModelAlone("p", dir / "r2.pt", DecodeOptions{});
    bool differs = false;
    for (const Instance& frame : frames) {
        const std::vector<std::vector<int>> orders = regionOrders(frame, 2);
        const SolveResult first = firstCutByBoth.solve(frame, {});
        // The second cut region by region by the first model, and by the shorter of the two.
        const Solution byFirst = regionByRegion(frame, regionAlone, orders[1]);
        Solution byBoth;
        const auto cut = cutRegions(frame, frame.minimumTours(), orders[1]);
        for (size_t k = 0; k < cut.size(); ++k) {
            const Instance region = regionInstance(frame, cut[k], static_cast<int>(k));
            const SolveResult a = regionAlone.solve(region, {}), b = secondModelAlone.solve(region, {});
            for (const Tour& t : liftRegionSolution(cut[k], (b.cost < a.cost - 1e-9 ? b : a).solution).tours) byBoth.tours.push_back(t);
        }
        auto shorter = [&](const Solution& second) { return solutionCost(frame, second) < first.cost - 1e-9 ? second : first.solution; };
        EXPECT_EQ(secondByFirst.solve(frame, {}).solution, shorter(byFirst));
        EXPECT_EQ(secondByBoth.solve(frame, {}).solution, shorter(byBoth));
        differs = differs || !(byFirst == byBoth);
    }
    EXPECT_TRUE(differs) << "the second model never shortened a second cut's region: the test would not see it skipped";
}

namespace {
// A long frame of four rows served from one end, where petals along the rows beat blocks.
Instance longRowFrame(Rng& rng, int tasks) {
    std::vector<Point3> nodes{{0, 1, 0}};
    std::vector<int> demands;
    for (int k = 0; k < tasks; ++k) {
        nodes.push_back({rng.uniformReal(1, 15), 0.7 * static_cast<double>(k % 4), 0});
        demands.push_back(rng.uniformInt(2, 4));
    }
    return Instance::fromCoordinates("long-" + std::to_string(tasks), nodes, demands, 40);
}
}  // namespace

TEST(PolicySolver, StripCutsOfLargeFramesAreFurtherCutsTheShortestPlanKept) {
    const auto dir = savedTinyModels(21, "policystripcuts", {"m.pt", "r.pt"});
    const DecodeOptions oneCut = paddedRegionsFrom45();
    DecodeOptions strips = oneCut;
    strips.stripCutsFromTasks = 60;
    const PolicySolver single("p", dir / "m.pt", oneCut, {dir / "r.pt"}), withStrips("p", dir / "m.pt", strips, {dir / "r.pt"}),
        regionAlone("p", dir / "r.pt", DecodeOptions{});
    Rng rng(87);
    auto longFrame = [&](int tasks) { return longRowFrame(rng, tasks); };
    std::vector<Instance> frames;
    for (int k = 0; k < 4; ++k) frames.push_back(longFrame(60 + 10 * k));
    const Instance smaller = longFrame(55);
    std::vector<const Instance*> pointers{&smaller};
    for (const Instance& frame : frames) pointers.push_back(&frame);
    const std::vector<SolveResult> batch = withStrips.solveBatch(pointers, {});
    EXPECT_EQ(batch[0].solution, single.solve(smaller, {}).solution);  // below 60 tasks: no strips
    int fromStrips = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
        SCOPED_TRACE(k);
        // The shortest of the tour's cut and the four strip cuts, each region decoded alone.
        const SolveResult first = single.solve(frames[k], {});
        Solution best = first.solution;
        double bestCost = first.cost;
        for (const std::vector<int>& order : stripOrders(frames[k])) {
            const Solution tours = regionByRegion(frames[k], regionAlone, order);
            const double cost = solutionCost(frames[k], tours);
            if (cost < bestCost - 1e-9) best = tours, bestCost = cost;
        }
        const SolveResult result = withStrips.solve(frames[k], {});
        EXPECT_NEAR(result.cost, bestCost, 1e-9);
        EXPECT_EQ(result.solution, best);
        EXPECT_EQ(batch[k + 1].solution, result.solution);
        EXPECT_TRUE(validateSolution(frames[k], result.solution).valid());
        fromStrips += result.cost < first.cost - 1e-9;
    }
    EXPECT_GT(fromStrips, 0) << "no strip cut was the shorter: the test would not see them decoded";
}

TEST(PolicySolver, StripCutsAreDecodedByTheFirstStripCutModelsAlone) {
    const auto dir = savedTinyModels(22, "policystripmodels", {"m.pt", "a.pt", "b.pt"});
    const DecodeOptions oneCut = paddedRegionsFrom45();
    DecodeOptions firstModel = oneCut;
    firstModel.stripCutsFromTasks = 60;
    firstModel.stripCutModels = 1;
    DecodeOptions everyModel = firstModel;
    everyModel.stripCutModels = 0;
    const std::vector<std::filesystem::path> regionModels{dir / "a.pt", dir / "b.pt"};
    const PolicySolver noStrips("p", dir / "m.pt", oneCut, regionModels), byFirst("p", dir / "m.pt", firstModel, regionModels),
        byEvery("p", dir / "m.pt", everyModel, regionModels), aAlone("p", dir / "a.pt", DecodeOptions{}),
        bAlone("p", dir / "b.pt", DecodeOptions{});
    Rng rng(88);
    int modelsDiffer = 0;
    for (int tasks : {60, 75, 90}) {
        SCOPED_TRACE(tasks);
        const Instance frame = longRowFrame(rng, tasks);
        // The tour's cut by both models, then each strip cut, the earlier plan kept on a tie.
        const SolveResult first = noStrips.solve(frame, {});
        Solution expectFirst = first.solution, expectEvery = first.solution;
        double costFirst = first.cost, costEvery = first.cost;
        for (const std::vector<int>& order : stripOrders(frame)) {
            const Solution a = regionByRegion(frame, aAlone, order), both = regionByRegion(frame, {&aAlone, &bAlone}, order);
            if (const double c = solutionCost(frame, a); c < costFirst - 1e-9) expectFirst = a, costFirst = c;
            if (const double c = solutionCost(frame, both); c < costEvery - 1e-9) expectEvery = both, costEvery = c;
        }
        EXPECT_EQ(byFirst.solve(frame, {}).solution, expectFirst);
        EXPECT_EQ(byEvery.solve(frame, {}).solution, expectEvery);
        modelsDiffer += !(expectFirst == expectEvery);
    }
    EXPECT_GT(modelsDiffer, 0) << "the second model never changed a plan: the test would not see stripCutModels";
}

TEST(PolicySolver, RegionAugmentationsReadTheRegionsOfFramesFromTheirSizeOnUnderThatManySymmetries) {
    const auto dir = savedTinyModels(18, "policyregionsymmetries", {"m.pt", "r.pt"});
    const DecodeOptions plain = bothWaysBelow45();
    DecodeOptions mirrored = plain;
    mirrored.regionAugmentations = 2;
    DecodeOptions twoReadings;
    twoReadings.augmentations = 2;
    const PolicySolver asGiven("p", dir / "m.pt", plain, {dir / "r.pt"}), both("p", dir / "m.pt", mirrored, {dir / "r.pt"}),
        regionTwice("p", dir / "r.pt", twoReadings);
    Rng rng(85);
    const Instance small = test::randomInstance(rng, 30, 30, 15);
    std::vector<Instance> frames;
    for (int k = 0; k < 3; ++k) frames.push_back(test::randomInstance(rng, 90 + 10 * k, 40, 15));
    int shorter = 0;
    for (const Instance& frame : frames) {
        // Each region decoded alone under both readings, the shorter kept: never longer than as given.
        const SolveResult result = both.solve(frame, {});
        EXPECT_EQ(result.solution, regionByRegion(frame, regionTwice));
        EXPECT_TRUE(validateSolution(frame, result.solution).valid());
        const double given = asGiven.solve(frame, {}).cost;
        EXPECT_LE(result.cost, given + 1e-9);
        shorter += result.cost < given - 1e-9;
        // The same in a batch beside a small frame, which keeps its one reading.
        const std::vector<SolveResult> batch = both.solveBatch({&small, &frame}, {});
        EXPECT_EQ(batch[1].solution, result.solution);
        EXPECT_EQ(batch[0].solution, asGiven.solve(small, {}).solution);
    }
    EXPECT_GT(shorter, 0) << "the mirrored reading never shortened a region: the test would not see it";
}

namespace {
// The frame with costs that are not its coordinates' distances: 30 % longer between nodes of the
// same residue mod 3 (a detour the coordinates do not show).
Instance withDetours(const Instance& frame) {
    std::vector<std::vector<double>> matrix(frame.numNodes(), std::vector<double>(frame.numNodes()));
    for (int a = 0; a < frame.numNodes(); ++a)
        for (int b = 0; b < frame.numNodes(); ++b) matrix[a][b] = frame.cost(a, b) * (a != b && a % 3 == b % 3 ? 1.3 : 1.0);
    return frame.withCostMatrix(matrix, "test detours");
}
}  // namespace

TEST(PolicySolver, FramesDecodedWholeAreReadUnderWholeFrameAugmentationsFromTheirSizeOrTheirPathCosts) {
    const auto dir = savedTinyModels(19, "policywholeframesymmetries", {"m.pt", "r.pt"});
    const DecodeOptions plain = bothWaysBelow45();
    DecodeOptions more = plain;
    more.wholeFrameAugmentations = 8;
    more.wholeFrameAugmentationsFromTasks = 25;
    DecodeOptions everyWay = plain;
    everyWay.augmentations = 8;
    const PolicySolver given("p", dir / "m.pt", plain, {dir / "r.pt"}), read("p", dir / "m.pt", more, {dir / "r.pt"}),
        all("p", dir / "m.pt", everyWay, {dir / "r.pt"});
    Rng rng(86);
    int shorter = 0;
    for (int k = 0; k < 4; ++k) {
        const Instance euclidean = test::randomInstance(rng, 14 + 6 * k, 30, 15);  // 14, 20 | 26, 32 tasks
        const Instance detours = withDetours(euclidean);
        ASSERT_TRUE(euclidean.isEuclideanFromCoordinates());
        ASSERT_FALSE(detours.isEuclideanFromCoordinates());
        // Path costs, at any size: whole and regions under all 8, as a decoder of 8 readings everywhere.
        const SolveResult result = read.solve(detours, {});
        EXPECT_EQ(result.solution, all.solve(detours, {}).solution) << k;
        EXPECT_TRUE(validateSolution(detours, result.solution).valid());
        const double once = given.solve(detours, {}).cost;
        EXPECT_LE(result.cost, once + 1e-9);
        shorter += result.cost < once - 1e-9;
        // A Euclidean frame from 25 tasks on too; below, its one reading, alone and beside a
        // path-cost frame in a batch.
        const Solution expected = (euclidean.numTasks() >= 25 ? all : given).solve(euclidean, {}).solution;
        EXPECT_EQ(read.solve(euclidean, {}).solution, expected) << k;
        const std::vector<SolveResult> batch = read.solveBatch({&euclidean, &detours}, {});
        EXPECT_EQ(batch[0].solution, expected) << k;
        EXPECT_EQ(batch[1].solution, result.solution) << k;
    }
    EXPECT_GT(shorter, 0) << "eight readings never shortened a path-cost frame: the test would not see them";
    // A frame decoded in regions alone keeps its regions' reading.
    const Instance large = withDetours(test::randomInstance(rng, 60, 40, 15));
    EXPECT_EQ(read.solve(large, {}).solution, given.solve(large, {}).solution);
}

TEST(PolicySolver, PathCostFramesDecodedInRegionsAloneAreReadFully) {
    const auto dir = savedTinyModels(23, "policypathcostfully", {"m.pt", "a.pt", "b.pt"});
    // policy's shape: two cuts, the second by the first model, regions read twice, no strip cuts.
    DecodeOptions plain = paddedRegionsFrom45();
    plain.cuts = 2;
    plain.furtherCutModels = 1;
    plain.regionAugmentations = 2;
    plain.wholeFrameAugmentations = 4;
    DecodeOptions fully = plain;
    fully.pathCostFramesReadFully = true;
    // What reading fully means, spelled out: four readings, strip cuts, every model on every cut.
    DecodeOptions spelledOut = plain;
    spelledOut.regionAugmentations = 4;
    spelledOut.stripCutsFromTasks = 45;
    spelledOut.furtherCutModels = 0;
    const std::vector<std::filesystem::path> regionModels{dir / "a.pt", dir / "b.pt"};
    const PolicySolver given("p", dir / "m.pt", plain, regionModels), read("p", dir / "m.pt", fully, regionModels),
        every("p", dir / "m.pt", spelledOut, regionModels);
    Rng rng(89);
    int shorter = 0;
    for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE(k);
        const Instance euclidean = test::randomInstance(rng, 50 + 8 * k, 40, 15);
        const Instance detours = withDetours(euclidean);
        const SolveResult result = read.solve(detours, {});
        EXPECT_EQ(result.solution, every.solve(detours, {}).solution);
        EXPECT_TRUE(validateSolution(detours, result.solution).valid());
        const double once = given.solve(detours, {}).cost;
        EXPECT_LE(result.cost, once + 1e-9);
        shorter += result.cost < once - 1e-9;
        // A Euclidean frame keeps its reading, alone and beside a path-cost frame in a batch.
        const Solution expected = given.solve(euclidean, {}).solution;
        EXPECT_EQ(read.solve(euclidean, {}).solution, expected);
        const std::vector<SolveResult> batch = read.solveBatch({&euclidean, &detours}, {});
        EXPECT_EQ(batch[0].solution, expected);
        EXPECT_EQ(batch[1].solution, result.solution);
    }
    EXPECT_GT(shorter, 0) << "reading fully never shortened a path-cost frame: the test would not see it";
    // Frames below regionsFromTasks (decoded both ways) keep theirs.
    const Instance small = withDetours(test::randomInstance(rng, 30, 40, 15));
    EXPECT_EQ(read.solve(small, {}).solution, given.solve(small, {}).solution);
}

TEST(PolicySolver, MultistartInRegionsOfAFrameOfSeveralStartsFromRegionMaxStartsTasksOfEach) {
    torch::manual_seed(13);
    const auto dir = test::freshTempDir("policyregionstarts");
    AttentionModel model(tinyConfig());
    saveModel(model, dir / "m.pt");
    Rng rng(79);
    const Instance big = test::randomInstance(rng, 150, 40, 15);
    DecodeOptions inRegions, perRegion;
    inRegions.multiStart = perRegion.multiStart = true;
    inRegions.augmentations = perRegion.augmentations = 2;
    inRegions.regionsFromTasks = 45;
    inRegions.maxStarts = 24;
    inRegions.regionMaxStarts = perRegion.maxStarts = 3;
    const PolicySolver regionSolver("p", dir / "m.pt", inRegions), wholeSolver("p", dir / "m.pt", perRegion);
    const auto cut = cutRegions(big, big.minimumTours());
    ASSERT_GT(cut.size(), 2u);
    EXPECT_EQ(regionSolver.solve(big, {}).solution, regionByRegion(big, wholeSolver));
    // Frames decoded whole, and a frame of one region, keep maxStarts.
    DecodeOptions whole = inRegions;
    whole.regionsFromTasks = 0;
    const PolicySolver wholeFrames("p", dir / "m.pt", whole);
    const Instance small = test::randomInstance(rng, 30, 40, 15);
    EXPECT_EQ(regionSolver.solve(small, {}).solution, wholeFrames.solve(small, {}).solution);
    const Instance oneMagazine = test::randomInstance(rng, 50, 1000, 15);
    const auto single = cutRegions(oneMagazine, 1);
    ASSERT_EQ(single.size(), 1u);
    EXPECT_EQ(regionSolver.solve(oneMagazine, {}).solution,
              liftRegionSolution(single[0], wholeFrames.solve(regionInstance(oneMagazine, single[0], 0), {}).solution));
}

TEST(SdvrpState, ARowFromAStartStateBeginsThereWithItsMagazine) {
    // Depot + 2 tasks (demands 4, 7, Q = 5) continued from a start with 2 nails left, batched with
    // a plain instance of as many nodes (3 tasks).
    const Instance plain = Instance::fromCoordinates("p", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {4, 7, 3}, 5);
    const Instance inst = Instance::fromCoordinates("h", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {4, 7}, 5)
                              .withStart(StartState{2, {1.5, 0.5, 1.2}, Point3{1.5, 0, 0}});
    const PolicyBatch batch = makeBatch({&plain, &inst});  // the start is one more node
    ASSERT_EQ(batch.nodes(), 4);
    SdvrpState s(batch);
    EXPECT_EQ(s.current()[0].item<int64_t>(), 0);
    EXPECT_EQ(s.current()[1].item<int64_t>(), 3);  // the start node, owed nothing
    EXPECT_FLOAT_EQ(s.magazine()[0].item<float>(), 5.0f);
    EXPECT_FLOAT_EQ(s.magazine()[1].item<float>(), 2.0f);
    EXPECT_TRUE(s.infeasible()[1][3].item<bool>());   // never back to the start
    EXPECT_FALSE(s.infeasible()[1][0].item<bool>());  // the storage: refilling first is allowed
    EXPECT_NEAR(batch.dist[1][3][2].item<float>() * batch.scale[1].item<float>(), 1.2f, 1e-5);
    s.step(torch::tensor({1, 2}, torch::kLong));
    EXPECT_FLOAT_EQ(s.lastDelivered()[1].item<float>(), 2.0f);  // min(7, the 2 left)
    EXPECT_FLOAT_EQ(s.magazine()[1].item<float>(), 0.0f);
    EXPECT_NEAR(s.cost()[1].item<float>() * batch.scale[1].item<float>(), 1.2f, 1e-5);
}

TEST(PolicySolver, EveryDecodeContinuesFromAStartState) {
    torch::manual_seed(12);
    const auto dir = test::freshTempDir("policystart");
    AttentionModel model(tinyConfig());
    saveModel(model, dir / "m.pt");
    Rng rng(13);
    std::vector<Instance> instances;
    for (int i = 0; i < 12; ++i) instances.push_back(test::withRandomStart(rng, test::randomInstance(rng, 8, 12, 9)));
    instances.push_back(instances[0].withStart(StartState{0, instances[0].start().costToNodeMetres, instances[0].start().position}));
    int refillFirst = 0;
    for (int variant = 0; variant < 3; ++variant) {
        DecodeOptions d;
        d.augmentations = 8;
        d.multiStart = variant == 1;
        d.samples = variant == 2 ? 4 : 0;
        const PolicySolver solver("p", dir / "m.pt", d);
        const auto batched = solver.solveBatch(ptrs(instances), {});
        for (size_t i = 0; i < instances.size(); ++i) {
            const ValidationReport report = validateSolution(instances[i], batched[i].solution);
            EXPECT_TRUE(report.valid()) << "variant " << variant << " instance " << i << ": " << report.summary();
            EXPECT_NEAR(batched[i].cost, solutionCost(instances[i], batched[i].solution), 1e-9);
            EXPECT_EQ(batched[i].solution, solver.solve(instances[i], {}).solution);  // alone as in the batch
            refillFirst += batched[i].solution.tours.front().visits.empty();
        }
        // An empty magazine: the first tour goes home before anything else.
        EXPECT_TRUE(batched.back().solution.tours.front().visits.empty());
    }
    EXPECT_GT(refillFirst, 2);
}

namespace {
// The reference decode (rollout: SdvrpState and the training step nextLogProbabilities, unchanged
// by the fast decoder) and the solvers' inferenceRollout agree bit for bit: every action and
// delivery, the costs and the summed log-probabilities.
void expectSameRollout(AttentionModel& model, const PolicyBatch& batch, const RolloutOptions& o, const std::string& what,
                       const RolloutOptions* second = nullptr) {
    torch::NoGradGuard noGrad;
    const EncodedBatch encoded = model->encode(batch);
    const Rollout reference = rollout(model, encoded, batch, o);
    Rollout fast;
    {
        c10::InferenceMode inference;
        fast = inferenceRollout(model, encoded, batch, second ? *second : o);
    }
    ASSERT_EQ(reference.actions.size(), fast.actions.size()) << what;
    for (size_t s = 0; s < reference.actions.size(); ++s) {
        ASSERT_TRUE(torch::equal(reference.actions[s], fast.actions[s])) << what << " step " << s;
        ASSERT_TRUE(torch::equal(reference.delivered[s], fast.delivered[s])) << what << " step " << s;
    }
    EXPECT_TRUE(torch::equal(reference.cost, fast.cost)) << what;
    EXPECT_TRUE(torch::equal(reference.logProb, fast.logProb)) << what;
    for (int b = 0; b < batch.size(); ++b) EXPECT_EQ(decodeSolution(reference, b), decodeSolution(fast, b)) << what;
}

// The trained paper model when the checkout has it (realistic, sharp logits), else none.
std::optional<AttentionModel> shippedPaperModel() {
    const std::filesystem::path file = std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "models" / "paper-q100.pt";
    if (!std::filesystem::exists(file)) return std::nullopt;
    AttentionModel m = loadModel(file);
    m->eval();
    return m;
}
}  // namespace

TEST(Policy, FastGreedyDecodingGivesTheReferenceToursOnFixedInstances) {
    std::vector<std::pair<std::string, AttentionModel>> models;
    torch::manual_seed(21);
    models.emplace_back("tiny", AttentionModel(tinyConfig()));
    PolicyConfig plain = tinyConfig();
    plain.matrixBias = false;
    plain.detourBias = false;
    models.emplace_back("tiny-plain", AttentionModel(plain));
    if (auto paper = shippedPaperModel()) models.emplace_back("paper-q100", *paper);
    for (auto& [name, model] : models) model->eval();

    Rng rng(2024);
    const Instance hundred = test::randomInstance(rng, 100, 40, 15);
    const Instance twoHundred = test::randomInstance(rng, 200, 40, 15);  // as LargeInstances...
    const Instance tight = test::randomInstance(rng, 30, 4, 11);         // forced splits
    const auto small = randomBatch(41, 6, 18, 100, 20);                  // paper-sized, batched
    std::vector<Instance> started;
    for (int i = 0; i < 4; ++i) started.push_back(test::withRandomStart(rng, test::randomInstance(rng, 12, 12, 9)));
    for (auto& [name, model] : models) {
        for (const Instance* inst : {&hundred, &twoHundred, &tight})
            expectSameRollout(model, makeBatch({inst}), {}, name + " " + std::to_string(inst->numTasks()) + " tasks");
        expectSameRollout(model, makeAugmentedBatch(ptrs(small), 8), {}, name + " batch of 18-task instances x 8");
        expectSameRollout(model, makeBatch(ptrs(started)), {}, name + " from start states");
        for (int k : {1, 3}) {
            RolloutOptions o;
            o.candidates = k;
            expectSameRollout(model, makeBatch({&hundred}), o, name + " candidates " + std::to_string(k));
        }
        // Multistart: every row forced to its first task.
        const PolicyBatch one = makeBatch({&small[0]});
        const int starts = small[0].numTasks();
        RolloutOptions forced;
        forced.forcedFirst = torch::arange(1, starts + 1, torch::kLong);
        expectSameRollout(model, one.repeatEach(starts), forced, name + " multistart");
        // Sampling: the same draws from the same distributions.
        RolloutOptions sample;
        sample.choice = Choice::Sample;
        sample.topP = 0.95;
        RolloutRandomStreams a = RolloutRandomStreams::perBlock(7, 6, 4), b = RolloutRandomStreams::perBlock(7, 6, 4);
        sample.streams = &a;
        RolloutOptions sampleFast = sample;
        sampleFast.streams = &b;
        expectSameRollout(model, makeBatch(ptrs(small)).repeatEach(4), sample, name + " sampling", &sampleFast);
    }
}

TEST(Policy, CachedDecoderStepGivesTheReferenceLogProbabilitiesBitForBit) {
    // Step by step on the full distributions, not only on the chosen actions: the cached step
    // (startDecoding, updateNodes, nextLogProbabilities on a DecodingCache) against the
    // reference nextLogProbabilities on SdvrpState.
    torch::manual_seed(22);
    std::vector<AttentionModel> models{AttentionModel(tinyConfig())};
    if (auto paper = shippedPaperModel()) models.push_back(*paper);
    Rng rng(99);
    const Instance hundred = test::randomInstance(rng, 100, 40, 15);
    for (AttentionModel& model : models) {
        model->eval();
        torch::NoGradGuard noGrad;
        const PolicyBatch batch = makeBatch({&hundred});
        const EncodedBatch encoded = model->encode(batch);
        const int64_t N = batch.nodes();
        SdvrpState state(batch);
        DecodingCache cache = model->startDecoding(encoded, batch, state.remaining());
        for (int step = 0; !state.allDone(); ++step) {
            ASSERT_LT(step, 1000);
            const torch::Tensor reference = model->nextLogProbabilities(encoded, batch, state, 0);
            DecodingStep in;
            const torch::Tensor rows = torch::arange(batch.size());
            in.context = torch::cat({encoded.nodes.index({rows, state.current()}), (state.magazine() / batch.capacity).unsqueeze(1)}, 1);
            in.mask = state.infeasible().contiguous();
            in.distRows = batch.dist.index({rows, state.current()}).contiguous();
            in.detourRows = batch.detour.index({rows, state.current()}).contiguous();
            const torch::Tensor cached = model->nextLogProbabilities(cache, in);
            ASSERT_TRUE(torch::equal(reference, cached)) << "step " << step;
            const torch::Tensor action = reference.argmax(1);
            state.step(action);
            model->updateNodes(cache, rows * N + action,
                               state.remaining().gather(1, action.unsqueeze(1)).squeeze(1) / batch.capacity);
        }
    }
}

TEST(Policy, EncoderWithoutGradientsGivesTheEmbeddingsOfTheTrainingPath) {
    // Without gradients the encoder updates its temporaries in place; the values must not move.
    torch::manual_seed(23);
    std::vector<AttentionModel> models{AttentionModel(tinyConfig())};
    if (auto paper = shippedPaperModel()) models.push_back(*paper);
    Rng rng(5);
    const Instance hundred = test::randomInstance(rng, 100, 40, 15);
    const auto small = randomBatch(43, 16, 18, 100, 20);
    for (AttentionModel& model : models) {
        model->eval();
        for (const PolicyBatch& batch : {makeBatch({&hundred}), makeAugmentedBatch(ptrs(small), 8)}) {
            const EncodedBatch withGrad = model->encode(batch);
            EncodedBatch without;
            {
                c10::InferenceMode inference;
                without = model->encode(batch);
            }
            EXPECT_TRUE(torch::equal(withGrad.nodes, without.nodes));
            EXPECT_TRUE(torch::equal(withGrad.fixedContext, without.fixedContext));
            EXPECT_TRUE(torch::equal(withGrad.glimpseKey, without.glimpseKey));
            EXPECT_TRUE(torch::equal(withGrad.glimpseValue, without.glimpseValue));
            EXPECT_TRUE(torch::equal(withGrad.logitKey, without.logitKey));
        }
    }
}

TEST(Policy, APaddedBatchOfMixedSizesEncodesAndDecodesEachInstanceAsAlone) {
    // Padding is masked out of the encoder's attention and graph mean: a real node's embedding is
    // the unpadded one up to summation order, and the decoder never chooses a padding node.
    torch::manual_seed(24);
    std::vector<std::pair<std::string, AttentionModel>> models;
    models.emplace_back("tiny", AttentionModel(tinyConfig()));
    if (auto paper = shippedPaperModel()) models.emplace_back("paper-q100", *paper);
    Rng rng(31);
    std::vector<Instance> mixed;
    for (const int tasks : {9, 14, 22, 30}) mixed.push_back(test::randomInstance(rng, tasks, 40, 15));
    mixed.push_back(test::randomInstance(rng, 17, 4, 11));                                  // forced splits
    mixed.push_back(test::withRandomStart(rng, test::randomInstance(rng, 12, 12, 9)));     // a start node
    const int padded = 40;
    for (auto& [name, model] : models) {
        SCOPED_TRACE(name);
        model->eval();
        torch::NoGradGuard noGrad;
        for (const int augmentations : {1, 8}) {
            const PolicyBatch batch = makeAugmentedBatch(ptrs(mixed), augmentations, padded);
            ASSERT_EQ(batch.nodes(), padded);
            ASSERT_TRUE(batch.ownNode.defined());
            const EncodedBatch encoded = model->encode(batch);
            // In inference the encoder packs the own nodes: the padding's embeddings are not computed.
            EXPECT_EQ(encoded.nodes.masked_select(~batch.ownNode.unsqueeze(2)).abs().max().item<double>(), 0.0);
            Rollout together;
            {
                c10::InferenceMode inference;
                together = inferenceRollout(model, encoded, batch, {});
            }
            for (size_t i = 0; i < mixed.size(); ++i) {
                const PolicyBatch aloneBatch = makeAugmentedBatch({&mixed[i]}, augmentations);
                const int64_t n = aloneBatch.nodes();
                EXPECT_EQ(batch.ownNode[static_cast<int64_t>(i * augmentations)].sum().item<int64_t>(), n);
                const EncodedBatch alone = model->encode(aloneBatch);
                const auto rows = torch::indexing::Slice(static_cast<int64_t>(i) * augmentations,
                                                         static_cast<int64_t>(i + 1) * augmentations);
                const auto own = torch::indexing::Slice(0, n);
                // Within float rounding of the tensor's scale: sums over a padded row are summed in
                // another order (the forced-split instance's embeddings reach 40, its rounding 6e-5).
                auto expectSameUpToRounding = [&](const torch::Tensor& a, const torch::Tensor& b, const char* what) {
                    const double difference = (a - b).abs().max().item<double>(), scale = b.abs().max().item<double>();
                    EXPECT_LE(difference, 1e-5 * std::max(1.0, scale)) << what << " of instance " << i << " (scale " << scale << ")";
                };
                expectSameUpToRounding(encoded.nodes.index({rows, own}), alone.nodes, "node embeddings");
                expectSameUpToRounding(encoded.fixedContext.index({rows}), alone.fixedContext, "graph context");
                expectSameUpToRounding(encoded.logitKey.index({rows, own}), alone.logitKey, "logit keys");
                Rollout single;
                {
                    c10::InferenceMode inference;
                    single = inferenceRollout(model, alone, aloneBatch, {});
                }
                for (int a = 0; a < augmentations; ++a) {
                    const int row = static_cast<int>(i) * augmentations + a;
                    EXPECT_EQ(decodeSolution(together, row), decodeSolution(single, a)) << i << " symmetry " << a;
                    EXPECT_NEAR(together.cost[row].item<double>(), single.cost[a].item<double>(), 1e-4) << i;
                }
            }
            // The training path's rollout reads the padded batch as the fast decoder does.
            expectSameRollout(model, batch, {}, name + " padded x" + std::to_string(augmentations));
        }
    }
}

TEST(Policy, StackedModelsDecodeTheToursOfEachModelAlone) {
    // Several models of one architecture on one batch: their greedy steps run as one stack, rows
    // m * R + r model m's row r, each model's tours its own (the stacked projections sum in
    // another order, so costs agree to rounding).
    torch::manual_seed(41);
    std::vector<AttentionModel> models{AttentionModel(tinyConfig()), AttentionModel(tinyConfig()), AttentionModel(tinyConfig())};
    Rng rng(43);
    std::vector<Instance> mixed;
    for (const int tasks : {9, 14, 22}) mixed.push_back(test::randomInstance(rng, tasks, 40, 15));
    mixed.push_back(test::randomInstance(rng, 17, 4, 11));                               // forced splits
    mixed.push_back(test::withRandomStart(rng, test::randomInstance(rng, 12, 12, 9)));  // a start node
    std::vector<AttentionModelImpl*> nets;
    for (AttentionModel& m : models) m->eval(), nets.push_back(m.get());
    c10::InferenceMode inference;
    for (const int augmentations : {1, 8}) {
        const PolicyBatch batch = makeAugmentedBatch(ptrs(mixed), augmentations, 30);
        std::vector<EncodedBatch> encoded;
        for (AttentionModel& m : models) encoded.push_back(m->encode(batch));
        const Rollout stacked = stackedInferenceRollout(nets, encoded, batch, {});
        ASSERT_EQ(stacked.cost.size(0), 3 * batch.size());
        bool modelsDiffer = false;
        for (size_t m = 0; m < models.size(); ++m) {
            const Rollout alone = inferenceRollout(models[m], encoded[m], batch, {});
            for (int r = 0; r < batch.size(); ++r) {
                const int row = static_cast<int>(m) * batch.size() + r;
                EXPECT_EQ(decodeSolution(stacked, row), decodeSolution(alone, r)) << "model " << m << " row " << r;
                EXPECT_NEAR(stacked.cost[row].item<double>(), alone.cost[r].item<double>(), 1e-4) << m << " " << r;
                modelsDiffer = modelsDiffer || !(decodeSolution(stacked, row) == decodeSolution(stacked, r));
            }
        }
        EXPECT_TRUE(modelsDiffer) << "three random models decoded every row alike: the test would not see rows mixed up";
    }
    // Forced first moves (multistart) repeat for every model; random streams are per row of one model.
    const PolicyBatch one = makeBatch({&mixed[1]}).repeatEach(3);
    RolloutOptions forced;
    forced.forcedFirst = torch::tensor(std::vector<int64_t>{2, 5, 7}, torch::kLong);
    std::vector<EncodedBatch> encoded;
    for (AttentionModel& m : models) encoded.push_back(m->encode(one));
    const Rollout stacked = stackedInferenceRollout(nets, encoded, one, forced);
    for (size_t m = 0; m < models.size(); ++m) {
        const Rollout alone = inferenceRollout(models[m], encoded[m], one, forced);
        for (int r = 0; r < 3; ++r) EXPECT_EQ(decodeSolution(stacked, static_cast<int>(m) * 3 + r), decodeSolution(alone, r));
    }
    RolloutRandomStreams streams = RolloutRandomStreams::perBlock(1, 3, 1);
    RolloutOptions sampling;
    sampling.choice = Choice::Sample;
    sampling.streams = &streams;
    EXPECT_THROW(stackedInferenceRollout(nets, encoded, one, sampling), InternalError);
}

TEST(PolicySolver, PaddedRegionsGiveTheToursOfEachRegionDecodedAloneInAnyBatch) {
    const auto dir = savedTinyModels(15, "policypaddedregions", {"m.pt", "r.pt"});
    DecodeOptions regions, whole;
    regions.regionsFromTasks = 45;
    regions.regionsBelowToo = true;
    DecodeOptions padded = regions;
    padded.padRegions = true;
    const PolicySolver unpaddedSolver("p", dir / "m.pt", regions, {dir / "r.pt"}), paddedSolver("p", dir / "m.pt", padded, {dir / "r.pt"}),
        regionModelSolver("p", dir / "r.pt", whole);
    Rng rng(82);
    std::vector<Instance> frames;
    for (int k = 0; k < 3; ++k) frames.push_back(test::randomInstance(rng, 90 + 30 * k, 40, 15));
    frames.push_back(test::withStartAt(frames[0], frames[0].coordinates()[5], 9));
    for (int k = 0; k < 3; ++k) frames.push_back(test::randomInstance(rng, 24 + 6 * k, 30, 15));  // small: decoded both ways
    std::vector<const Instance*> pointers;
    for (const Instance& f : frames) pointers.push_back(&f);
    const std::vector<SolveResult> batch = paddedSolver.solveBatch(pointers, {});
    for (size_t k = 0; k < frames.size(); ++k) {
        SCOPED_TRACE(k);
        const SolveResult alone = paddedSolver.solve(frames[k], {});
        const ValidationReport report = validateSolution(frames[k], alone.solution);
        EXPECT_TRUE(report.valid()) << report.summary();
        EXPECT_EQ(batch[k].solution, alone.solution);
        // The same tours as without padding (the regions of a large frame have several sizes).
        EXPECT_EQ(alone.solution, unpaddedSolver.solve(frames[k], {}).solution);
        if (k < 3) {
            const auto cut = cutRegions(frames[k], frames[k].minimumTours());
            std::set<int> sizes;
            for (size_t r = 0; r < cut.size(); ++r) sizes.insert(regionInstance(frames[k], cut[r], static_cast<int>(r)).numTasks());
            EXPECT_GT(sizes.size(), 1u);
            EXPECT_EQ(alone.solution, regionByRegion(frames[k], regionModelSolver));
        }
    }
}
