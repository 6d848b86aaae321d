#include "gantryplan/costmap/RrtStarCostBuilder.h"

#include <octomap/OcTree.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "gantryplan/core/ParallelFor.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/PrimitiveMargin.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/CornerRoadmap.h"
#include "gantryplan/lowlevel/NaiveTravelPlanner.h"

namespace gantryplan {

RrtStarCostBuilder RrtStarCostBuilder::naive(double secondsPerPair) {
    RrtStarCostBuilder b;
    b.naiveSeconds_ = secondsPerPair;
    return b;
}

std::string RrtStarCostBuilder::settingsKey(const CostMapOptions& o) const {
    std::ostringstream os;
    // v3: exact-geometry workcells plan with continuous tree edges and no margin. v4: the corner
    // roadmap's moves where shorter. v5: a voxel face on the tool body's end meets it.
    os << "rrtstar-v5 margin=" << o.toolMargin << " clearance=" << o.clearance << " seed=" << o.seed
       << " it=" << o.planner.iterations << " after=" << o.planner.iterationsAfterSolution << " attempts=" << o.planner.attempts
       << " bestof=" << o.planner.bestOf << " step=" << o.planner.checkStep << " bias=" << o.planner.goalBias
       << " range=" << o.planner.range << " naive=" << naiveSeconds_ << " extra=" << o.planner.extraIfDisagree << "@"
       << o.planner.disagreement << " corners=" << o.planner.cornerBias;
    return os.str();
}

PathCostMatrix RrtStarCostBuilder::build(const Workcell& w, const CostMapOptions& options) const {
    options.planner.validate();  // before the map: bad budgets fail fast
    if (options.threads < 1 || options.threads > 256) throw InputError("path planning threads must be 1..256");
    Stopwatch clock;
    const auto map = buildOccupancyMap(w);
    // Plan with the tool grown by half the check step: the sampled checks then prove every move free.
    // Exact geometry decides moves against the primitives continuously: no growth needed there.
    const auto checker = ToolCollisionChecker(map, w, plannerPointMargin(w, options, map->getResolution()), exactPrimitiveMargin(options))
                             .withTravelPlane(w.travelHeight);
    const int n = static_cast<int>(w.tasks.size()) + 1;
    {
        std::ostringstream bad;
        int count = 0;
        for (int i = 0; i < n; ++i)
            if (!checker->isFree(w.travelPoint(i))) {
                const Point3 p = w.travelPoint(i);
                bad << (count++ ? "; " : "") << (i == 0 ? std::string("storage") : "task " + std::to_string(i)) << " at ("
                    << p.x << ", " << p.y << ", " << p.z << ")";
            }
        if (count) throw UnreachableTaskError(w.describe() + ": the tool collides at travel height above " + bad.str());
    }
    PathCostMatrix m(name(), w);
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) pairs.push_back({i, j});
    std::atomic<int> done{0};
    std::mutex progressMutex, resultMutex;
    int shown = 0;  // the highest count reported (under progressMutex)
    // One planner per thread (each pair's plan is seeded by the pair, so any thread plans it alike).
    std::vector<std::unique_ptr<PairPlanner>> planners(static_cast<size_t>(std::max(1, options.threads)));
    parallelFor(pairs.size(), options.threads, [&](size_t k, int worker) {
        std::unique_ptr<PairPlanner>& planner = planners[static_cast<size_t>(worker)];
        if (!planner && naiveSeconds_ > 0) planner = std::make_unique<NaiveTravelPlanner>(checker, w, options.planner, naiveSeconds_);
        else if (!planner) planner = std::make_unique<TravelPlanner>(checker, w, options.planner);
        const auto [i, j] = pairs[k];
        const PlannedPath p =
            planner->plan(w.travelPoint(i), w.travelPoint(j), options.seed * 1000003ULL + static_cast<std::uint64_t>(i) * 1009 + j);
        if (p.found) {
            std::lock_guard<std::mutex> lock(resultMutex);
            m.setPath(i, j, p.waypoints);
        }
        const int d = ++done;
        if (options.progress && (d % 16 == 0 || d == static_cast<int>(pairs.size()))) {
            // Threads reach the lock in any order: a count below one already shown would end the line short.
            std::lock_guard<std::mutex> lock(progressMutex);
            if (d > shown) shown = d, options.progress(d, static_cast<int>(pairs.size()));
        }
    });
    // The corner roadmap's move where it is shorter than RRT*'s (another side of an obstacle, a
    // slot RRT* did not enter), shortened like RRT*'s own.
    if (naiveSeconds_ == 0 && options.planner.cornerBias > 0) {
        std::vector<Point3> terminals;
        for (int i = 0; i < n; ++i) terminals.push_back(w.travelPoint(i));
        const double step = options.planner.resolvedStep(checker->mapResolution());
        const CornerRoadmap roadmap(*checker, terminals, step, std::max(1, options.threads));
        for (int i = 0; i < n && !roadmap.empty(); ++i) {
            const std::vector<std::vector<Point3>> paths = roadmap.shortestPathsFrom(i);
            for (int j = i + 1; j < n; ++j) {
                if (paths[static_cast<size_t>(j)].size() < 2) continue;
                std::vector<Point3> path = shortenPath(paths[static_cast<size_t>(j)], *checker, step);
                if (pathLength(path) < m.cost(i, j) - 1e-9) m.setPath(i, j, std::move(path));
            }
        }
    }
    m.finish(w);
    m.seconds = clock.seconds();
    return m;
}

}  // namespace gantryplan
