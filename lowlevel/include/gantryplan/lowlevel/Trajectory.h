#pragma once
// A time-parameterised tool-tip trajectory (metres, seconds): a chain of straight rest-to-rest
// moves and dwells. Every move has a trapezoidal (or triangular) speed profile along its own
// direction, scaled so that no axis exceeds its velocity or acceleration limit; stopping at every
// corner keeps the tool exactly on the collision-checked polyline (no corner blending), which is
// what a controller in exact-stop mode (G61) executes. A continued plan's trajectory may begin
// with the tool moving: its first segment then starts at that speed (a halt, below). Moves may
// instead be blended (appendBlendedMove): pieces of constant acceleration that pass corners
// without stopping, within a stated tolerance of the checked polyline (lowlevel/BlendedMove.h).
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/core/Point3.h"
#include "gantryplan/lowlevel/AxisLimits.h"
#include "gantryplan/lowlevel/BlendedMove.h"

namespace gantryplan {

enum class SegmentKind {
    Travel,    // at travel height between the points above two nodes
    Approach,  // vertical descent to the work point (task or storage)
    Retract,   // vertical ascent back to travel height
    Nail,      // dwell: one nail shot
    Refill,    // dwell at the storage: the magazine is refilled
    Halt,      // a continued plan's first move: the move under way brought to rest (finished, or braked)
    Pass,      // along a nail line at its nails' height: between two shots, or to and from the line's end
};
enum class SegmentProfile {
    Trapezoid,             // straight, speed up - cruise - brake along the segment (from rest but for a halt)
    ConstantAcceleration,  // a piece of a blended move: p(t) = from + startVelocity t + acceleration t^2 / 2
};
std::string toString(SegmentKind kind);

struct TrajectorySegment {
    SegmentKind kind = SegmentKind::Travel;
    int node = 0;   // 0 = storage, i = task i; for travel the destination node
    int tour = 0;   // 0-based
    int stop = -1;  // the tour's stop (0-based visit) it serves; -1: the storage's part of the tour
    Point3 from, to;
    double startTime = 0, duration = 0;      // s
    double peakSpeed = 0, acceleration = 0;  // along the segment: m/s, m/s^2
    double entrySpeed = 0;                   // m/s along the segment at its start: 0 except for a halt
    SegmentProfile profile = SegmentProfile::Trapezoid;
    Point3 startVelocity, constantAcceleration;  // ConstantAcceleration pieces
    std::optional<Point3> corner;                // the polyline corner a blend piece rounds
    double blendTolerance = 0;                   // m: how far a blended move may leave its polyline (0: exact stops)
    double length() const;                       // along the path (a blend piece's arc, not its chord)
    Point3 endVelocity() const;                  // zero but at the end of a moving blend piece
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
    // The pieces of a blended move (blendPolyline) that starts where the trajectory ends, at rest;
    // `tolerance` is the largest corner tolerance it was blended with (programs state it).
    void appendBlendedMove(SegmentKind kind, int node, int tour, const BlendedMove& move, double tolerance);
    // Segments appended from now on serve the tour's stop `stop` (-1: the storage).
    void serveStop(int stop) { stop_ = stop; }
    // The first segment of a trajectory that starts with the tool moving towards `to` at
    // `entrySpeed`: it speeds up to at most `peakSpeed` and comes to rest at `to`, accelerating
    // and braking at `acceleration` (braking from the start when the distance leaves no room for
    // more). InternalError when the trajectory is not empty or the numbers do not fit.
    void appendHalt(int node, int tour, const Point3& to, double entrySpeed, double peakSpeed, double acceleration);

    const std::vector<TrajectorySegment>& segments() const { return segments_; }
    const Point3& startPosition() const { return start_; }
    Point3 startVelocity() const;  // the first segment's entry velocity (zero unless it is a halt)
    Point3 endPosition() const { return segments_.empty() ? start_ : segments_.back().to; }
    double duration() const;
    double pathLength() const;                 // every move, metres
    double travelLength() const;               // travel moves only (what the cost matrix prices), metres
    double secondsOf(SegmentKind kind) const;  // time spent in segments of that kind
    double lengthOf(SegmentKind kind) const;   // metres moved in segments of that kind
    // The same trajectory with every segment's node replaced by nodeIds[node] (e.g. a continued
    // plan's tasks by the ids of the plan they continue).
    Trajectory withNodeIds(const std::vector<int>& nodeIds) const;

    static TrajectoryState stateAt(const TrajectorySegment& segment, double localTime);
    TrajectoryState stateAt(double time) const;
    // Samples every `dtSeconds` inside each segment, the start of each segment and the final end;
    // InputError when dt is not positive or would give more than kMaxSamples samples (counted
    // before any is made).
    static constexpr double kMaxSamples = 2e6;
    std::vector<TrajectorySample> sample(double dtSeconds) const;

private:
    Point3 start_;
    std::vector<TrajectorySegment> segments_;
    int stop_ = -1;
};

}  // namespace gantryplan
