#pragma once
// Instances -> the tensors the attention model reads. Per instance the coordinates are moved to
// the origin and divided by their largest extent (so the model is unit-free) and the cost matrix
// is divided by the same scale; an augmentation index 0..7 applies one of the 8 symmetries of the
// unit square to the coordinates only (the matrix is the scene's and does not change, nor do the
// straight-line distances the detours are measured against). A continued plan (StartState.h) gets
// one more node at the end, the start, owed nothing: rollouts begin there with the start's magazine.
// Instances of different sizes can share a batch padded to one node count: the padding nodes come
// last, owe nothing (so the decoder never chooses them) and are masked out of the encoder's
// attention and graph mean (AttentionModel::encode), so every real node's embedding is the one of
// the unpadded instance up to floating-point summation order.
#include <torch/torch.h>

#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/policy/DecodePlan.h"

namespace gantryplan::policy {

struct PolicyBatch {
    torch::Tensor coords;    // (B, N, 2) in [0, 1]
    torch::Tensor demand;    // (B, N) nails, depot 0
    torch::Tensor capacity;  // (B) nails
    torch::Tensor dist;      // (B, N, N) matrix / scale
    torch::Tensor detour;    // (B, N, N) dist minus the straight-line distance of the scaled coordinates
    torch::Tensor scale;     // (B) metres per unit
    torch::Tensor startNode;      // (B) long: where rollouts begin (0, or the start's node)
    torch::Tensor startMagazine;  // (B) nails in the magazine there
    torch::Tensor ownNode;        // (B, N) bool: the instance's own node, not padding; undefined when unpadded
    int size() const { return static_cast<int>(coords.size(0)); }
    int nodes() const { return static_cast<int>(coords.size(1)); }
    // Rows of the batch repeated `times` each (rollout r of instance b is row b * times + r).
    PolicyBatch repeatEach(int times) const;
    // The whole batch `times` over (row k * size() + b is row b).
    PolicyBatch tile(int times) const;
};

// All instances must have coordinates (and their starts a position) and, unpadded (paddedNodes 0),
// the same policyNodes; otherwise each is padded to paddedNodes, at least its policyNodes.
PolicyBatch makeBatch(const std::vector<const Instance*>& instances, int augmentation = 0, int paddedNodes = 0);
// Every instance under the first `augmentations` symmetries: row i * augmentations + a.
PolicyBatch makeAugmentedBatch(const std::vector<const Instance*>& instances, int augmentations, int paddedNodes = 0);

}  // namespace gantryplan::policy
