// The policy's decode plans (docs/policy.md "The decode plan"): which readings a frame gets under
// a solver's rules. Why each rule exists, with its measurements: docs/experiments/policy-decoding.md.
#include "gantryplan/highlevel/policy/DecodePlan.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace gantryplan {

int policyNodes(const Instance& instance) { return instance.numNodes() + (instance.hasStart() ? 1 : 0); }

bool decodesInRegions(const Instance& instance, int regionsFromTasks) {
    return regionsFromTasks > 0 && instance.hasCoordinates() && instance.numTasks() >= regionsFromTasks;
}

bool policyReadsTurned(const Instance& instance) {
    if (!instance.hasCoordinates()) return false;
    std::set<long long> xs, ys;
    for (int i = 1; i <= instance.numTasks(); ++i) {
        xs.insert(std::llround(instance.coordinates()[static_cast<size_t>(i)].x * 1000.0));
        ys.insert(std::llround(instance.coordinates()[static_cast<size_t>(i)].y * 1000.0));
    }
    // Clearly fewer: a quarter more distinct y than x and at least two, so that scattered points
    // whose millimetres happen to coincide once are read as given.
    return ys.size() >= xs.size() + std::max<size_t>(2, (xs.size() + 3) / 4);
}

namespace {
// The plan of a frame already in the models' orientation.
DecodePlan planOriented(const Instance& frame, const DecodeOptions& rules, int regionModels) {
    DecodePlan plan;
    plan.frameNodes = policyNodes(frame);
    plan.multiStart = rules.multiStart;
    plan.samples = rules.samples;
    // Frames decoded whole read under wholeFrameAugmentations symmetries from their size or their
    // path costs on (and so are the regions of a frame decoded both ways).
    const bool readWholeMore = rules.wholeFrameAugmentations > 0 && (frame.numTasks() >= rules.wholeFrameAugmentationsFromTasks ||
                                                                     !frame.isEuclideanFromCoordinates());
    const DecodeReading whole{DecodeReading::Kind::Whole,
                              0,
                              {},
                              {0},
                              readWholeMore ? rules.wholeFrameAugmentations : rules.augmentations,
                              rules.maxStarts,
                              false};
    const bool alone = decodesInRegions(frame, rules.regionsFromTasks);
    const bool both = !alone && rules.regionsFromTasks > 0 && rules.regionsBelowToo && frame.hasCoordinates();
    if (!alone && !both) {
        plan.readings.push_back(whole);
        return plan;
    }
    if (both) plan.readings.push_back(whole);
    // Path-cost frames decoded in regions alone, read fully (DecodeOptions::pathCostFramesReadFully).
    const bool readFully = rules.pathCostFramesReadFully && alone && !frame.isEuclideanFromCoordinates();
    int symmetries = rules.regionAugmentations > 0 && alone ? rules.regionAugmentations : rules.augmentations;
    if ((both && readWholeMore) || (readFully && rules.wholeFrameAugmentations > 0)) symmetries = rules.wholeFrameAugmentations;

    // One magazine per region (a frame of one magazine is one region, still the region models');
    // further cuts only for frames decoded in regions alone (smaller ones are also decoded whole).
    const int magazines = std::max(1, frame.minimumTours());
    std::vector<std::vector<int>> orders = regionOrders(frame, alone ? std::max(1, rules.cuts) : 1);
    const size_t tourOrders = orders.size();
    const int stripsFrom = readFully ? rules.regionsFromTasks : rules.stripCutsFromTasks;
    if (alone && magazines > 1 && stripsFrom > 0 && frame.numTasks() >= stripsFrom)
        for (std::vector<int>& order : stripOrders(frame)) orders.push_back(std::move(order));
    size_t regionCount = 0;
    for (size_t k = 0; k < orders.size(); ++k) {
        DecodeReading cut;
        const bool strip = k >= tourOrders;
        cut.kind = strip ? DecodeReading::Kind::StripCut : DecodeReading::Kind::TourCut;
        cut.order = static_cast<int>(strip ? k - tourOrders : k);
        cut.regions = cutRegions(frame, magazines, orders[k]);
        regionCount += cut.regions.size();
        // The first cut by every region model that takes the frame (regionModelsBelow bounds a
        // frame also decoded whole), further cuts by furtherCutModels, strip cuts by stripCutModels;
        // a frame read fully by every one.
        auto within = [](int bound, int m) { return bound <= 0 || m < bound; };
        for (int m = 0; m < regionModels; ++m) {
            const bool takesFurther = within(rules.furtherCutModels, m);
            const bool bounded = (k == 0 || takesFurther) && (!strip || (takesFurther && within(rules.stripCutModels, m)));
            if ((alone || within(rules.regionModelsBelow, m)) && (bounded || readFully)) cut.models.push_back(m);
        }
        cut.symmetries = symmetries;
        cut.maxStarts = cut.regions.size() > 1 && rules.regionMaxStarts > 0 ? rules.regionMaxStarts : rules.maxStarts;
        plan.readings.push_back(std::move(cut));
    }
    // A frame decoded in regions alone: its regions padded to their largest, one batch per model.
    // Not in multistart, whose regions' start sets differ anyway (each would be padded alone).
    const bool padded = rules.padRegions && !rules.multiStart && alone && regionCount > 1;
    for (DecodeReading& r : plan.readings) r.padded = padded && r.kind != DecodeReading::Kind::Whole;
    return plan;
}
}  // namespace

DecodePlan planDecode(const Instance& instance, const DecodeOptions& rules, int regionModels) {
    const int models = std::max(1, regionModels);
    if (rules.turnRowsAlongX && policyReadsTurned(instance)) {
        DecodePlan plan = planOriented(instance.withAxesSwapped(), rules, models);
        plan.turned = true;
        return plan;
    }
    return planOriented(instance, rules, models);
}

double DecodePlan::estimatedSeconds() const {
    // Calibrated on the project's 2-core machine so that the estimate bounds the shipped decode's
    // wall time at 40-200 tasks (docs/policy.md "The decode plan"); stacked models and large
    // batches make a row cheaper than its share, so it is loose where many are read.
    constexpr double kSecondsPerRowNode2 = 1e-6;
    double seconds = 0;
    for (const DecodeReading& r : readings) {
        std::vector<int> nodes;  // of each decoded instance: the frame, or each region (padded: the largest)
        if (r.kind == DecodeReading::Kind::Whole) nodes.push_back(frameNodes);
        for (const Region& region : r.regions)
            nodes.push_back(static_cast<int>(region.tasks.size()) + 1 + (region.continuesStart ? 1 : 0));
        if (r.padded && !nodes.empty()) std::fill(nodes.begin(), nodes.end(), *std::max_element(nodes.begin(), nodes.end()));
        for (const int n : nodes) {
            const int starts = multiStart ? (r.maxStarts > 0 ? std::min(r.maxStarts, n - 1) : n - 1) : 0;
            const double rows = static_cast<double>(r.symmetries) * (1 + starts + samples);
            seconds += kSecondsPerRowNode2 * static_cast<double>(r.models.size()) * (rows + 1) * n * n;
        }
    }
    return seconds;
}

std::string DecodePlan::describe() const {
    std::ostringstream os;
    os << (turned ? "read turned a quarter (rows along y); " : "") << "each reading "
       << (samples > 0  ? "greedy and " + std::to_string(samples) + " top-p samples a symmetry"
           : multiStart ? "greedy from every start (multistart)"
                        : "greedy")
       << ", the shortest plan kept\n";
    for (const DecodeReading& r : readings) {
        os << "  ";
        if (r.kind == DecodeReading::Kind::Whole)
            os << "the whole frame by the frame model";
        else {
            os << (r.kind == DecodeReading::Kind::TourCut ? "cut " + std::to_string(r.order + 1) + " of the closed tour"
                                                          : "strip cut " + std::to_string(r.order + 1))
               << ": " << r.regions.size() << (r.regions.size() == 1 ? " region" : " regions") << " by region model"
               << (r.models.size() == 1 ? " " : "s ");
            for (size_t m = 0; m < r.models.size(); ++m) os << (m ? ", " : "") << r.models[m] + 1;
        }
        os << " under " << r.symmetries << (r.symmetries == 1 ? " symmetry" : " symmetries");
        if (multiStart)
            os << ", " << (r.maxStarts > 0 ? "up to " + std::to_string(r.maxStarts) : std::string("all")) << " starts";
        if (r.padded) os << ", padded to the largest region";
        os << "\n";
    }
    return os.str();
}

}  // namespace gantryplan
