#include "TeacherActions.h"

#include <algorithm>
#include <limits>

#include "gantryplan/core/Error.h"

namespace gantryplan::policy {

std::vector<int64_t> teacherActions(const Instance& instance, const Solution& teacher, bool reversed) {
    if (instance.hasStart()) throw InputError(instance.name() + ": imitation trains on frames that begin at the storage");
    const int n = instance.numTasks();
    std::vector<int> owed(static_cast<size_t>(n) + 1, 0);
    for (int i = 1; i <= n; ++i) owed[static_cast<size_t>(i)] = instance.demand(i);
    int magazine = instance.capacity(), current = 0;
    long long left = instance.totalDemand();
    std::vector<int64_t> actions;
    auto refill = [&] {
        actions.push_back(0);
        magazine = instance.capacity();
        current = 0;
    };
    auto visit = [&](int node) {
        if (owed[static_cast<size_t>(node)] <= 0) return;
        if (magazine <= 0) refill();
        const int nails = std::min(owed[static_cast<size_t>(node)], magazine);
        owed[static_cast<size_t>(node)] -= nails;
        magazine -= nails;
        left -= nails;
        current = node;
        actions.push_back(node);
    };
    // The teacher's own account of what each task still owes: a visit that leaves nails owed is a
    // split, which the environment (delivering all it can) takes only as a tour's last visit.
    std::vector<int> teacherOwed = owed;
    for (const Tour& tour : teacher.tours) {
        const size_t count = tour.visits.size();
        double splitsFromEnd = 0, splitsFromStart = 0;
        bool split = false;
        for (size_t k = 0; k < count; ++k) {
            const Visit& v = tour.visits[k];
            if (v.passThrough || v.task < 1 || v.task > n) continue;
            int& left = teacherOwed[static_cast<size_t>(v.task)];
            if (v.nails < left)
                split = true, splitsFromEnd += static_cast<double>(count - 1 - k), splitsFromStart += static_cast<double>(k);
            left -= std::min(left, v.nails);
        }
        // A tour with splits is driven the way that brings them last; the others as asked.
        const bool backward = split ? splitsFromStart < splitsFromEnd : reversed;
        for (size_t k = 0; k < count; ++k) {
            const Visit& v = tour.visits[backward ? count - 1 - k : k];
            if (!v.passThrough && v.task >= 1 && v.task <= n) visit(v.task);
        }
        // The tour ends at the storage; a refill right after a refill is not a step while work remains.
        if (current != 0 && left > 0) refill();
    }
    while (left > 0) {
        int nearest = 0;
        double best = std::numeric_limits<double>::infinity();
        for (int i = 1; i <= n; ++i)
            if (owed[static_cast<size_t>(i)] > 0 && instance.cost(current, i) < best)
                best = instance.cost(current, i), nearest = i;
        visit(nearest);
    }
    if (current != 0) actions.push_back(0);
    return actions;
}

}  // namespace gantryplan::policy
