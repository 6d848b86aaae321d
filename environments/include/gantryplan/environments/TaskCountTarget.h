#pragma once
// Frame sizes by task count: the size options of a frame kind that bring its connection count
// nearest a target, for sweeps over problem size (docs/generator.md, "--tasks").
#include <string>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FrameGenerator.h"

namespace gantryplan {

struct SizedFrameRules {
    FrameRules rules;         // `base` with the size options set
    double meanTasks = 0;     // over the calibration draws
    std::string description;  // the chosen options, e.g. "joists 25, blocking rows 1"
};

// Floor: joists 5..40 and blocking rows 0..3 (fewest rows first). Wall: a fixed length 2.4..15 m
// in 0.1 m steps with one opening per full 3 m (as many as fit), and noggin rows 0..3 (fewest first).
// Multi: `base`'s frame count if fixed, else 2..4 (one per ~50 tasks), each frame sized for its
// share. Every other option stays as in `base`. The count of a floor frame is exact; walls vary
// with their openings around the mean. Throws InputError for a target outside 1..1000.
SizedFrameRules sizeForTaskCount(const FrameRules& base, int tasks);

}  // namespace gantryplan
