#pragma once
// The ranks of a data-parallel training run and the collectives the trainer needs, on libtorch's
// c10d Gloo process group (TCP store or file store rendezvous). The c10d headers stay in
// RankGroup.cpp. A collective either completes on every rank or throws DistributedTrainingError
// on the ranks still alive: at once when a peer died (its sockets close), after the timeout when a
// peer hangs.
#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/highlevel/policy/Trainer.h"

namespace gantryplan::policy {

// Held by intrusive_ptr so that autograd nodes can keep it (synchronised batch normalisation).
class RankGroup : public torch::CustomClassHolder {
public:
    // Blocks until every rank has joined (options.connectTimeoutSeconds). Rank 0 logs the
    // rendezvous address (with the real port when asked for port 0), the others their connection.
    static c10::intrusive_ptr<RankGroup> join(const DistributedOptions& options,
                                              const std::function<void(const std::string&)>& log);
    ~RankGroup() override;
    RankGroup(const RankGroup&) = delete;
    RankGroup& operator=(const RankGroup&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }

    // Element-wise sum over the ranks, in place (a contiguous CPU tensor of the same shape and type
    // on every rank); every rank gets the same bits.
    void sumInPlace(torch::Tensor& tensor);
    // Rank 0's bytes on every rank (the others' argument is ignored).
    std::string broadcastFromRankZero(const std::string& bytes);
    // Every rank's values, concatenated in rank order (lengths may differ).
    std::vector<double> gatherConcatenated(const std::vector<double>& local);

    // Wall time spent inside collectives so far: transfer plus waiting for slower ranks.
    double secondsInCollectives() const { return secondsInCollectives_; }

    struct Connection;  // the c10d store and process group

private:
    RankGroup(std::unique_ptr<Connection> connection, int rank, int size, double timeoutSeconds);
    // Runs one collective, timing it and turning c10d's exceptions into DistributedTrainingError.
    void run(const char* what, const std::function<void()>& collective);
    void broadcastInPlace(torch::Tensor& tensor);
    torch::Tensor gatherStacked(const torch::Tensor& local);

    std::unique_ptr<Connection> connection_;
    int rank_, size_;
    double timeoutSeconds_;
    double secondsInCollectives_ = 0;
};

}  // namespace gantryplan::policy
