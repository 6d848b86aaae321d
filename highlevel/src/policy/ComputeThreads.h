#pragma once
// One knob for CPU parallelism: torch's intra-op pool and OpenBLAS's own threads. OpenBLAS spins
// its threads on the tiny matrices of this model (measured: 4x slower and 7x the system time at
// batch 32 with its default thread count), and its thread count changes floating-point order.
#include <dlfcn.h>
#include <torch/torch.h>

namespace gantryplan::policy {

inline void setComputeThreads(int threads) {
    torch::set_num_threads(std::max(1, threads));
    using SetThreads = void (*)(int);
    if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(std::max(1, threads));
}

}  // namespace gantryplan::policy
