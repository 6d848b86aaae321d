#pragma once
// What a policy solver decodes for one instance, as data (docs/policy.md "The decode plan"): the
// frame read whole and/or cut into regions of one magazine, each reading by which models under
// how many symmetries. Planned without torch from the solver's rules (DecodeOptions); the policy
// library runs the plans of a batch together (TorchPolicySolver), `gantryplan solve --explain`
// prints one.
#include <string>
#include <vector>

#include "gantryplan/highlevel/Instance.h"
#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/highlevel/policy/PolicyConfig.h"

namespace gantryplan {

// One reading of a frame: the frame itself, or the regions of one cut, each decoded by every model
// named and the shortest tours kept per region.
struct DecodeReading {
    enum class Kind { Whole, TourCut, StripCut };
    Kind kind = Kind::Whole;
    int order = 0;                // TourCut: which rotation of the closed tour (0: regionOrder's); StripCut: which strip order
    std::vector<Region> regions;  // the cut's regions, empty for Whole
    // Whole: {0}, the frame model; a cut: indices into the solver's region models.
    std::vector<int> models;
    int symmetries = 1;   // read under this many of the 8 symmetries (as given, mirrored in x, ...)
    int maxStarts = 0;    // multistart: rollouts from at most this many start tasks per frame or region (0 = all)
    bool padded = false;  // the regions decode padded to the frame's largest, one batch per model
};

struct DecodePlan {
    bool turned = false;  // read with x and y swapped (policyReadsTurned); the readings' regions are of the turned frame
    bool multiStart = false;
    int samples = 0;                      // top-p samples per symmetry besides the greedy rollout
    int frameNodes = 0;                   // the nodes the frame's whole reading reads (policyNodes)
    std::vector<DecodeReading> readings;  // the shortest plan of all is kept, the earliest on a tie
    // An upper bound on the seconds it decodes on one thread: every rollout row costs about
    // nodes^2 steps, a reading's first row about twice the others (docs/policy.md "The decode plan").
    double estimatedSeconds() const;
    // One line per reading, e.g. "cut 2 of the closed tour: 6 regions by region models 1, 2 under 2 symmetries".
    std::string describe() const;
};

// The plan of `instance` under `rules` for a solver with `regionModels` region models (at least
// one: a solver given none decodes regions with its frame model).
DecodePlan planDecode(const Instance& instance, const DecodeOptions& rules, int regionModels);

// Whether the policy solvers read `instance` turned a quarter (x and y swapped, a reflection that
// keeps the matrix and every plan): when its tasks line up along y rather than x, i.e. they take
// clearly fewer distinct x than y coordinates (to the millimetre; a quarter fewer and at least two).
// A region is read as its frame is. Framing connections lie in rows along
// plates and headers, and every frame the shipped models were trained on has its rows along x:
// read as given, the same frames laid along y got plans 6-43 % longer (docs/policy.md, "The decode plan").
bool policyReadsTurned(const Instance& instance);

// Whether the policy solvers decode `instance` one magazine per region under `regionsFromTasks`
// (coordinates, that many tasks or more) rather than whole.
bool decodesInRegions(const Instance& instance, int regionsFromTasks);

// The nodes a policy reads of `instance`: its nodes and, from a start state, the start.
int policyNodes(const Instance& instance);

}  // namespace gantryplan
