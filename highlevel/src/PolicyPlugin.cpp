// Loading the policy library (PolicyPlugin.h, docs/policy.md "Loading") and the calls that go
// through it: the compute threads, training, export.
#include "PolicyPlugin.h"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"

namespace gantryplan {

namespace {
std::atomic<bool> loaded{false};
std::atomic<int> requestedThreads{0};  // set before the library was loaded: applied when it is

// The policy library beside this one (the build's lib/ or the installed lib/), unless
// GANTRYPLAN_POLICY_LIBRARY names another file.
std::filesystem::path policyLibraryFile() {
    if (const char* named = std::getenv("GANTRYPLAN_POLICY_LIBRARY"); named && *named) return named;
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&policyLibraryLoaded), &self) && self.dli_fname)
        return std::filesystem::path(self.dli_fname).parent_path() / GANTRYPLAN_POLICY_LIBRARY_NAME;
    return GANTRYPLAN_POLICY_LIBRARY_NAME;
}

const PolicyPluginApi& loadPolicyPlugin() {
    const std::filesystem::path file = policyLibraryFile();
    void* library = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!library) throw IoError("cannot load the policy library " + file.string() + ": " + dlerror());
    using Entry = const PolicyPluginApi* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(library, "gantryplan_policy_plugin"));
    const PolicyPluginApi* api = entry ? entry() : nullptr;
    if (!api || api->version != kPolicyPluginVersion)
        throw IoError(file.string() + " is not this build's policy library (plugin version " +
                      std::to_string(api ? api->version : 0) + ", expected " + std::to_string(kPolicyPluginVersion) + ")");
    if (const int threads = requestedThreads.load(); threads > 0) api->setComputeThreads(threads);
    loaded = true;
    return *api;
}
}  // namespace

const PolicyPluginApi& policyPlugin() {
    static const PolicyPluginApi& api = loadPolicyPlugin();
    return api;
}

bool policyLibraryLoaded() { return loaded; }

void setPolicyComputeThreads(int threads) {
    requestedThreads = threads;
    if (loaded) policyPlugin().setComputeThreads(threads);
}

TrainSummary trainPolicy(const TrainOptions& options) { return policyPlugin().train(options); }

void exportPolicy(const std::filesystem::path& checkpoint, const std::filesystem::path& modelFile) {
    policyPlugin().exportPolicy(checkpoint, modelFile);
}

}  // namespace gantryplan
