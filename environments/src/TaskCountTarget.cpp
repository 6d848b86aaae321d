#include "gantryplan/environments/TaskCountTarget.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
// Calibration panels come from their own streams: the sizes a target picks do not depend on the
// seed of the batch they are used for.
constexpr std::uint64_t kCalibrationSeed = 0x7A5C0C0417ULL;
constexpr int kCalibrationDraws = 8;

double meanTasks(const std::function<Frame(Rng&)>& panel) {
    double total = 0;
    for (int k = 0; k < kCalibrationDraws; ++k) {
        Rng rng(kCalibrationSeed, static_cast<std::uint64_t>(k));
        total += static_cast<double>(panel(rng).tasks.size());
    }
    return total / kCalibrationDraws;
}

bool closeEnough(double mean, int target) { return std::fabs(mean - target) <= std::max(1.0, 0.03 * target); }

struct Pick {
    double mean = -1e9;
    bool better(double candidate, int target) const { return std::fabs(candidate - target) < std::fabs(mean - target) - 1e-9; }
};

FloorFrameRules sizeFloor(FloorFrameRules floor, int target, double& mean, std::string& description) {
    Pick best;
    FloorFrameRules chosen = floor;
    for (int rows = 0; rows <= 3; ++rows) {
        Pick bestOfRows;
        FloorFrameRules chosenOfRows = floor;
        for (int joists = 5; joists <= 40; ++joists) {
            FloorFrameRules r = floor;
            r.crossJoists = joists;
            r.blockingRows = rows;
            const FloorFrameGenerator generator(r);
            const double m = meanTasks([&](Rng& rng) { return generator.panel(rng); });
            if (bestOfRows.better(m, target)) bestOfRows.mean = m, chosenOfRows = r;
        }
        if (best.better(bestOfRows.mean, target)) best = bestOfRows, chosen = chosenOfRows;
        if (closeEnough(bestOfRows.mean, target)) break;
    }
    mean = best.mean;
    description = "joists " + std::to_string(chosen.crossJoists) + ", blocking rows " + std::to_string(chosen.blockingRows);
    return chosen;
}

WallFrameRules sizeWall(WallFrameRules wall, int target, double& mean, std::string& description) {
    Pick best;
    WallFrameRules chosen = wall;
    for (int rows = 0; rows <= 3; ++rows) {
        Pick bestOfRows;
        WallFrameRules chosenOfRows = wall;
        for (int step = 24; step <= 150; ++step) {
            WallFrameRules r = wall;
            r.lengthMin = r.lengthMax = step / 10.0;
            r.nogginRows = rows;
            r.openings = static_cast<int>(std::floor(r.lengthMin / 3.0 + 1e-9));
            while (r.openings > 0 && r.shortestLengthForOpenings() > r.lengthMin) --r.openings;
            try {
                r.validate();
            } catch (const InputError&) {
                continue;  // e.g. too low a wall for its openings: not a candidate
            }
            const WallFrameGenerator generator(r);
            const double m = meanTasks([&](Rng& rng) { return generator.panel(rng); });
            if (bestOfRows.better(m, target)) bestOfRows.mean = m, chosenOfRows = r;
        }
        if (best.better(bestOfRows.mean, target)) best = bestOfRows, chosen = chosenOfRows;
        if (closeEnough(bestOfRows.mean, target)) break;
    }
    mean = best.mean;
    std::ostringstream os;
    os << "wall length " << chosen.lengthMin << " m, openings " << chosen.openings << ", noggin rows " << chosen.nogginRows;
    description = os.str();
    return chosen;
}
}  // namespace

SizedFrameRules sizeForTaskCount(const FrameRules& base, int tasks) {
    if (tasks < 1 || tasks > 1000) throw InputError("task target (--tasks) must be 1..1000, got " + std::to_string(tasks));
    SizedFrameRules out{base, 0.0, ""};
    switch (base.kind) {
        case FrameKind::Floor:
            out.rules.floor = sizeFloor(base.floor, tasks, out.meanTasks, out.description);
            break;
        case FrameKind::Wall:
            out.rules.wall = sizeWall(base.wall, tasks, out.meanTasks, out.description);
            break;
        case FrameKind::Multi: {
            const MultiFrameRules& m = base.multi;
            const int frames = m.framesMin == m.framesMax ? m.framesMin
                                                          : std::clamp(static_cast<int>(std::lround(tasks / 50.0)), 2, 4);
            const int share = std::max(1, static_cast<int>(std::lround(static_cast<double>(tasks) / frames)));
            double floorMean = 0, wallMean = 0;
            std::string floorText, wallText;
            out.rules.multi.framesMin = out.rules.multi.framesMax = frames;
            if (m.kinds != MultiFrameKinds::Wall) out.rules.floor = sizeFloor(base.floor, share, floorMean, floorText);
            if (m.kinds != MultiFrameKinds::Floor) out.rules.wall = sizeWall(base.wall, share, wallMean, wallText);
            const double perFrame = m.kinds == MultiFrameKinds::Floor ? floorMean
                                    : m.kinds == MultiFrameKinds::Wall ? wallMean
                                                                       : 0.5 * (floorMean + wallMean);
            out.meanTasks = frames * perFrame;
            out.description = std::to_string(frames) + " frames" + (floorText.empty() ? "" : "; floor: " + floorText) +
                              (wallText.empty() ? "" : "; wall: " + wallText);
            break;
        }
    }
    out.rules.validate();
    return out;
}

}  // namespace gantryplan
