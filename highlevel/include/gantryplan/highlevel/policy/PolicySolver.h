#pragma once
// The attention policy's solvers and the rules of the shipped ones (docs/policy.md).
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "gantryplan/highlevel/Solver.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan {

// The attention policy as an SDVRP solver. No torch here, nor in the process until a policy
// decodes: the decoder and its models live in the policy library (libgantryplan_policy), loaded on
// the first decode (docs/policy.md "Loading"), so a program that never decodes never loads torch.
class PolicySolver final : public Solver {
public:
    // `modelFile` (InputError naming the file when it is missing; a file that is not a policy file
    // is refused on the first decode), and `regionModelFiles` for the regions of region decoding
    // (empty: `modelFile` decodes them): every region is decoded by each of them and keeps the
    // shortest tours. `wideRegionModelFiles` decode the regions of DecodeOptions::wideCutMagazines
    // magazines (each region the shortest of them); InputError when that cut is asked for without them.
    PolicySolver(std::string name, const std::filesystem::path& modelFile, DecodeOptions decode,
                 const std::vector<std::filesystem::path>& regionModelFiles = {},
                 const std::vector<std::filesystem::path>& wideRegionModelFiles = {});
    ~PolicySolver() override;

    std::string name() const override { return name_; }
    // Decodes with the instance's own matrix (coordinates required); sampling draws from a
    // generator seeded by options.seed and the decode seed, so calls never share random state.
    SolveResult solve(const Instance& instance, const SolveOptions& options) const override;
    // Many instances at once: those of one size decode as one batch (one encoder pass for all their
    // symmetries), with the same tours as one at a time. stats.seconds is the batch's time per instance.
    std::vector<SolveResult> solveBatch(const std::vector<const Instance*>& instances,
                                        const SolveOptions& options) const override;
    bool solvesInBatches() const override { return true; }

private:
    const Solver& decoder() const;  // loads the policy library and the models on first use
    std::string name_;
    std::filesystem::path modelFile_;
    DecodeOptions decode_;
    std::vector<std::filesystem::path> regionModelFiles_, wideRegionModelFiles_;
    mutable std::once_flag loaded_;
    mutable std::unique_ptr<Solver> decoder_;
};

// Threads of torch's CPU pool for every policy in this process (process-wide by torch's design;
// also OpenBLAS's). Until an application sets it, the first policy loaded sets 1: inference is
// per instance, where one thread is fastest and deterministic.
void setPolicyComputeThreads(int threads);

// Where the shipped policy solvers start decoding one magazine per region
// (DecodeOptions::regionsFromTasks): frames of this many tasks and more; smaller ones are decoded
// both whole and in regions, the shorter kept (regionsBelowToo). Chosen on the validation seed
// (docs/benchmarks.md, "Regions along a closed tour", "Small frames both ways"): whole decodes of
// 50 tasks and more were never the shorter, below 50 floors often are.
inline constexpr int kPolicyRegionsFromTasks = 50;

// The threads the shipped policy solvers decode on (DecodeOptions::threads), fewer on a machine
// of fewer cores: on this project's 2-core machines 2 threads decode a batch of 256 paper frames
// 1.85x as fast as one and one frame 1.5x (docs/experiments/policy-decoding.md, "Decoding on two threads").
inline constexpr int kPolicyDecodeThreads = 2;

// How many region models decode the regions of the shipped solvers' frames below
// kPolicyRegionsFromTasks (DecodeOptions::regionModelsBelow): the first two. A third region decode
// of the paper's 18-task frames cost the batched greedy 1091 -> 848 frames/s on two threads
// (docs/experiments/policy-decoding.md, "A third regions model"), and their plans stay those of Table 2.
inline constexpr int kPolicyRegionModelsBelow = 2;

// How many ways `policy` and `policy-greedy8` (and `auto`'s greedy8 decode) cut a frame of
// kPolicyRegionsFromTasks tasks or more (DecodeOptions::cuts): two, the second along another
// rotation of the same closed tour. On the validation seed the second cut, decoded by every
// regions model, took greedy8 0.2-0.8 points shorter at 100 tasks (walls the most) for twice the
// region decodes (docs/experiments/policy-decoding.md, "Two cuts"). Multistart and sampling keep one cut.
inline constexpr int kPolicyGreedyCuts = 2;

// `policy` on frames decoded in regions alone (kPolicyRegionsFromTasks tasks and more): the first
// kPolicyGreedyRegionModels regions models decode each region as given and mirrored in x
// (DecodeOptions::regionAugmentations), the first cut by both, the second by the first
// (DecodeOptions::furtherCutModels). A region read mirrored is often decoded shorter, walls the
// most; against four models with the second cut by two and no mirror, a 98-task frame on one
// thread in 18.1 instead of 19.4 ms and on the validation seed 0.26 % shorter (open; walls of
// 50-200 0.5-0.9 points) (docs/experiments/policy-decoding.md, "Mirrored regions in `policy`").
inline constexpr int kPolicyGreedyRegionModels = 2;
inline constexpr int kPolicyGreedyRegionSymmetries = 2;
inline constexpr int kPolicyFurtherCutModels = 1;
// `policy` on frames decoded both whole and in regions (below kPolicyRegionsFromTasks): those of
// kPolicyWholeFrameSymmetriesFromTasks tasks and more, and path-cost frames of any size, are read
// under the first kPolicyWholeFrameSymmetries symmetries, whole and in regions
// (DecodeOptions::wholeFrameAugmentations). Never longer; a 48-task frame decodes in 20.0 ms on one
// thread instead of 9.6 read once, about the 98-task frame's 17.9 ms (eight readings: 31 ms at 44
// tasks). On the test seed open frames of 20-45 tasks 0.56 % shorter (51 of 150 shorter, 0 longer;
// against the regions read mirrored, the previous rule), cluttered ones of 20-40 0.75 % (35 / 0),
// and on beams (18 tasks, path costs) greedy's path sequences save 87 % of what exact's save over
// the Euclidean optimum instead of 77 % (the validation seed: 89 %, two readings 88 %, eight as
// four). A
// path-cost frame's matrix does not turn with the coordinates, so its readings disagree more, and
// the matrix took seconds where the decode takes milliseconds; the paper's Euclidean 18-task frames
// keep one reading (read twice, the batched paper frames 1161 -> 750 /s, under the 1000)
// (docs/experiments/policy-decoding.md, "Frames below 50 tasks read four ways").
// `policy` also cuts frames of kPolicyStripCutsFromTasks tasks and more along strips
// (DecodeOptions::stripCutsFromTasks, stripOrders in Regions.h): four further cuts, each decoded
// as the second cut is. Long frames served from one end want petals, out along one strip of rows
// and back along the next, where the closed tour's runs are blocks (docs/benchmarks.md, "Strip
// cuts"). On the test seed's 30-frame sweep greedy at 200 tasks: walls 11.0 -> 6.0 % (open) and
// 10.9 -> 6.8 % (cluttered), floors 6.6 -> 1.3 % and 6.1 -> 2.1 %, tables 4.4 -> 3.5 % and
// 4.8 -> 4.0 %; paired, none longer. From 150 tasks: the four cuts more than double the decode
// (194 tasks 41 -> 95 ms on one thread), which the 98-task frame's 20 ms would not allow; on the
// validation seed strips from 50 tasks took the 100-task cells only 0-0.5 % shorter (walls the most).
inline constexpr int kPolicyStripCutsFromTasks = 150;
// policy-greedy8, policy-multistart and policy-sample cut those frames along strips too, and every
// shipped solver decodes the strip cuts by its first regions model alone
// (DecodeOptions::stripCutModels): without them `policy` planned 200-task floors 5 % shorter than
// its slower decoders did. On the test seed, paired (10 frames a cell): greedy8, multistart and
// sampling 5.2-5.7 % shorter on floors of 200 tasks, 3.1-4.1 % on walls, 0.7-0.9 % on tables, none
// longer; a 200-task frame on two threads: multistart 0.18-0.24 -> 0.50-0.63 s, greedy8
// 0.36-0.48 -> 0.50-0.65 s, sampling 0.19-0.25 -> 0.90-1.31 s. Every model on the strip cuts:
// 0.05-0.2 points more for greedy8 and multistart on the validation seed, for twice (multistart)
// to four times (greedy8) the strip decodes (docs/experiments/policy-decoding.md, "Strip cuts in every decoder").
inline constexpr int kPolicyStripCutModels = 1;
inline constexpr int kPolicyWholeFrameSymmetries = 4;
inline constexpr int kPolicyWholeFrameSymmetriesFromTasks = 20;
// `policy` reads path-cost frames of kPolicyRegionsFromTasks tasks and more as fully
// (DecodeOptions::pathCostFramesReadFully): their regions under the kPolicyWholeFrameSymmetries,
// strip cuts from kPolicyRegionsFromTasks, every cut by both regions models. On the test seed's
// cluttered sweep frames (30 a cell, paired) 0.05-1.36 % shorter per cell, walls of 100 tasks the
// most, none longer; 23 -> 152 ms on one thread for a 106-task wall, 94 -> 328 ms for a 204-task
// one, where its matrix took seconds (docs/benchmarks.md, "Path-cost frames of 50 tasks and more
// read fully").

// The decoding of every shipped policy solver and of `auto`: frames of `regionsFromTasks` tasks
// and more one magazine per region, smaller ones both whole and in regions (0 = always whole),
// those by the first kPolicyRegionModelsBelow region models; on up to kPolicyDecodeThreads threads.
DecodeOptions shippedDecodeOptions(int regionsFromTasks = kPolicyRegionsFromTasks);
// The shipped `policy`'s: shippedDecodeOptions with its cuts and mirrored regions (the constants
// above); it decodes with the first kPolicyGreedyRegionModels regions models.
DecodeOptions greedyPolicyDecodeOptions(int regionsFromTasks = kPolicyRegionsFromTasks);

// Whether the policy solvers read `instance` turned a quarter (x and y swapped, a reflection that
// keeps the matrix and every plan): when its tasks line up along y rather than x, i.e. they take
// clearly fewer distinct x than y coordinates (to the millimetre; a quarter fewer and at least two).
// A region is read as its frame is. Framing connections lie in rows along
// plates and headers, and every frame the shipped models were trained on has its rows along x:
// read as given, the same frames laid along y got plans 6-43 % longer (docs/policy.md, "Orientation").
bool policyReadsTurned(const Instance& instance);

// Whether the policy solvers decode `instance` one magazine per region under `regionsFromTasks`
// (coordinates, that many tasks or more) rather than whole.
bool decodesInRegions(const Instance& instance, int regionsFromTasks);

// How many regions models (the first) decode the regions of the shipped multistart, in `auto`
// too: two. The second took multistart 0.18-0.20 points shorter on the mean of the 50-200-task
// cells of the validation seed (walls of 30-50 tasks 0.5-0.9), as much as a second cut (0.18-0.22,
// large frames only), for twice the rollouts (docs/experiments/policy-decoding.md, "Multistart by two regions models").
inline constexpr int kPolicyMultistartRegionModels = 2;

// The first `count` of `regionModelFiles` (all of them if there are fewer), for the decoders
// that take fewer regions models (the shipped multistart: kPolicyMultistartRegionModels;
// sampling: one).
std::vector<std::filesystem::path> firstRegionModels(const std::vector<std::filesystem::path>& regionModelFiles, int count);

class SolverRegistry;
// "policy" (greedy), "policy-greedy8", "policy-multistart" (best greedy over up to 24 start tasks,
// 12 in each region of a frame of several, and the 8 symmetries; regions by the first two regions models) and "policy-sample" (8
// symmetries x 16 top-p samples + greedy, best kept), all reading `modelFile`, decoding frames of `regionsFromTasks` tasks and
// more one magazine per region with `regionModelFiles` (empty: `modelFile`; "policy-greedy8" with each of them, the shortest kept
// per region, "policy" and "policy-multistart" with the first two, "policy-sample" with the first), and smaller frames both whole
// and in regions, the shorter kept (DecodeOptions::regionsBelowToo); 0 = always whole.
void registerPolicySolvers(SolverRegistry& registry, const std::filesystem::path& modelFile,
                           int regionsFromTasks = kPolicyRegionsFromTasks,
                           const std::vector<std::filesystem::path>& regionModelFiles = {});

}  // namespace gantryplan
