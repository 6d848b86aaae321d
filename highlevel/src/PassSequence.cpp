#include "gantryplan/highlevel/PassSequence.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gantryplan/core/Error.h"

namespace gantryplan {

PassOrder writtenOrder(const LineInstance& instance) {
    PassOrder order;
    for (int t = 1; t <= instance.numTasks(); ++t) order.push_back({t, false});
    return order;
}

PassOrder passOrderOf(const LineInstance& instance, const Solution& solution) {
    std::vector<char> seen(static_cast<size_t>(instance.numTasks()) + 1, 0);
    PassOrder order;
    for (const Tour& tour : solution.tours)
        for (const Visit& v : tour.visits) {
            if (v.task < 1 || v.task > instance.numTasks()) throw InputError("a visit names task " + std::to_string(v.task));
            if (seen[static_cast<size_t>(v.task)]++) continue;
            // A visit from the last nail toward the first, or one that starts past the first nail
            // going forward only because it continues: its direction is the line's.
            order.push_back({v.task, v.reversed});
        }
    for (int t = 1; t <= instance.numTasks(); ++t)
        if (!seen[static_cast<size_t>(t)]) order.push_back({t, false});
    return order;
}

PassPricer::PassPricer(const LineInstance& in) : instance_(in) {
    const size_t n = static_cast<size_t>(in.numTasks());
    in_.resize(n + 1), out_.resize(n + 1);
    if (in.hasStart()) fromStart_.resize(n + 1);
    for (int t = 1; t <= in.numTasks(); ++t) {
        for (int s = 0; s < in.task(t).nails(); ++s) {
            in_[static_cast<size_t>(t)].push_back(in.travel(LinePlace::storage(), {t, s}));
            out_[static_cast<size_t>(t)].push_back(in.travel({t, s}, LinePlace::storage()));
            if (in.hasStart()) fromStart_[static_cast<size_t>(t)].push_back(in.travel(LinePlace::start(), {t, s}));
        }
    }
}

// Steps from `from` on name each task once that the steps before them do not (those agree with
// the last sequence priced when `from` > 0): the work is the changed steps'.
void PassPricer::requireEveryTaskOnce(const PassOrder& order, size_t from) const {
    if (static_cast<int>(order.size()) != instance_.numTasks()) throw InputError("a pass sequence must name every task once");
    stamp_ += 2;
    if (mark_.size() != static_cast<size_t>(instance_.numTasks()) + 1) mark_.assign(static_cast<size_t>(instance_.numTasks()) + 1, 0);
    // Owed: the tasks of the old steps from `from` on (every task when nothing is kept).
    if (from == 0)
        for (int t = 1; t <= instance_.numTasks(); ++t) mark_[static_cast<size_t>(t)] = stamp_;
    else
        for (size_t k = from; k < cached_.size(); ++k) mark_[static_cast<size_t>(cached_[k].task)] = stamp_;
    for (size_t k = from; k < order.size(); ++k) {
        const int t = order[k].task;
        if (t < 1 || t > instance_.numTasks() || mark_[static_cast<size_t>(t)] != stamp_)
            throw InputError("a pass sequence must name every task once (step " + std::to_string(k + 1) + " names task " + std::to_string(t) + ")");
        mark_[static_cast<size_t>(t)] = stamp_ + 1;
    }
}

void PassPricer::fill(const PassOrder& order, Stream& s, size_t fromStep) const {
    if (static_cast<int>(order.size()) != instance_.numTasks()) throw InputError("a pass sequence must name every task once");
    const size_t keep = fromStep == 0 ? 0 : static_cast<size_t>(s.stepStart[fromStep]);
    s.task.resize(keep), s.station.resize(keep), s.along.resize(keep), s.reversed.resize(keep), s.in.resize(keep), s.out.resize(keep);
    s.stepStart.resize(fromStep);
    double along = keep ? s.along.back() : 0.0;
    for (size_t k = fromStep; k < order.size(); ++k) {
        const PassStep& step = order[k];
        if (step.task < 1 || step.task > instance_.numTasks()) throw InputError("a pass sequence names task " + std::to_string(step.task));
        s.stepStart.push_back(static_cast<int>(s.task.size()));
        const LineTask& l = instance_.task(step.task);
        const std::vector<double>& in = in_[static_cast<size_t>(step.task)];
        const std::vector<double>& out = out_[static_cast<size_t>(step.task)];
        const int m = l.nails();
        for (int n = 0; n < m; ++n) {
            const int station = step.reversed ? m - 1 - n : n;
            if (!s.task.empty()) {
                along += n == 0 ? instance_.travel({s.task.back(), s.station.back()}, {step.task, station})
                                : std::abs(l.offsets[static_cast<size_t>(station)] - l.offsets[static_cast<size_t>(s.station.back())]);
            }
            s.task.push_back(step.task);
            s.reversed.push_back(step.reversed);
            s.station.push_back(station);
            s.along.push_back(along);
            s.in.push_back(in[static_cast<size_t>(station)]);
            s.out.push_back(out[static_cast<size_t>(station)]);
        }
    }
}

// best[j]: the cheapest way to set the stream's first j nails and be back at the storage. A tour
// sets nails [i, j): best[i] + storage -> nail i + along(i .. j-1) + nail j-1 -> storage, j - i <= Q.
// The window minimum of best[i] + in(i) - along(i) is a monotone deque; the first tour from a
// start (at most its magazine, or nothing and a full magazine after a refill) is priced apart.
// best[0..fromNail] and key[0..fromNail-1] are those of a stream that agrees with `s` that far.
double PassPricer::run(const Stream& s, Dp& dp, int fromNail, std::vector<int>* cutFrom, std::vector<char>* viaStorage) const {
    const int N = static_cast<int>(s.task.size());
    const int Q = instance_.capacity();
    const bool start = instance_.hasStart();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double>& best = dp.best;
    std::vector<double>& key = dp.key;
    best.resize(static_cast<size_t>(N) + 1, inf);
    key.resize(static_cast<size_t>(N) + 1, inf);
    if (fromNail == 0) best[0] = 0;
    if (cutFrom) cutFrom->assign(static_cast<size_t>(N) + 1, -1);
    if (viaStorage) viaStorage->assign(static_cast<size_t>(N) + 1, 0);
    // The monotone deque of candidate cuts, as a slice [head, tail) of dp.window, rebuilt over the
    // window that ends where the stream changes.
    std::vector<int>& window = dp.window;
    window.resize(static_cast<size_t>(N) + 1);
    size_t head = 0, tail = 0;
    const int firstWindowed = start ? 1 : 0;
    for (int i = std::max(firstWindowed, fromNail - Q); i < fromNail; ++i) {
        while (tail > head && key[static_cast<size_t>(window[tail - 1])] >= key[static_cast<size_t>(i)]) --tail;
        window[tail++] = i;
    }
    double firstViaStorage = inf, firstDirect = inf;
    if (start) {
        firstDirect = fromStart_[static_cast<size_t>(s.task[0])][static_cast<size_t>(s.station[0])];
        firstViaStorage = instance_.startCost(0) + s.in[0];
    }
    for (int j = fromNail + 1; j <= N; ++j) {
        const int i = j - 1;
        if (i >= firstWindowed) {
            key[static_cast<size_t>(i)] = best[static_cast<size_t>(i)] + s.in[static_cast<size_t>(i)] - s.along[static_cast<size_t>(i)];
            while (tail > head && key[static_cast<size_t>(window[tail - 1])] >= key[static_cast<size_t>(i)]) --tail;
            window[tail++] = i;
        }
        while (tail > head && window[head] < j - Q) ++head;
        double value = tail > head ? key[static_cast<size_t>(window[head])] : inf;
        int from = tail > head ? window[head] : -1;
        bool via = false;
        if (start) {
            const double direct = j <= instance_.firstTourCapacity() ? firstDirect : inf;
            const double viaS = j <= Q ? firstViaStorage : inf;
            const double first = std::min(direct, viaS);
            if (first < value) value = first, from = 0, via = viaS < direct;
        }
        best[static_cast<size_t>(j)] = from < 0 ? inf : value + s.along[static_cast<size_t>(i)] + s.out[static_cast<size_t>(i)];
        if (cutFrom) (*cutFrom)[static_cast<size_t>(j)] = from;
        if (viaStorage) (*viaStorage)[static_cast<size_t>(j)] = from == 0 && via;
    }
    return best[static_cast<size_t>(N)];
}

// The stream and the shortest paths of the last sequence priced are kept: a sequence that starts
// like it (a move changes a run of lines) is priced from its first changed line on.
double PassPricer::cost(const PassOrder& order) const {
    size_t same = 0;
    if (cached_.size() == order.size())
        while (same < order.size() && order[same] == cached_[same]) ++same;
    if (same == order.size() && !order.empty()) return dp_.best.back();
    requireEveryTaskOnce(order, same);
    cached_.clear();  // until the stream and the shortest paths are those of `order`
    fill(order, scratch_, same);
    const double c = run(scratch_, dp_, same == 0 ? 0 : scratch_.stepStart[same], nullptr, nullptr);
    cached_ = order;
    return c;
}

Solution PassPricer::tours(const Stream& s, const std::vector<int>& cuts, bool emptyFirstTour) const {
    Solution solution;
    if (emptyFirstTour) solution.tours.emplace_back();
    for (size_t c = 0; c + 1 < cuts.size(); ++c) {
        Tour tour;
        for (int k = cuts[c]; k < cuts[c + 1]; ++k) {
            const int t = s.task[static_cast<size_t>(k)], st = s.station[static_cast<size_t>(k)];
            if (!tour.visits.empty() && tour.visits.back().task == t && k > cuts[c]) {
                ++tour.visits.back().nails;
                continue;
            }
            const bool reversed = s.reversed[static_cast<size_t>(k)];
            tour.visits.push_back(Visit::pass(t, 1, st, reversed));
        }
        solution.tours.push_back(std::move(tour));
    }
    return solution;
}

Solution PassPricer::split(const PassOrder& order) const {
    requireEveryTaskOnce(order, 0);
    const Stream s = stream(order);
    std::vector<int> from;
    std::vector<char> via;
    Dp dp;
    if (!(run(s, dp, 0, &from, &via) < std::numeric_limits<double>::infinity())) throw InternalError("no split of a pass sequence");
    std::vector<int> cuts;
    for (int j = static_cast<int>(s.task.size()); j > 0; j = from[static_cast<size_t>(j)]) cuts.push_back(j);
    cuts.push_back(0);
    std::reverse(cuts.begin(), cuts.end());
    const bool emptyFirst = instance_.hasStart() && via[static_cast<size_t>(cuts[1])];
    return tours(s, cuts, emptyFirst);
}

Solution PassPricer::splitWhenEmpty(const PassOrder& order) const {
    requireEveryTaskOnce(order, 0);
    const Stream s = stream(order);
    const int N = static_cast<int>(s.task.size());
    std::vector<int> cuts{0};
    bool emptyFirst = false;
    int next = instance_.firstTourCapacity();
    if (instance_.hasStart() && next == 0) emptyFirst = true, next = instance_.capacity();
    while (next < N) cuts.push_back(next), next += instance_.capacity();
    cuts.push_back(N);
    return tours(s, cuts, emptyFirst);
}

}  // namespace gantryplan
