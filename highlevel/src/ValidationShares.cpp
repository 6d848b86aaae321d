// The validation instances of a training run, shared among batches and ranks (Trainer.h): no torch.
#include <algorithm>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/policy/Trainer.h"

namespace gantryplan {

IndexRange validationShare(int total, int rank, int worldSize) {
    const int base = total / worldSize, extra = total % worldSize;
    return IndexRange{rank * base + std::min(rank, extra), base + (rank < extra ? 1 : 0)};
}

namespace {
void requireValidationBatches(int batches, int total) {
    if (batches < 1 || batches > std::max(1, total))
        throw InputError("validation: the batch count must be in 1.." + std::to_string(std::max(1, total)) + ", got " +
                         std::to_string(batches));
}
}  // namespace

std::vector<Instance> validationInstances(const InstanceGenerator& generate, std::uint64_t seed, int total, int batches,
                                          IndexRange share) {
    requireValidationBatches(batches, total);
    return validationInstances(std::vector<InstanceGenerator>(static_cast<size_t>(batches), generate), seed, total, share);
}

std::vector<Instance> validationInstances(const std::vector<InstanceGenerator>& batchStreams, std::uint64_t seed, int total,
                                          IndexRange share) {
    const int batches = static_cast<int>(batchStreams.size());
    requireValidationBatches(batches, total);
    std::vector<Instance> out;
    int batchFirst = 0;  // the set's index of batch k's first instance
    for (int k = 0; k < batches; ++k) {
        const IndexRange batch = validationShare(total, k, batches);
        const int from = std::max(share.first, batchFirst), to = std::min(share.first + share.count, batchFirst + batch.count);
        if (from < to) {
            std::vector<Instance> part =
                batchStreams[static_cast<size_t>(k)](seed + (static_cast<std::uint64_t>(k) << 40), from - batchFirst, to - from);
            for (Instance& instance : part) out.push_back(std::move(instance));
        }
        batchFirst += batch.count;
    }
    return out;
}

}  // namespace gantryplan
