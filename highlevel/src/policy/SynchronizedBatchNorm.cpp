#include "SynchronizedBatchNorm.h"

namespace gantryplan::policy {

namespace {
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

struct SumAcrossRanks : public torch::autograd::Function<SumAcrossRanks> {
    static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& local, c10::intrusive_ptr<RankGroup> group) {
        torch::Tensor total = local.detach().clone().contiguous();
        group->sumInPlace(total);
        ctx->saved_data["group"] = c10::IValue::make_capsule(std::move(group));
        return total;
    }
    static variable_list backward(AutogradContext* ctx, variable_list outputGradients) {
        const auto group = c10::static_intrusive_pointer_cast<RankGroup>(ctx->saved_data["group"].toCapsule());
        torch::Tensor total = outputGradients[0].clone().contiguous();
        group->sumInPlace(total);
        return {total, torch::Tensor()};
    }
};
}  // namespace

torch::Tensor sumAcrossRanks(const torch::Tensor& local, const c10::intrusive_ptr<RankGroup>& group) {
    return SumAcrossRanks::apply(local, group);
}

torch::Tensor synchronizedBatchNorm(const torch::Tensor& x, torch::nn::BatchNorm1dImpl& norm,
                                    const c10::intrusive_ptr<RankGroup>& group) {
    const auto& options = norm.options;
    TORCH_CHECK(options.affine() && options.track_running_stats() && options.momentum().has_value(),
                "synchronizedBatchNorm: needs an affine BatchNorm1d with running statistics and a momentum");
    const int64_t D = x.size(1);
    // One all-reduce of [sum, sum of squares, row count]. In double: E[x^2] - E[x]^2 then loses
    // nothing that matters for float inputs, and a single collective keeps the latency down.
    const torch::Tensor rows = x.to(torch::kDouble);
    const torch::Tensor count = torch::full({1}, static_cast<double>(x.size(0)), torch::kDouble);
    const torch::Tensor total = sumAcrossRanks(torch::cat({rows.sum(0), (rows * rows).sum(0), count}), group);
    const double n = total[2 * D].item<double>();
    const torch::Tensor mean = total.slice(0, 0, D) / n;
    const torch::Tensor variance = total.slice(0, D, 2 * D) / n - mean * mean;  // biased, as BatchNorm normalises
    {
        torch::NoGradGuard noGrad;
        const double momentum = *options.momentum();
        norm.running_mean.mul_(1.0 - momentum).add_(mean.to(torch::kFloat), momentum);
        norm.running_var.mul_(1.0 - momentum).add_(variance.to(torch::kFloat) * (n / std::max(1.0, n - 1.0)), momentum);
        norm.num_batches_tracked += 1;
    }
    const torch::Tensor scale = (variance + options.eps()).rsqrt().to(torch::kFloat) * norm.weight;
    return (x - mean.to(torch::kFloat)) * scale + norm.bias;
}

}  // namespace gantryplan::policy
