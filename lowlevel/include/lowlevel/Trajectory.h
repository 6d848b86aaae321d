#pragma once
// A time-parameterised tool-tip trajectory (metres, seconds): a chain of straight rest-to-rest
// moves and dwells. Every move has a trapezoidal (or triangular) speed profile along its own
// direction, scaled so that no axis exceeds its velocity or acceleration limit; stopping at every
// corner keeps the tool exactly on the collision-checked polyline (no corner blending), which is
// what a controller in exact-stop mode (G61) executes.
#include <string>
#include <vector>

#include "core/Point3.h"
#include "lowlevel/AxisLimits.h"

namespace gantryplan {

enum class SegmentKind {
    Travel,    // at travel height between the points above two nodes
    Approach,  // vertical descent to the work point (task or storage)
    Retract,   // vertical ascent back to travel height
    Nail,      // dwell: one nail shot
    Refill,    // dwell at the storage: the magazine is refilled
};
std::string toString(SegmentKind kind);

struct TrajectorySegment {
    SegmentKind kind = SegmentKind::Travel;
    int node = 0;  // 0 = storage, i = task i; for travel the destination node
    int tour = 0;  // 0-based
    Point3 from, to;
    double startTime = 0, duration = 0;   // s
    double peakSpeed = 0, acceleration = 0;  // along the segment: m/s, m/s^2
    double length() const;
    bool isDwell() const { return kind == SegmentKind::Nail || kind == SegmentKind::Refill; }
};

struct TrajectoryState {
    Point3 position, velocity, acceleration;
};

struct TrajectorySample {
    double time = 0;
    Point3 position, velocity, acceleration;
    int segment = 0;            // index into segments()
    bool segmentStart = false;  // the first sample of its segment
};

class Trajectory {
public:
    explicit Trajectory(const Point3& start = {});
    // A straight move to `to`, as fast as the limits and `speedCapMetresPerSecond` allow. A move of
    // zero length adds nothing.
    void appendMove(SegmentKind kind, int node, int tour, const Point3& to, const AxisLimits& limits,
                    double speedCapMetresPerSecond);
    void appendDwell(SegmentKind kind, int node, int tour, double seconds);

    const std::vector<TrajectorySegment>& segments() const { return segments_; }
    const Point3& startPosition() const { return start_; }
    Point3 endPosition() const { return segments_.empty() ? start_ : segments_.back().to; }
    double duration() const;
    double pathLength() const;    // every move, metres
    double travelLength() const;  // travel moves only (what the cost matrix prices), metres

    static TrajectoryState stateAt(const TrajectorySegment& segment, double localTime);
    TrajectoryState stateAt(double time) const;
    // Samples every `dtSeconds` inside each segment, the start of each segment and the final end.
    std::vector<TrajectorySample> sample(double dtSeconds) const;

private:
    Point3 start_;
    std::vector<TrajectorySegment> segments_;
};

}  // namespace gantryplan
