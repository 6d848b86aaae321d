#pragma once
// Collision-free moves between two tip positions at travel height with OMPL RRT* (docs/lowlevel.md).
// The gantry travels in the horizontal plane at the travel height: low obstacles pass under the
// tool, taller ones are avoided around. Deterministic by seed: OMPL's own random streams are not
// used (seeded sampler with goal bias, exact nearest neighbours, iteration budget).
#include <cstdint>
#include <memory>
#include <vector>

#include "gantryplan/lowlevel/ToolCollisionChecker.h"

namespace gantryplan {

struct PlannerSettings {
    int iterations = 2000;              // RRT* iterations before giving up on a first solution
    int iterationsAfterSolution = 250;  // more RRT* iterations once a solution exists
    double maxSeconds = 2.0;            // wall-clock cap per attempt
    int attempts = 3;                   // failed attempts (budget doubles) before a pair is unreachable
    int bestOf = 2;                     // independent solutions per detour; the shortest is kept (homotopy diversity)
    int extraIfDisagree = 2;            // more solutions when the first bestOf differ by more than `disagreement`
    double disagreement = 0.005;
    double checkStep = 0.0;  // m between collision checks; 0 = half the map resolution (<= 0.025)
    double goalBias = 0.05;
    // Share of samples drawn at the convex corners of the tool's obstacles at travel height
    // (ToolCollisionChecker::travelPlaneCorners): the points shortest moves bend at, including
    // both mouths of passages barely wider than the tool, which uniform samples practically never hit.
    double cornerBias = 0.5;
    double range = 0.0;  // RRT* steering distance, m; 0 = defaultSteeringRange
    // The check step for a map of this resolution; plan with a checker of margin step / 2 so
    // that every accepted move is free continuously.
    double resolvedStep(double mapResolution) const;
    // Every budget finite and bounded (iterations at most 1e7 per attempt, attempts and solutions
    // at most 20, a steering range of at most 10 km); InputError naming the setting.
    void validate() const;
};

struct PlannedPath {
    bool found = false;
    bool straight = false;          // the straight segment was free
    std::vector<Point3> waypoints;  // from .. to
    double length = 0.0;            // m
    int iterations = 0;
};

// What a cost-matrix builder asks of a planner: one collision-free move between two tips.
class PairPlanner {
public:
    virtual ~PairPlanner() = default;
    // Deterministic by `seed`. Not thread-safe: use one planner per thread.
    virtual PlannedPath plan(const Point3& from, const Point3& to, std::uint64_t seed) = 0;
};

// The production planner: the straight move when free, else RRT* with corner samples, shortened,
// best of several seeds.
class TravelPlanner final : public PairPlanner {
public:
    TravelPlanner(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& workcell, PlannerSettings settings);
    ~TravelPlanner() override;
    PlannedPath plan(const Point3& from, const Point3& to, std::uint64_t seed) override;
    const PlannerSettings& settings() const { return settings_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    PlannerSettings settings_;
};

// 15 % of the workspace's plan-view diagonal.
double defaultSteeringRange(const Workcell& workcell);

double pathLength(const std::vector<Point3>& path);
// Greedy string pulling (from each waypoint jump to the farthest later one reachable in a straight
// free segment) alternated with corner relaxation towards the neighbours' chord.
std::vector<Point3> shortenPath(const std::vector<Point3>& path, const ToolCollisionChecker& checker, double step);

}  // namespace gantryplan
