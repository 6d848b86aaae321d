#include "gantryplan/costmap/MoveTable.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/ParallelFor.h"
#include "gantryplan/core/Stopwatch.h"
#include "gantryplan/costmap/PrimitiveMargin.h"
#include "gantryplan/lowlevel/BlendedMove.h"

namespace gantryplan {

std::string toString(Objective objective) { return objective == Objective::Time ? "time" : "distance"; }

Objective parseObjective(const std::string& text) {
    if (text == "distance") return Objective::Distance;
    if (text == "time") return Objective::Time;
    throw InputError("objective '" + text + "' is not one of distance, time");
}

std::string movesName(bool threeD) { return threeD ? "3d" : "plane"; }

bool parseMoves(const std::string& text) {
    if (text == "3d") return true;
    if (text == "plane") return false;
    throw InputError("moves '" + text + "' is not one of plane, 3d");
}

MotionSettings MotionSettings::fromNames(const std::string& objective, const std::string& moves, double blendTolerance) {
    MotionSettings m;
    m.objective = parseObjective(objective);
    m.threeD = parseMoves(moves);
    m.blendTolerance = blendTolerance;
    m.validate();
    return m;
}

MotionSettings MotionSettings::shortestCycle() {
    MotionSettings m;
    m.objective = Objective::Time;
    m.threeD = true;
    m.blendTolerance = 0.01;
    return m;
}

void MotionSettings::validate() const {
    if (!(blendTolerance >= 0 && blendTolerance <= 1.0)) throw InputError("blend tolerance must be in [0, 1] m");
}

std::string MotionSettings::describe() const {
    std::ostringstream os;
    os << (threeD ? "3d moves" : "moves in the travel plane") << ", " << toString(objective) << " objective, ";
    if (blendTolerance > 0) os << "corners blended within " << blendTolerance << " m";
    else os << "exact stops";
    return os.str();
}

namespace {
// The move timed and blended where the tool stays free: a blend that meets an obstacle (it cuts
// the corner towards what the corner bends around) becomes an exact stop.
NodeMove timed(ShapedMove shaped, const MoveShaper& shaper, double tolerance, const AxisLimits& limits) {
    NodeMove m;
    m.shape = shaped.shape;
    m.waypoints = std::move(shaped.waypoints);
    m.cornerTolerance.assign(m.waypoints.size() >= 2 ? m.waypoints.size() - 2 : 0, tolerance);
    m.length = pathLength(m.waypoints);
    const double step = 0.5 * std::max(1e-3, shaper.checker().mapResolution() / 4);
    for (size_t round = 0; round <= m.cornerTolerance.size(); ++round) {
        const BlendedMove blended = blendPolyline(m.waypoints, m.cornerTolerance, limits);
        m.seconds = blended.duration;
        bool changed = false;
        for (const BlendPiece& piece : blended.pieces) {
            if (!piece.corner) continue;
            const double speed = std::max(std::sqrt(piece.velocity.x * piece.velocity.x + piece.velocity.y * piece.velocity.y +
                                                    piece.velocity.z * piece.velocity.z),
                                          1e-9);
            const Point3 v1 = piece.endVelocity();
            const double arc = std::max(speed, std::sqrt(v1.x * v1.x + v1.y * v1.y + v1.z * v1.z)) * piece.duration;
            const int poses = std::max(2, static_cast<int>(std::ceil(arc / step)));
            bool free = true;
            for (int k = 0; k <= poses && free; ++k) free = shaper.isFree(piece.positionAt(piece.duration * k / poses));
            if (free) continue;
            for (size_t c = 0; c < m.cornerTolerance.size(); ++c) {
                const Point3& w = m.waypoints[c + 1];
                if (std::abs(w.x - piece.corner->x) < 1e-12 && std::abs(w.y - piece.corner->y) < 1e-12 &&
                    std::abs(w.z - piece.corner->z) < 1e-12 && m.cornerTolerance[c] > 0) {
                    m.cornerTolerance[c] = 0;
                    changed = true;
                }
            }
        }
        if (!changed) break;
    }
    return m;
}

double costOf(const NodeMove& m, Objective objective) { return objective == Objective::Time ? m.seconds : m.length; }

// The cheapest of the candidates under the objective, timed; infinite cost when there is none.
NodeMove cheapest(std::vector<ShapedMove> candidates, const MoveShaper& shaper, const MotionSettings& settings, const AxisLimits& limits) {
    NodeMove best;
    bool any = false;
    for (ShapedMove& c : candidates) {
        NodeMove m = timed(std::move(c), shaper, settings.blendTolerance, limits);
        if (!any || costOf(m, settings.objective) < costOf(best, settings.objective) - 1e-12) best = std::move(m), any = true;
    }
    if (!any) best.length = best.seconds = std::numeric_limits<double>::infinity();
    return best;
}

NodeMove reversed(const NodeMove& m) {
    NodeMove r = m;
    std::reverse(r.waypoints.begin(), r.waypoints.end());
    std::reverse(r.cornerTolerance.begin(), r.cornerTolerance.end());
    return r;
}
}  // namespace

MoveTable::MoveTable(const Workcell& w, const PathCostMatrix& matrix, const MoveShaper& shaper, const MotionSettings& settings,
                     const AxisLimits& limits, int threads, const std::optional<Point3>& rest)
    : settings_(settings) {
    settings.validate();
    limits.validate();
    if (threads < 1 || threads > 256) throw InputError("move shaping threads must be 1..256");
    Stopwatch clock;
    const int n = matrix.nodes();
    if (n != static_cast<int>(w.tasks.size()) + 1) throw InternalError("move table: the matrix is not the workcell's");
    source_ = matrix.builder() + (settings.threeD ? "+3d" : "") + (settings.objective == Objective::Time ? "+time" : "");
    moves_.assign(static_cast<size_t>(n), std::vector<NodeMove>(static_cast<size_t>(n)));
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) pairs.push_back({i, j});
    parallelFor(pairs.size(), threads, [&](size_t k, int) {
        const auto [i, j] = pairs[k];
        NodeMove best = cheapest(shaper.candidates(i, j, matrix.path(i, j), settings.threeD), shaper, settings, limits);
        moves_[static_cast<size_t>(j)][static_cast<size_t>(i)] = reversed(best);
        moves_[static_cast<size_t>(i)][static_cast<size_t>(j)] = std::move(best);
    });
    for (int i = 0; i < n; ++i) {
        NodeMove& self = moves_[static_cast<size_t>(i)][static_cast<size_t>(i)];
        self.waypoints = {shaper.standoffPoint(i)};
    }
    // Closure: a chain through k replaces i -> j when cheaper; it stops above k (both moves run
    // from rest to rest), so its cost is the sum.
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                if (i == k || j == k) continue;
                if (cost(i, k) + cost(k, j) >= cost(i, j) - 1e-9 * (1 + cost(i, j))) continue;
                const NodeMove &a = move(i, k), &b = move(k, j);
                NodeMove chain;
                chain.shape = a.shape;
                chain.waypoints = a.waypoints;
                chain.waypoints.insert(chain.waypoints.end(), b.waypoints.begin() + 1, b.waypoints.end());
                chain.cornerTolerance = a.cornerTolerance;
                chain.cornerTolerance.push_back(0.0);
                chain.cornerTolerance.insert(chain.cornerTolerance.end(), b.cornerTolerance.begin(), b.cornerTolerance.end());
                chain.length = a.length + b.length;
                chain.seconds = a.seconds + b.seconds;
                chain.via = k;
                moves_[static_cast<size_t>(j)][static_cast<size_t>(i)] = reversed(chain);
                moves_[static_cast<size_t>(i)][static_cast<size_t>(j)] = std::move(chain);
            }
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const NodeMove& m = move(i, j);
            if (m.via >= 0 || settings.blendTolerance <= 0) continue;
            for (double t : m.cornerTolerance) (t > 0 ? blendedCorners : stoppedCorners) += 1;
        }
    if (rest && matrix.hasStart()) {
        for (int j = 0; j < n; ++j) {
            const Point3& to = shaper.standoffPoint(j);
            // Resting at the standoff point, or right below it above the work point (a stop at a
            // task): no move; the stitcher descends from there, or rises when it only passes.
            const Point3 work = j == 0 ? w.storage : w.tasks[static_cast<size_t>(j - 1)].position;
            if (std::abs(rest->x - to.x) < 1e-9 && std::abs(rest->y - to.y) < 1e-9 && rest->z <= to.z + 1e-9 &&
                rest->z >= work.z - 1e-9) {
                startMoves_.push_back(NodeMove{MoveShape::Direct, {*rest}, {}, 0.0, 0.0, -1});
                continue;
            }
            std::vector<ShapedMove> candidates;
            if (settings.threeD && shaper.isSegmentFree(*rest, to)) candidates.push_back(ShapedMove{MoveShape::Direct, {*rest, to}});
            // The start paths run from the point above the rest point, or from the rest point itself
            // where it cannot rise or descend to the travel height (IncrementalCosts.h, MatrixStart::exit).
            ShapedMove around{MoveShape::Around, {*rest}};
            for (const Point3& p : matrix.startPaths()[static_cast<size_t>(j)]) appendDistinct(around.waypoints, p);
            appendDistinct(around.waypoints, to);
            if (matrix.startPaths()[static_cast<size_t>(j)].size() >= 2) candidates.push_back(std::move(around));
            startMoves_.push_back(cheapest(std::move(candidates), shaper, settings, limits));
        }
    }
    seconds = clock.seconds();
}

double MoveTable::cost(int from, int to) const {
    return costOf(move(from, to), settings_.objective);
}

std::vector<double> MoveTable::startCosts() const {
    std::vector<double> out;
    for (const NodeMove& m : startMoves_) out.push_back(costOf(m, settings_.objective));
    return out;
}

Instance MoveTable::instance(const Workcell& w) const {
    std::vector<std::vector<double>> costs(moves_.size(), std::vector<double>(moves_.size(), 0.0));
    for (int i = 0; i < nodes(); ++i)
        for (int j = 0; j < nodes(); ++j) costs[static_cast<size_t>(i)][static_cast<size_t>(j)] = i == j ? 0.0 : cost(std::min(i, j), std::max(i, j));
    return w.euclideanInstance().withCostMatrix(std::move(costs), source_);
}

int MoveTable::count(MoveShape shape) const {
    int c = 0;
    for (int i = 0; i < nodes(); ++i)
        for (int j = i + 1; j < nodes(); ++j) c += move(i, j).via < 0 && move(i, j).shape == shape;
    return c;
}

std::string MoveTable::shapeSummary() const {
    std::ostringstream os;
    for (const MoveShape shape : {MoveShape::Direct, MoveShape::Hop, MoveShape::Lift, MoveShape::Skirt, MoveShape::Around})
        os << count(shape) << " " << toString(shape) << ", ";
    os << chained() << " chained";
    return os.str();
}

int MoveTable::chained() const {
    int c = 0;
    for (int i = 0; i < nodes(); ++i)
        for (int j = i + 1; j < nodes(); ++j) c += move(i, j).via >= 0;
    return c;
}

std::shared_ptr<const MoveTable> buildMoveTable(const Workcell& w, const std::shared_ptr<const octomap::OcTree>& map,
                                                const PathCostMatrix& matrix, const MotionSettings& motion,
                                                const StitchSettings& stitch, const CostMapOptions& costOptions,
                                                const std::optional<Point3>& rest) {
    stitch.validateFor(w);
    const double resolution = map->getResolution();
    const double margin = costOptions.margin(resolution), plannerMargin = plannerPointMargin(w, costOptions, resolution);
    auto checker = std::make_shared<const ToolCollisionChecker>(map, w, margin, exactPrimitiveMargin(costOptions));
    // Detours below the travel height: the tightest ones on the planner's checker (the shaper's own
    // grids when its margin is the same; exact geometry drops the point margin), and with blending
    // also ones that keep the blend tolerance clear beyond the margin, so that their corners can be
    // rounded where a tight detour's corners, touching the grown obstacle, must stop. The cheapest
    // under the objective wins (MoveTable).
    std::vector<std::shared_ptr<const ToolCollisionChecker>> detours;
    detours.push_back(plannerMargin == margin ? nullptr
                                              : std::make_shared<const ToolCollisionChecker>(map, w, plannerMargin, exactPrimitiveMargin(costOptions)));
    if (motion.threeD && motion.blendTolerance > 0)
        detours.push_back(std::make_shared<const ToolCollisionChecker>(map, w, margin + motion.blendTolerance,
                                                                       exactPrimitiveMargin(costOptions) + margin + motion.blendTolerance));
    const MoveShaper shaper(checker, w, stitch.approachStandoff, costOptions.planner.resolvedStep(resolution), detours);
    return std::make_shared<const MoveTable>(w, matrix, shaper, motion, stitch.limits, costOptions.threads, rest);
}

}  // namespace gantryplan
