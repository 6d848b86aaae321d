#pragma once
// The instance distributions the policy is trained on (docs/policy.md), as the trainer's
// generator: (batch seed, first, count) -> instances first .. first + count - 1 of that batch,
// deterministic by seed and the same whatever range is asked for (a training rank draws its slice).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

using InstanceStream = std::function<std::vector<Instance>(std::uint64_t seed, int first, int count)>;

// The "general" distribution's knobs: frames of every kind and size, open and cluttered.
struct GeneralDistribution {
    int minTasks = 10, maxTasks = 100;  // task count per batch, uniform
    // Share of instances with a workcell family's obstacles (oracle path costs), 0..1; unset: the
    // distribution's own (general 0.3, regions and magazines 0, as they were trained before it applied).
    std::optional<double> clutteredShare;
    double clutteredShareFor(const std::string& distribution) const {
        return clutteredShare.value_or(distribution == "general" ? 0.3 : 0.0);
    }
    int minCapacity = 50, maxCapacity = 150;  // Q per instance, uniform, nails
    // How often a batch is of floor, wall and multi frames (general, regions, magazines): relative
    // weights, >= 0, not all 0. The default draws floor 1/2, wall 1/4, multi 1/4.
    std::vector<double> frameWeights{2, 1, 1};
    // "magazines": how many full magazines a run carries (a region of a cut of that many magazines
    // each), 1..4; its run lengths scale with it.
    int runMagazines = 1;
    void validate() const;  // InputError naming the knob
};

// "paper": the §4.1 rules as given; "broad": Q uniform in 50..150 and standard demands 2..20 nails,
// drawn per instance or per task at random (the paper's §5.1 idea); "cluttered": exact-oracle
// path-cost matrices of random workcells around the paper's frames, the families drawn uniformly
// from `families` (repeats weigh more); "general": per batch a frame kind (floor 1/2, wall 1/4,
// multi 1/4) and a target task count, instances of that kind sized for it (sizeForTaskCount) with
// one count per batch (the policy's batches need one size: walls and tables vary around the
// target, so those with the first frame's count are kept), Q and, for floors, the demand draw as in
// "broad", and a share of them (clutteredShareFor) cluttered by a family from `families`.
// (The kinds' shares are general.frameWeights.)
// "regions": what region decoding (docs/policy.md) hands the policy: per batch a frame kind (as
// "general"), a frame of general.minTasks..maxTasks tasks (at least 40) and a region size of
// 22..40 tasks; per instance its own frame (Q and floor demands as in "general") and that many
// consecutive tasks of its region order (regionOrder) from a random place, with their demands.
// "magazines": as "regions" with runs of 15..50 tasks cut as one magazine of region decoding's cut
// (a frame of 30+ tasks is cut into regions of one magazine each): the run's first and last tasks
// keep 1..all of their nails at random, and Q is the run's nails, so the policy's one tour serves it;
// with general.runMagazines = m > 1 runs of 15m..50m tasks and Q the run's nails over m (rounded
// up), as a cut of m magazines per region hands the policy its regions.
// Both: a share of the frames (clutteredShareFor: none unless set) is a workcell of a family from
// `families` around the frame, its costs the oracle's path costs (about 0.1 s at 200 tasks), and
// its run is cut along those costs, as region decoding cuts a cluttered frame.
// InputError for another name or an empty family list.
InstanceStream trainingDistribution(const std::string& name, const FloorFrameRules& paper,
                                    const std::vector<WorkcellFamily>& families, const GeneralDistribution& general = {});
std::vector<std::string> trainingDistributionNames();
// How many batches a validation set of the distribution is drawn as by default (validationInstances,
// Trainer.h): 10 where each batch is of one frame kind and size (general, regions, magazines), else 1.
int defaultValidationBatches(const std::string& name);
// The streams of a validation set's `batches` batches (validationInstances, Trainer.h). For general,
// regions and magazines, whose batches are each of one frame kind, the kinds are shared out in
// proportion to general.frameWeights (largest remainder; floor, then wall, then multi batches)
// instead of drawn, so a set of a few batches holds every kind its weights ask for; the other
// distributions' batches are all of the distribution. InputError for a bad name or batches < 1.
std::vector<InstanceStream> validationBatchStreams(const std::string& name, const FloorFrameRules& paper,
                                                   const std::vector<WorkcellFamily>& families,
                                                   const GeneralDistribution& general, int batches);

}  // namespace gantryplan
