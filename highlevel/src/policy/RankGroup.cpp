#include "RankGroup.h"

#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <sstream>

namespace gantryplan::policy {

struct RankGroup::Connection {
    // Declared first, destroyed last: the process group's pairs were set up through the store.
    c10::intrusive_ptr<c10d::Store> store;
    c10::intrusive_ptr<c10d::ProcessGroup> group;
};

namespace {
using Clock = std::chrono::steady_clock;

std::chrono::milliseconds milliseconds(double seconds) {
    return std::chrono::milliseconds(static_cast<long long>(std::max(0.001, seconds) * 1000.0));
}

// c10d's messages carry backtraces and context on further lines; the CLI prints one line.
std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string causeOf(const std::exception& e) {
    if (const auto* c10 = dynamic_cast<const c10::Error*>(&e)) return firstLine(c10->what_without_backtrace());
    return firstLine(e.what());
}

std::string seconds(double s) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(1) << s << " s";
    return out.str();
}

bool isLoopback(const std::string& host) {
    return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

// The address the Gloo pairs listen on. GLOO_SOCKET_IFNAME names an interface, as for torch's
// launchers; a loopback master means every rank is on this machine; otherwise the address this
// machine's hostname resolves to (Gloo falls back to loopback when it resolves to nothing).
std::shared_ptr<::gloo::transport::Device> glooDevice(const DistributedOptions& o) {
    if (const char* name = std::getenv("GLOO_SOCKET_IFNAME"); name && *name)
        return c10d::ProcessGroupGloo::createDeviceForInterface(name);
    if (o.rendezvousFile.empty() && isLoopback(o.masterAddress))
        return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
    return c10d::ProcessGroupGloo::createDefaultDevice();
}
}  // namespace

c10::intrusive_ptr<RankGroup> RankGroup::join(const DistributedOptions& o,
                                              const std::function<void(const std::string&)>& log) {
    const std::string who = "rank " + std::to_string(o.rank) + " of " + std::to_string(o.worldSize);
    std::string where = o.rendezvousFile.empty() ? o.masterAddress + ":" + std::to_string(o.masterPort)
                                                 : o.rendezvousFile.string();
    auto connection = std::make_unique<Connection>();
    try {
        if (!o.rendezvousFile.empty()) {
            connection->store = c10::make_intrusive<c10d::FileStore>(o.rendezvousFile.string(), o.worldSize);
            connection->store->setTimeout(milliseconds(o.connectTimeoutSeconds));
        } else {
            c10d::TCPStoreOptions store;
            store.port = static_cast<std::uint16_t>(o.masterPort);
            store.isServer = o.rank == 0;
            store.numWorkers = static_cast<std::size_t>(o.worldSize);
            store.waitWorkers = false;  // rank 0 names its address first (the real port if asked for 0)
            store.timeout = milliseconds(o.connectTimeoutSeconds);
            auto tcp = c10::make_intrusive<c10d::TCPStore>(o.masterAddress, store);
            where = o.masterAddress + ":" + std::to_string(tcp->getPort());
            if (o.rank == 0 && log)
                log("rank 0 of " + std::to_string(o.worldSize) + ": rendezvous at " + where + ", waiting for the other ranks");
            connection->store = tcp;
        }
        // Every rank checks in through the store and waits for all the others within the connect
        // timeout: Gloo's own mesh would wait for the (longer) collective timeout instead.
        connection->store->set("gantryplan/joined/" + std::to_string(o.rank), std::vector<std::uint8_t>{1});
        std::vector<std::string> joined;
        for (int r = 0; r < o.worldSize; ++r) joined.push_back("gantryplan/joined/" + std::to_string(r));
        connection->store->wait(joined, milliseconds(o.connectTimeoutSeconds));
        auto options = c10d::ProcessGroupGloo::Options::create(milliseconds(o.timeoutSeconds));
        options->devices.push_back(glooDevice(o));
        options->threads = 1;  // one collective at a time: the trainer waits for each
        connection->group = c10::make_intrusive<c10d::ProcessGroupGloo>(connection->store, o.rank, o.worldSize, options);
    } catch (const std::exception& e) {
        throw DistributedTrainingError(who + ": cannot join the other ranks at " + where + " within " +
                                       seconds(o.connectTimeoutSeconds) + ": " + causeOf(e));
    }
    if (log) log(who + ": connected through " + where);
    // The constructor is private (join is the only way in), so make_intrusive cannot call it.
    return c10::intrusive_ptr<RankGroup>::unsafe_steal_from_new(
        new RankGroup(std::move(connection), o.rank, o.worldSize, o.timeoutSeconds));
}

RankGroup::RankGroup(std::unique_ptr<Connection> connection, int rank, int size, double timeoutSeconds)
    : connection_(std::move(connection)), rank_(rank), size_(size), timeoutSeconds_(timeoutSeconds) {}

RankGroup::~RankGroup() = default;

void RankGroup::run(const char* what, const std::function<void()>& collective) {
    const auto start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    try {
        collective();
    } catch (const std::exception& e) {
        throw DistributedTrainingError("rank " + std::to_string(rank_) + " of " + std::to_string(size_) + ": " + what +
                                       " failed after " + seconds(elapsed()) +
                                       " (a peer rank died, hung longer than the " + seconds(timeoutSeconds_) +
                                       " timeout, or cannot be reached): " + causeOf(e));
    }
    secondsInCollectives_ += elapsed();
}

void RankGroup::sumInPlace(torch::Tensor& tensor) {
    TORCH_CHECK(tensor.is_contiguous(), "RankGroup::sumInPlace needs a contiguous tensor");
    run("all-reduce", [&] {
        std::vector<at::Tensor> tensors{tensor};
        connection_->group->allreduce(tensors)->wait();
    });
}

void RankGroup::broadcastInPlace(torch::Tensor& tensor) {
    run("broadcast", [&] {
        std::vector<at::Tensor> tensors{tensor};
        c10d::BroadcastOptions options;
        options.rootRank = 0;
        connection_->group->broadcast(tensors, options)->wait();
    });
}

torch::Tensor RankGroup::gatherStacked(const torch::Tensor& local) {
    std::vector<std::vector<at::Tensor>> outputs(1);
    for (int r = 0; r < size_; ++r) outputs[0].push_back(torch::empty_like(local));
    std::vector<at::Tensor> inputs{local.contiguous()};
    run("all-gather", [&] { connection_->group->allgather(outputs, inputs)->wait(); });
    return torch::stack(outputs[0]);
}

std::string RankGroup::broadcastFromRankZero(const std::string& bytes) {
    torch::Tensor length = torch::tensor({static_cast<int64_t>(rank_ == 0 ? bytes.size() : 0)}, torch::kLong);
    broadcastInPlace(length);
    const int64_t n = length.item<int64_t>();
    if (n == 0) return {};
    torch::Tensor data = torch::empty({n}, torch::kUInt8);
    if (rank_ == 0) std::memcpy(data.data_ptr<uint8_t>(), bytes.data(), bytes.size());
    broadcastInPlace(data);
    return std::string(reinterpret_cast<const char*>(data.data_ptr<uint8_t>()), static_cast<size_t>(n));
}

std::vector<double> RankGroup::gatherConcatenated(const std::vector<double>& local) {
    const torch::Tensor lengths = gatherStacked(torch::tensor({static_cast<int64_t>(local.size())}, torch::kLong)).view(-1);
    const int64_t longest = lengths.max().item<int64_t>();
    if (longest == 0) return {};
    torch::Tensor padded = torch::zeros({longest}, torch::kDouble);
    std::copy(local.begin(), local.end(), padded.data_ptr<double>());
    const torch::Tensor all = gatherStacked(padded);
    std::vector<double> out;
    for (int r = 0; r < size_; ++r) {
        const double* row = all[r].data_ptr<double>();
        out.insert(out.end(), row, row + lengths[r].item<int64_t>());
    }
    return out;
}

}  // namespace gantryplan::policy
