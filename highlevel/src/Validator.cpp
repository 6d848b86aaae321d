#include "gantryplan/highlevel/Validator.h"

#include <sstream>

#include "gantryplan/core/Error.h"

namespace gantryplan {

std::string ValidationReport::summary() const {
    std::string out;
    for (size_t i = 0; i < errors.size(); ++i) out += (i ? "; " : "") + errors[i];
    return out;
}

ValidationReport validateSolution(const Instance& instance, const Solution& solution, bool allowPassThrough) {
    ValidationReport report;
    auto fail = [&report](const std::string& message) {
        if (report.errors.size() < 50) report.errors.push_back(message);
    };
    const int n = instance.numTasks();
    std::vector<long long> received(n + 1, 0);

    if (instance.hasStart() && solution.tours.empty())
        fail("no tour from the start: the first tour brings the tool from where it is to the storage");
    for (size_t k = 0; k < solution.tours.size(); ++k) {
        const bool fromStart = k == 0 && instance.hasStart();
        const int capacity = fromStart ? instance.firstTourCapacity() : instance.capacity();
        const std::string where = "tour " + std::to_string(k + 1);
        const Tour& tour = solution.tours[k];
        long long load = 0;
        int deliveries = 0;
        for (size_t p = 0; p < tour.visits.size(); ++p) {
            const Visit& v = tour.visits[p];
            const std::string at = where + " visit " + std::to_string(p + 1);
            if (v.task == 0) {
                fail(at + " is the depot: tours start and end at the depot implicitly");
                continue;
            }
            if (v.task < 0 || v.task > n) {
                fail(at + " names task " + std::to_string(v.task) + ", outside 1.." + std::to_string(n));
                continue;
            }
            if (v.passThrough) {
                if (!allowPassThrough) fail(at + " passes through task " + std::to_string(v.task) + " without delivering (strict mode)");
                if (v.nails != 0) fail(at + " is a pass-through but delivers " + std::to_string(v.nails) + " nails");
                continue;
            }
            if (v.nails <= 0) {
                fail(at + " delivers " + std::to_string(v.nails) + " nails to task " + std::to_string(v.task) +
                     " (a delivery must be > 0)");
                continue;
            }
            load += v.nails;
            received[v.task] += v.nails;
            ++deliveries;
        }
        if (deliveries == 0 && !fromStart) fail(where + " delivers nothing");
        if (load > capacity)
            fail(where + " carries " + std::to_string(load) + " nails, above the " +
                 (fromStart ? "start's magazine " : "capacity ") + std::to_string(capacity));
    }
    for (int i = 1; i <= n; ++i)
        if (received[i] != instance.demand(i))
            fail("task " + std::to_string(i) + " receives " + std::to_string(received[i]) + " nails, demand is " +
                 std::to_string(instance.demand(i)));
    return report;
}

ValidationReport validateSolution(const LineInstance& instance, const Solution& solution) {
    ValidationReport report;
    auto fail = [&report](const std::string& message) {
        if (report.errors.size() < 50) report.errors.push_back(message);
    };
    std::vector<std::vector<int>> setTimes(static_cast<size_t>(instance.numTasks()) + 1);
    for (int t = 1; t <= instance.numTasks(); ++t) setTimes[static_cast<size_t>(t)].assign(static_cast<size_t>(instance.task(t).nails()), 0);
    if (instance.hasStart() && solution.tours.empty()) fail("no tour from the start: the first tour brings the tool to the storage");
    for (size_t k = 0; k < solution.tours.size(); ++k) {
        const bool fromStart = k == 0 && instance.hasStart();
        const std::string where = "tour " + std::to_string(k + 1);
        long long load = 0;
        for (const Visit& v : solution.tours[k].visits) {
            if (v.passThrough) {
                fail(where + ": a pass-through visit of task " + std::to_string(v.task) + " (lines have none)");
                continue;
            }
            try {
                for (int s : visitStations(instance, v.task, v.station, v.nails, v.reversed)) ++setTimes[static_cast<size_t>(v.task)][static_cast<size_t>(s)];
                load += v.nails;
            } catch (const Error& e) {
                fail(where + ": " + e.what());
            }
        }
        const int capacity = fromStart ? instance.firstTourCapacity() : instance.capacity();
        if (load > capacity) fail(where + " sets " + std::to_string(load) + " nails, more than its magazine's " + std::to_string(capacity));
        if (load == 0 && !fromStart) fail(where + " sets no nail");
    }
    for (int t = 1; t <= instance.numTasks(); ++t)
        for (size_t s = 0; s < setTimes[static_cast<size_t>(t)].size(); ++s)
            if (setTimes[static_cast<size_t>(t)][s] != 1)
                fail("nail " + std::to_string(s) + " of task " + std::to_string(t) + " is set " + std::to_string(setTimes[static_cast<size_t>(t)][s]) + " times");
    return report;
}

}  // namespace gantryplan
