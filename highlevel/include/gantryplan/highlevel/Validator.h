#pragma once
// The independent feasibility check. It shares no bookkeeping with any solver: it recounts
// deliveries from the solution alone. Every solver's output goes through it in tests.
#include <string>
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/LineInstance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

struct ValidationReport {
    std::vector<std::string> errors;  // empty when the solution is feasible
    bool valid() const { return errors.empty(); }
    std::string summary() const;  // all errors joined by "; "
};

// Feasible iff: every visit names a task 1..n; every delivery visit delivers > 0 nails and every
// pass-through delivers 0; every tour delivers something and at most Q nails; every task receives
// exactly its demand; with allowPassThrough false (strict mode), no visit passes through. With a
// start state (StartState.h) the first tour is the one from the start: it must exist (it brings
// the tool back to the storage), carries at most the start's magazine and may deliver nothing.
ValidationReport validateSolution(const Instance& instance, const Solution& solution, bool allowPassThrough = true);

// Nail lines: feasible iff every visit names a task and sets nails of its line (a pass from
// `station` toward one end), no visit passes through, every nail of every line is set exactly once,
// every tour sets something and at most Q nails (the first tour from a start at most the start's
// magazine, and it may set nothing).
ValidationReport validateSolution(const LineInstance& instance, const Solution& solution);

}  // namespace gantryplan
