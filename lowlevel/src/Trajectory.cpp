#include "gantryplan/lowlevel/Trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
double distance(const Point3& a, const Point3& b) { return std::sqrt(std::pow(b.x - a.x, 2) + std::pow(b.y - a.y, 2) + std::pow(b.z - a.z, 2)); }
Point3 lerp(const Point3& a, const Point3& b, double f) { return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z)}; }
Point3 scaled(const Point3& d, double f) { return {d.x * f, d.y * f, d.z * f}; }
}  // namespace

std::string toString(SegmentKind kind) {
    switch (kind) {
        case SegmentKind::Travel: return "travel";
        case SegmentKind::Approach: return "approach";
        case SegmentKind::Retract: return "retract";
        case SegmentKind::Nail: return "nail";
        case SegmentKind::Refill: return "refill";
        case SegmentKind::Halt: return "halt";
        case SegmentKind::Pass: return "pass";
    }
    return "?";
}

double TrajectorySegment::length() const {
    if (profile == SegmentProfile::Trapezoid) return distance(from, to);
    // Simpson's rule on the speed; exact for the straight pieces, ample for the short blends.
    const int n = 16;
    double sum = 0;
    for (int k = 0; k <= n; ++k) {
        const double t = duration * k / n;
        const Point3 v{startVelocity.x + constantAcceleration.x * t, startVelocity.y + constantAcceleration.y * t,
                       startVelocity.z + constantAcceleration.z * t};
        sum += (k == 0 || k == n ? 1 : k % 2 ? 4 : 2) * std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    }
    return sum * duration / (3 * n);
}

Point3 TrajectorySegment::endVelocity() const {
    if (profile == SegmentProfile::Trapezoid) return {};
    return {startVelocity.x + constantAcceleration.x * duration, startVelocity.y + constantAcceleration.y * duration,
            startVelocity.z + constantAcceleration.z * duration};
}

Trajectory::Trajectory(const Point3& start) : start_(start) {}

void Trajectory::appendMove(SegmentKind kind, int node, int tour, const Point3& to, const AxisLimits& limits,
                            double speedCap) {
    TrajectorySegment s;
    s.kind = kind, s.node = node, s.tour = tour, s.stop = stop_;
    s.from = endPosition(), s.to = to;
    const double length = s.length();
    if (length < 1e-12) return;
    // Along direction u the axis limits become path limits v <= vmax_i / |u_i|, a <= amax_i / |u_i|.
    double v = speedCap > 0 ? speedCap : std::numeric_limits<double>::infinity();
    double a = std::numeric_limits<double>::infinity();
    const double u[3] = {(to.x - s.from.x) / length, (to.y - s.from.y) / length, (to.z - s.from.z) / length};
    const double vmax[3] = {limits.maxVelocity.x, limits.maxVelocity.y, limits.maxVelocity.z};
    const double amax[3] = {limits.maxAcceleration.x, limits.maxAcceleration.y, limits.maxAcceleration.z};
    for (int i = 0; i < 3; ++i) {
        if (std::abs(u[i]) < 1e-15) continue;
        v = std::min(v, vmax[i] / std::abs(u[i]));
        a = std::min(a, amax[i] / std::abs(u[i]));
    }
    if (length >= v * v / a) {
        s.peakSpeed = v;
        s.duration = length / v + v / a;
    } else {  // never reaches cruise speed: triangular profile
        s.peakSpeed = std::sqrt(length * a);
        s.duration = 2.0 * s.peakSpeed / a;
    }
    s.acceleration = a;
    s.startTime = duration();
    segments_.push_back(s);
}

void Trajectory::appendHalt(int node, int tour, const Point3& to, double entrySpeed, double peak, double a) {
    if (!segments_.empty()) throw InternalError("a halt can only begin a trajectory");
    TrajectorySegment s;
    s.kind = SegmentKind::Halt, s.node = node, s.tour = tour, s.stop = stop_;
    s.from = start_, s.to = to;
    const double length = s.length();
    if (!(entrySpeed >= 0) || !(a > 0) || !std::isfinite(entrySpeed) || !std::isfinite(a) || length < 1e-12)
        throw InternalError("a halt needs a positive length and acceleration and a speed >= 0");
    // Braking from entrySpeed takes v0^2 / 2a; more room lets it speed up towards `peak` first.
    const double braking = entrySpeed * entrySpeed / (2 * a);
    if (length < braking * (1 - 1e-6)) throw InternalError("a halt shorter than its braking distance");
    const double reachable = std::sqrt(a * length + 0.5 * entrySpeed * entrySpeed);  // peak of accelerate-then-brake
    const double v = std::max(entrySpeed, std::min(peak, reachable));
    const double accelerating = (v - entrySpeed) / a, brakingTime = v / a;
    const double cruise = std::max(0.0, length - (v * v - entrySpeed * entrySpeed) / (2 * a) - v * v / (2 * a)) / v;
    s.entrySpeed = entrySpeed;
    s.peakSpeed = v;
    s.acceleration = a;
    s.duration = accelerating + cruise + brakingTime;
    s.startTime = 0;
    segments_.push_back(s);
}

void Trajectory::appendBlendedMove(SegmentKind kind, int node, int tour, const BlendedMove& move, double tolerance) {
    for (const BlendPiece& p : move.pieces) {
        TrajectorySegment s;
        s.kind = kind, s.node = node, s.tour = tour, s.stop = stop_;
        s.profile = SegmentProfile::ConstantAcceleration;
        s.from = endPosition(), s.to = p.to();
        if (distance(s.from, p.from) > 1e-9) throw InternalError("a blended move must start where the trajectory ends");
        s.startVelocity = p.velocity, s.constantAcceleration = p.acceleration;
        s.corner = p.corner;
        s.blendTolerance = tolerance;
        const Point3 v1 = p.endVelocity();
        s.peakSpeed = std::max(std::sqrt(p.velocity.x * p.velocity.x + p.velocity.y * p.velocity.y + p.velocity.z * p.velocity.z),
                               std::sqrt(v1.x * v1.x + v1.y * v1.y + v1.z * v1.z));
        s.acceleration = std::sqrt(p.acceleration.x * p.acceleration.x + p.acceleration.y * p.acceleration.y +
                                   p.acceleration.z * p.acceleration.z);
        s.duration = p.duration;
        s.startTime = duration();
        segments_.push_back(s);
    }
}

Point3 Trajectory::startVelocity() const {
    if (!segments_.empty() && segments_.front().profile == SegmentProfile::ConstantAcceleration) return segments_.front().startVelocity;
    if (segments_.empty() || segments_.front().entrySpeed <= 0) return {};
    const TrajectorySegment& s = segments_.front();
    return scaled(Point3{s.to.x - s.from.x, s.to.y - s.from.y, s.to.z - s.from.z}, s.entrySpeed / s.length());
}

Trajectory Trajectory::withNodeIds(const std::vector<int>& nodeIds) const {
    Trajectory out = *this;
    for (TrajectorySegment& s : out.segments_) s.node = nodeIds.at(static_cast<size_t>(s.node));
    return out;
}

void Trajectory::appendDwell(SegmentKind kind, int node, int tour, double seconds) {
    if (!(seconds >= 0)) throw InputError("dwell time must not be negative");
    TrajectorySegment s;
    s.kind = kind, s.node = node, s.tour = tour, s.stop = stop_;
    s.from = s.to = endPosition();
    s.startTime = duration();
    s.duration = seconds;
    segments_.push_back(s);
}

double Trajectory::duration() const {
    return segments_.empty() ? 0.0 : segments_.back().startTime + segments_.back().duration;
}

double Trajectory::pathLength() const {
    double sum = 0;
    for (const auto& s : segments_) sum += s.length();
    return sum;
}

double Trajectory::travelLength() const {
    double sum = 0;
    for (const auto& s : segments_)
        if (s.kind == SegmentKind::Travel) sum += s.length();
    return sum;
}

double Trajectory::lengthOf(SegmentKind kind) const {
    double sum = 0;
    for (const auto& s : segments_)
        if (s.kind == kind) sum += s.length();
    return sum;
}

double Trajectory::secondsOf(SegmentKind kind) const {
    double sum = 0;
    for (const auto& s : segments_)
        if (s.kind == kind) sum += s.duration;
    return sum;
}

TrajectoryState Trajectory::stateAt(const TrajectorySegment& s, double t) {
    TrajectoryState st;
    if (s.profile == SegmentProfile::ConstantAcceleration) {
        t = std::clamp(t, 0.0, s.duration);
        const Point3 &v = s.startVelocity, &a = s.constantAcceleration;
        st.position = {s.from.x + v.x * t + 0.5 * a.x * t * t, s.from.y + v.y * t + 0.5 * a.y * t * t, s.from.z + v.z * t + 0.5 * a.z * t * t};
        if (t >= s.duration) st.position = s.to;
        st.velocity = {v.x + a.x * t, v.y + a.y * t, v.z + a.z * t};
        st.acceleration = a;
        return st;
    }
    const double length = s.length();
    if (s.isDwell() || length < 1e-12) {
        st.position = s.to;
        return st;
    }
    t = std::clamp(t, 0.0, s.duration);
    // Speed up from the entry speed (0 but for a halt) to the peak, cruise, brake to rest.
    const double a = s.acceleration, v = s.peakSpeed, v0 = s.entrySpeed, ramp = (v - v0) / a, brake = v / a;
    double pos, speed, acc;
    if (t < ramp) {
        pos = v0 * t + 0.5 * a * t * t, speed = v0 + a * t, acc = a;
    } else if (t <= s.duration - brake) {
        pos = v0 * ramp + 0.5 * a * ramp * ramp + v * (t - ramp), speed = v, acc = 0;
    } else {
        const double left = s.duration - t;
        pos = length - 0.5 * a * left * left, speed = a * left, acc = -a;
    }
    const Point3 u{(s.to.x - s.from.x) / length, (s.to.y - s.from.y) / length, (s.to.z - s.from.z) / length};
    st.position = lerp(s.from, s.to, std::clamp(pos / length, 0.0, 1.0));
    st.velocity = scaled(u, speed);
    st.acceleration = scaled(u, acc);
    return st;
}

TrajectoryState Trajectory::stateAt(double time) const {
    if (segments_.empty()) return TrajectoryState{start_, {}, {}};
    auto it = std::upper_bound(segments_.begin(), segments_.end(), time,
                               [](double t, const TrajectorySegment& s) { return t < s.startTime; });
    const TrajectorySegment& s = it == segments_.begin() ? segments_.front() : *std::prev(it);
    return stateAt(s, time - s.startTime);
}

std::vector<TrajectorySample> Trajectory::sample(double dt) const {
    if (!(dt > 0) || !std::isfinite(dt)) throw InputError("sample interval must be positive and finite");
    double count = 1;
    for (const TrajectorySegment& s : segments_) count += std::max(1.0, std::ceil(s.duration / dt - 1e-9));
    if (count > kMaxSamples)
        throw InputError("a sample interval of " + std::to_string(dt) + " s gives " + std::to_string(static_cast<long long>(std::min(count, 9e18))) +
                         " samples of this " + std::to_string(duration()) + " s trajectory, at most " +
                         std::to_string(static_cast<long long>(kMaxSamples)) + ": use a longer interval");
    std::vector<TrajectorySample> out;
    out.reserve(static_cast<size_t>(count));
    for (size_t k = 0; k < segments_.size(); ++k) {
        const TrajectorySegment& s = segments_[k];
        const int steps = std::max(1, static_cast<int>(std::ceil(s.duration / dt - 1e-9)));
        for (int i = 0; i < steps; ++i) {
            const double local = s.duration * i / steps;
            const TrajectoryState st = stateAt(s, local);
            out.push_back({s.startTime + local, st.position, st.velocity, st.acceleration, static_cast<int>(k), i == 0});
        }
    }
    if (!segments_.empty()) {
        const TrajectorySegment& s = segments_.back();
        out.push_back({s.startTime + s.duration, s.to, {}, {}, static_cast<int>(segments_.size()) - 1, false});
    } else {
        out.push_back({0.0, start_, {}, {}, -1, false});
    }
    return out;
}

}  // namespace gantryplan
