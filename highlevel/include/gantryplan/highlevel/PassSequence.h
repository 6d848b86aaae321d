#pragma once
// A pass sequence (docs/lines.md "Solvers"): every line of a line instance nailed whole, one after
// the other, each in a direction; the refills cut the stream of nails into tours. Where the
// magazine runs out mid-line the tool refills and continues the line from its next nail. The
// split that places the refills best is exact for a given sequence (a shortest path over the
// cuts, each tour at most Q nails); the search over sequences is the solvers'.
#include <vector>

#include "gantryplan/highlevel/LineInstance.h"
#include "gantryplan/highlevel/Solution.h"

namespace gantryplan {

struct PassStep {
    int task = 1;
    bool reversed = false;  // nailed from its last nail toward its first
    bool operator==(const PassStep& o) const { return task == o.task && reversed == o.reversed; }
};
using PassOrder = std::vector<PassStep>;

// Tasks 1..n in their order, each first nail to last: a file's own order, as written.
PassOrder writtenOrder(const LineInstance& instance);
// The sequence a solution nails in: each task where it is first visited, in that visit's direction.
PassOrder passOrderOf(const LineInstance& instance, const Solution& solution);

// Prices pass sequences of one instance: what a sequence costs with its refills placed best, and
// the solution that is. Keeps the storage's costs to every nail, so a price is one walk of the stream.
class PassPricer {
public:
    explicit PassPricer(const LineInstance& instance);
    const LineInstance& instance() const { return instance_; }
    // The cost of `order` (every task once) with its refills placed best.
    double cost(const PassOrder& order) const;
    Solution split(const PassOrder& order) const;
    // The refills a machine that does not plan them makes: only when the magazine is empty.
    Solution splitWhenEmpty(const PassOrder& order) const;

private:
    struct Stream {
        std::vector<int> task, station;
        std::vector<char> reversed;
        std::vector<double> along;    // metres from the stream's first nail, through every nail before
        std::vector<double> in, out;  // from / to the storage
        std::vector<int> stepStart;   // the stream index of each step's first nail
    };
    struct Dp {
        std::vector<double> best, key;
        std::vector<int> window;
    };
    // The stream of `order`, from step `fromStep` on (`s` holds the steps before it already).
    void fill(const PassOrder& order, Stream& s, size_t fromStep = 0) const;
    Stream stream(const PassOrder& order) const {
        Stream s;
        fill(order, s);
        return s;
    }
    double run(const Stream& s, Dp& dp, int fromNail, std::vector<int>* cutFrom, std::vector<char>* viaStorage) const;
    void requireEveryTaskOnce(const PassOrder& order, size_t from) const;  // InputError otherwise
    Solution tours(const Stream& s, const std::vector<int>& cuts, bool emptyFirstTour) const;

    const LineInstance& instance_;
    std::vector<std::vector<double>> in_, out_, fromStart_;  // by task (1..n) and station
    // cost()'s last sequence, its stream and shortest paths (a pricer serves one thread).
    mutable PassOrder cached_;
    mutable Stream scratch_;
    mutable Dp dp_;
    mutable std::vector<unsigned> mark_;  // requireEveryTaskOnce's marks, by task
    mutable unsigned stamp_ = 0;
};

}  // namespace gantryplan
