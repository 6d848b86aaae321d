#include "gantryplan/costmap/RandomTasks.h"

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/costmap/OracleCostBuilder.h"

namespace gantryplan {

Workcell withRandomReachableTasks(Workcell w, int count, std::uint64_t seed) {
    if (count < 1) throw InputError("the number of random tasks must be at least 1");
    Rng rng(seed, 0x7A5C);
    w.tasks.clear();
    w.name += "-" + std::to_string(count) + "tasks";
    const OracleCostBuilder oracle;
    // Every draw is a full oracle build: bound the attempts so a workcell with no free space ends.
    const long long maxDraws = 1000LL * count;
    for (long long draw = 0; static_cast<int>(w.tasks.size()) < count; ++draw) {
        if (draw >= maxDraws)
            throw InfeasibleError(w.describe() + ": found only " + std::to_string(w.tasks.size()) + " reachable task points in " +
                                  std::to_string(maxDraws) + " draws");
        const WorkcellTask t{{rng.uniformReal(w.workspaceMin.x + 0.1, w.workspaceMax.x - 0.1),
                              rng.uniformReal(w.workspaceMin.y + 0.1, w.workspaceMax.y - 0.1), w.storage.z},
                             rng.uniformInt(5, 11)};
        Workcell probe = w;
        probe.tasks = {t};
        try {
            oracle.build(probe, {});
        } catch (const InputError&) {
            continue;  // in collision or unreachable: draw again
        }
        w.tasks.push_back(t);
    }
    return w;
}

}  // namespace gantryplan
