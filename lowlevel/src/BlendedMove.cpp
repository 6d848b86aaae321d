#include "gantryplan/lowlevel/BlendedMove.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
Point3 plus(const Point3& a, const Point3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Point3 minus(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Point3 times(const Point3& a, double f) { return {a.x * f, a.y * f, a.z * f}; }
double norm(const Point3& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
double component(const Point3& a, int i) { return i == 0 ? a.x : i == 1 ? a.y : a.z; }

// The shortest time in which every axis can change its velocity by `dv` (the blend's duration).
double changeTime(const Point3& dv, const AxisLimits& limits) {
    double t = 0;
    for (int i = 0; i < 3; ++i) t = std::max(t, std::abs(component(dv, i)) / component(limits.maxAcceleration, i));
    return t;
}

// One rest-to-rest run through `points` whose interior corners all blend within `tolerance`.
// Each corner is passed at a speed of its own (v: the blend turns the velocity from v u_in to
// v u_out, taking T = v tau where tau is the slowest axis' share, and passes the corner at
// v^2 tau |du| / 8), and each segment speeds up and slows down between its corners' speeds under
// its own limits: slowing for a tight corner does not slow the rest of the segments.
void blendRun(const std::vector<Point3>& points, const std::vector<double>& tolerance, const AxisLimits& limits,
              BlendedMove& out) {
    const size_t segments = points.size() - 1;
    std::vector<Point3> direction(segments);
    std::vector<double> length(segments), vmax(segments), amax(segments);
    for (size_t k = 0; k < segments; ++k) {
        length[k] = norm(minus(points[k + 1], points[k]));
        direction[k] = times(minus(points[k + 1], points[k]), 1.0 / length[k]);
        double v = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i)
            if (std::abs(component(direction[k], i)) > 1e-15)
                v = std::min(v, component(limits.maxVelocity, i) / std::abs(component(direction[k], i)));
        vmax[k] = v;
        amax[k] = 1.0 / changeTime(direction[k], limits);
    }
    // Corner k (1 .. segments - 1) between segment k - 1 and k; the run's ends are at rest.
    std::vector<double> tau(segments + 1, 0.0), speed(segments + 1, 0.0);
    for (size_t k = 1; k < segments; ++k) {
        const Point3 du = minus(direction[k], direction[k - 1]);
        tau[k] = changeTime(du, limits);
        const double turn = norm(du);
        speed[k] = std::min(vmax[k - 1], vmax[k]);
        if (turn * tau[k] > 0) speed[k] = std::min(speed[k], std::sqrt(8 * tolerance[k - 1] / (turn * tau[k])));
    }
    // What is left of a segment between its corners' blends, and whether its limits can change
    // the speed from one corner's to the next's there. Lower the corner speeds until both hold,
    // all at once (so the reversed run settles on the same speeds).
    auto left = [&](size_t k) { return length[k] - 0.5 * (speed[k] * speed[k] * tau[k] + speed[k + 1] * speed[k + 1] * tau[k + 1]); };
    for (int round = 0;; ++round) {
        if (round == 10000) throw InternalError("blending a move did not settle on corner speeds");
        std::vector<double> lowered = speed;
        bool changed = false;
        for (size_t k = 0; k < segments; ++k) {
            const double room = left(k);
            const double eaten = length[k] - room;
            if (room < 0) {
                const double f = std::sqrt(length[k] / eaten) * 0.999;
                lowered[k] = std::min(lowered[k], speed[k] * f), lowered[k + 1] = std::min(lowered[k + 1], speed[k + 1] * f);
                changed = true;
                continue;
            }
            const double lo = std::min(speed[k], speed[k + 1]), reachable = std::sqrt(lo * lo + 2 * amax[k] * room);
            for (size_t end : {k, k + 1})
                if (speed[end] > reachable * (1 + 1e-12)) lowered[end] = std::min(lowered[end], reachable), changed = true;
        }
        if (!changed) break;
        speed = lowered;
    }
    // Pieces: along segment k from corner k's speed up to at most vmax and down to corner k + 1's,
    // then the blend at corner k + 1.
    Point3 at = points[0];
    auto add = [&](const Point3& v0, const Point3& v1, double duration, std::optional<Point3> corner) {
        if (!(duration > 0)) return;
        BlendPiece p;
        p.from = at, p.velocity = v0, p.acceleration = times(minus(v1, v0), 1.0 / duration), p.duration = duration, p.corner = corner;
        at = p.to();
        out.pieces.push_back(p);
        out.duration += duration;
    };
    for (size_t k = 0; k < segments; ++k) {
        const double v0 = speed[k], v1 = speed[k + 1], a = amax[k], room = std::max(0.0, left(k));
        const double peak = std::max({v0, v1, std::min(vmax[k], std::sqrt(a * room + 0.5 * (v0 * v0 + v1 * v1)))});
        const double up = (peak - v0) / a, down = (peak - v1) / a;
        const double cruise = std::max(0.0, room - (peak * peak - v0 * v0) / (2 * a) - (peak * peak - v1 * v1) / (2 * a)) / peak;
        const Point3& u = direction[k];
        add(times(u, v0), times(u, peak), up, std::nullopt);
        add(times(u, peak), times(u, peak), cruise, std::nullopt);
        add(times(u, peak), times(u, v1), down, std::nullopt);
        if (k + 1 < segments) add(times(u, v1), times(direction[k + 1], v1), v1 * tau[k + 1], points[k + 1]);
    }
    // The pieces' ends carry rounding; the run ends exactly where the polyline does.
    if (!out.pieces.empty()) {
        BlendPiece& last = out.pieces.back();
        last.from = plus(last.from, minus(points.back(), last.to()));
    }
}
}  // namespace

Point3 BlendPiece::positionAt(double t) const { return plus(plus(from, times(velocity, t)), times(acceleration, 0.5 * t * t)); }
Point3 BlendPiece::velocityAt(double t) const { return plus(velocity, times(acceleration, t)); }

BlendedMove blendPolyline(const std::vector<Point3>& waypoints, const std::vector<double>& cornerTolerance, const AxisLimits& limits) {
    limits.validate();
    if (waypoints.size() >= 2 && cornerTolerance.size() != waypoints.size() - 2)
        throw InputError("a blended move needs one tolerance per interior corner");
    for (double t : cornerTolerance)
        if (!(t >= 0) || !std::isfinite(t)) throw InputError("blend tolerances must be finite and >= 0");
    BlendedMove out;
    // Distinct points, each with the tolerance of its corner (the ends have none).
    std::vector<Point3> points;
    std::vector<double> tolerance;
    for (size_t k = 0; k < waypoints.size(); ++k) {
        const double own = k == 0 || k + 1 == waypoints.size() ? 0.0 : cornerTolerance[k - 1];
        if (!points.empty() && norm(minus(waypoints[k], points.back())) < 1e-6) {
            if (k + 1 == waypoints.size()) points.back() = waypoints[k], tolerance.back() = 0.0;
            else tolerance.back() = std::min(tolerance.back(), own);
            continue;
        }
        points.push_back(waypoints[k]);
        tolerance.push_back(own);
    }
    if (points.size() < 2) return out;
    tolerance.front() = tolerance.back() = 0.0;
    // A corner that does not turn (collinear to 1e-9 rad) is no corner: its blend would be a piece
    // of no length whose acceleration is rounding (seen at 125 % of a limit). The path is the same
    // without it.
    {
        std::vector<Point3> straight{points.front()};
        std::vector<double> straightTolerance{0.0};
        for (size_t k = 1; k + 1 < points.size(); ++k) {
            const Point3 u = minus(points[k], straight.back()), v = minus(points[k + 1], points[k]);
            const double uv = norm(u) * norm(v);
            const Point3 c{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
            const bool onward = u.x * v.x + u.y * v.y + u.z * v.z > 0;
            if (onward && norm(c) <= 1e-9 * uv && tolerance[k] > 0) continue;
            straight.push_back(points[k]);
            straightTolerance.push_back(tolerance[k]);
        }
        straight.push_back(points.back());
        straightTolerance.push_back(0.0);
        points = std::move(straight);
        tolerance = std::move(straightTolerance);
    }
    // Runs end at every stop.
    std::vector<Point3> run{points.front()};
    std::vector<double> runTolerance;
    for (size_t k = 1; k < points.size(); ++k) {
        run.push_back(points[k]);
        if (k + 1 < points.size() && tolerance[k] > 0) {
            runTolerance.push_back(tolerance[k]);
            continue;
        }
        blendRun(run, runTolerance, limits, out);
        run = {points[k]};
        runTolerance.clear();
    }
    return out;
}

}  // namespace gantryplan
