#pragma once
// Architecture of the attention policy (Kool et al. 2019 for the SDVRP) and the decoding modes.
// Plain data: no torch in this header.
#include <cstdint>
#include <string>

namespace gantryplan {

struct PolicyConfig {
    int embeddingDim = 128;
    int heads = 8;
    int encoderLayers = 3;
    int feedForwardDim = 512;
    double tanhClip = 10.0;
    // Cost-matrix awareness: a learnable per-head bias -beta * c_ij on encoder attention and a
    // learnable -alpha * c(current, j) on the decoder's logits (docs/policy.md).
    bool matrixBias = true;
    // Detour awareness: the same two biases on the detour D_ij = c_ij - |x_i - x_j| (scaled), which
    // is zero on Euclidean matrices, so an open workcell sees plain Kool + matrix bias while a
    // blocked pair is pushed down hard enough to flip greedy choices (docs/policy.md). Files
    // written before it existed load with it off.
    bool detourBias = true;
    // Decoding among the `candidates` tasks nearest to the current node (by the matrix, among
    // those still owed nails) and the storage; 0 = every task. A model is trained with the value
    // it is decoded with; it holds no weights, so fine-tuning may change it.
    int candidates = 0;

    // Sizes a CPU model can have: embedding 1..1024 (a multiple of heads 1..64), 0..16 encoder
    // layers, feed-forward 1..8192, tanh clip in (0, 1000], candidates 0..InstanceBounds::maxTasks.
    // InputError naming the field of the architecture record.
    void validate() const;
    std::string toJson() const;
    // The architecture record; `file` names it in messages. Throws InputError.
    static PolicyConfig fromJson(const std::string& text, const std::string& file = "policy configuration");
    bool operator==(const PolicyConfig& o) const { return toJson() == o.toJson(); }
};

struct DecodeOptions {
    int candidates = -1;    // -1: the model's PolicyConfig::candidates; otherwise this many (0 = all)
    int samples = 0;        // 0: greedy only; otherwise this many top-p samples per augmentation
    double topP = 0.95;     // nucleus mass kept when sampling
    int augmentations = 1;  // 1..8 symmetric transforms of the coordinates (the first: as given, mirrored in x, ...)
    // With regionsFromTasks > 0: the regions of frames decoded in regions alone read under this
    // many symmetries instead (smaller frames keep `augmentations`); 0 = augmentations.
    int regionAugmentations = 0;
    // Frames decoded whole (below regionsFromTasks; every frame when it is 0) of
    // wholeFrameAugmentationsFromTasks tasks or more, and at any size those whose matrix is not the
    // Euclidean distance of their coordinates (path costs, a matrix of the user's): read under this
    // many symmetries, whole and (frames decoded both ways) in regions; 0 = as other frames.
    int wholeFrameAugmentations = 0;
    int wholeFrameAugmentationsFromTasks = 0;
    // With regionsFromTasks > 0: frames with path costs (as above) decoded in regions alone are read
    // as fully too: their regions under wholeFrameAugmentations symmetries, cut along strips
    // (stripOrders) from regionsFromTasks tasks on, every cut decoded by every regions model
    // (furtherCutModels and stripCutModels do not bound them).
    bool pathCostFramesReadFully = false;
    bool multiStart = false;  // also one greedy rollout starting from every task (POMO)...
    int maxStarts = 0;        // ...or from this many, evenly spread over the task order (0 = all)
    int regionMaxStarts = 0;  // ...and in each region of a frame of several regions from this many (0 = maxStarts)
    // Frames of this many tasks or more are decoded one magazine per region (Regions.h; a frame of
    // one magazine is one region; a continued plan's first region is its start's magazine); 0 =
    // always the whole frame at once.
    int regionsFromTasks = 0;
    // With regionsFromTasks > 0: frames below it are decoded both whole (the model) and one
    // magazine per region (the region model), the shorter plan kept.
    bool regionsBelowToo = false;
    // With regionsFromTasks > 0: each frame of regionsFromTasks tasks or more is cut this many
    // ways (regionOrders: other rotations of the same closed tour, their cuts apart), the regions
    // of every cut decoded and the shortest plan kept; fewer where the tour has no cut that far
    // apart. Smaller frames (also decoded whole) keep one cut.
    int cuts = 1;
    // With cuts > 1: how many of the region models (the first ones) decode the regions of the
    // further cuts; 0 = all. The first cut is always decoded by every one that takes the frame.
    int furtherCutModels = 0;
    // Frames decoded in regions alone with this many tasks or more are also cut along each of
    // stripOrders (Regions.h), each such cut decoded as a further cut; 0 = never.
    int stripCutsFromTasks = 0;
    // With stripCutsFromTasks > 0: how many of the region models (the first ones, among those that
    // decode further cuts) decode the strip cuts' regions; 0 = every one that decodes further cuts.
    int stripCutModels = 0;
    // With regionsBelowToo: how many of the region models (the first ones) decode the regions of
    // those smaller frames; 0 = all. Frames of regionsFromTasks and more always take every one.
    int regionModelsBelow = 0;
    // With regionsFromTasks > 0: the regions of a frame of regionsFromTasks tasks or more decode
    // padded to the frame's largest region (PolicyBatch.h), so that they share one batch per model
    // instead of one per region size. A region's padding depends on its own frame alone, so its
    // tours do not depend on the batch; false = a batch per size. Greedy and sampling only:
    // multistart batches regions by their start sets, which differ with their sizes.
    bool padRegions = false;
    // Read an instance whose tasks' rows run along y turned a quarter (policyReadsTurned); false:
    // every instance as given (bench/orientation.cpp measures what that costs).
    bool turnRowsAlongX = true;
    std::uint64_t seed = 1;
    // Threads the decode's independent parts share (the cut of each frame; each model's batch of
    // instances of one size), one BLAS thread each: the tours are the same for any count.
    int threads = 1;
};

}  // namespace gantryplan
