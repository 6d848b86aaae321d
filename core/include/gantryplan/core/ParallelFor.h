#pragma once
// Independent work items shared out over threads: each thread takes the next item not yet taken,
// so uneven items balance themselves. Results go wherever `work` writes them (one slot per item
// keeps them independent of the thread count and of the order items finish in).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace gantryplan {

// Runs work(item, worker) for every item in 0..count-1 on up to `threads` threads, the caller's
// among them (worker 0); worker < the number of threads used, for per-thread state. The first
// exception an item throws is rethrown here once every thread has stopped; after it, no thread
// starts another item.
inline void parallelFor(size_t count, int threads, const std::function<void(size_t item, int worker)>& work) {
    const int used = static_cast<int>(std::min<size_t>(static_cast<size_t>(std::max(1, threads)), count));
    if (used <= 1) {
        for (size_t k = 0; k < count; ++k) work(k, 0);
        return;
    }
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::vector<std::exception_ptr> errors(static_cast<size_t>(used));
    auto worker = [&](int id) {
        try {
            for (size_t k; !failed && (k = next++) < count;) work(k, id);
        } catch (...) {
            errors[static_cast<size_t>(id)] = std::current_exception();
            failed = true;
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < used; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace gantryplan
