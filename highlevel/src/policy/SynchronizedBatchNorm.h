#pragma once
// Batch normalisation whose batch statistics span every rank of a data-parallel run. With per-rank
// statistics, N ranks of batch B would normalise (and so train) differently from one process of
// batch N*B; with these they do not (docs/distributed-training.md).
#include <torch/torch.h>

#include "RankGroup.h"

namespace gantryplan::policy {

// Sum over the ranks, differentiable: every rank's output is the sum of all ranks' inputs, so the
// gradient reaching a rank's input is the sum of all ranks' output gradients (one all-reduce in
// the forward pass, one in the backward pass).
torch::Tensor sumAcrossRanks(const torch::Tensor& local, const c10::intrusive_ptr<RankGroup>& group);

// `norm` in training mode on rows x (M, D) of this rank, with the mean and biased variance of the
// rows of all ranks. The gradient is exact: autograd differentiates through sumAcrossRanks. The
// running statistics are updated as BatchNorm1d would from the global statistics, so they stay
// the same on every rank. Every rank must call it the same number of times, in the same order.
torch::Tensor synchronizedBatchNorm(const torch::Tensor& x, torch::nn::BatchNorm1dImpl& norm,
                                    const c10::intrusive_ptr<RankGroup>& group);

}  // namespace gantryplan::policy
