#include "gantryplan/lowlevel/MoveShaper.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "gantryplan/core/Error.h"
#include "gantryplan/lowlevel/CornerRoadmap.h"

namespace gantryplan {

void appendDistinct(std::vector<Point3>& polyline, const Point3& p) {
    if (polyline.empty() || euclideanDistance(p, polyline.back()) > 1e-9) polyline.push_back(p);
}

std::string toString(MoveShape shape) {
    switch (shape) {
        case MoveShape::Direct: return "direct";
        case MoveShape::Hop: return "hop";
        case MoveShape::Lift: return "lift";
        case MoveShape::Around: return "around";
        case MoveShape::Skirt: return "skirt";
    }
    return "?";
}

struct MoveShaper::Impl {
    std::shared_ptr<const ToolCollisionChecker> checker;
    std::map<double, std::shared_ptr<const ToolCollisionChecker>> planes;  // plan-view grids by height
    std::vector<double> hopHeights;     // ascending
    std::vector<Point3> standoff;       // by node
    std::vector<std::vector<char>> riseFree;  // [node][h]: the vertical from the standoff up to hopHeights[h]
    double step = 0, travelHeight = 0;
    // Below the travel height, where fewer obstacles are passed over: each layer's height and the
    // corner roadmap's shortest paths there between the nodes' points ([from][to], empty: none).
    struct Layer {
        double z = 0;
        std::vector<std::vector<std::vector<Point3>>> paths;
    };
    std::vector<Layer> layers;

    const ToolCollisionChecker& at(double z) const {
        const auto it = planes.find(z);
        return it == planes.end() ? *checker : *it->second;
    }
    bool segmentFree(const Point3& a, const Point3& b) const {
        if (a.z == b.z) return at(a.z).isSegmentFree(a, b, step);
        return checker->isSegmentFree(a, b, step);
    }
};

MoveShaper::MoveShaper(std::shared_ptr<const ToolCollisionChecker> checker, const Workcell& w, double standoff, double step,
                       const std::vector<std::shared_ptr<const ToolCollisionChecker>>& detourCheckers)
    : impl_(std::make_unique<Impl>()) {
    if (!(standoff >= 0) || !(step > 0)) throw InputError("move shaping needs a standoff >= 0 and a positive check step");
    Impl& m = *impl_;
    m.checker = std::move(checker);
    m.step = step;
    m.travelHeight = w.travelHeight;
    const int nodes = static_cast<int>(w.tasks.size()) + 1;
    for (int node = 0; node < nodes; ++node) {
        const Point3 work = node == 0 ? w.storage : w.tasks[static_cast<size_t>(node - 1)].position;
        m.standoff.push_back(Point3{work.x, work.y, std::min(work.z + standoff, std::max(work.z, w.travelHeight))});
    }
    // A tip just above an obstacle's top passes over it (and above the top of the voxels it fills).
    const double above = 1e-3;
    std::vector<double> heights{w.travelHeight, w.workspaceMax.z};
    auto top = [&](double z) {
        heights.push_back(z + above);
        heights.push_back(std::ceil(z / w.resolution - 1e-9) * w.resolution + above);
    };
    for (const BoxObstacle& b : w.boxes) top(b.max.z);
    for (const CylinderObstacle& c : w.cylinders) top(c.zMax);
    // A mesh's top varies (a sloped jig): its vertices' heights and a ladder at the map's
    // resolution up to its top (at most 32 rungs), so that a move lifts only as high as it must.
    for (const MeshObstacle& mesh : w.meshes) {
        top(mesh.max.z);
        const double rung = std::max(w.resolution, (mesh.max.z - mesh.min.z) / 32);
        for (double z = mesh.min.z + rung; z < mesh.max.z; z += rung) top(z);
    }
    double lowest = m.standoff.front().z;
    for (const Point3& s : m.standoff) lowest = std::min(lowest, s.z);
    std::sort(heights.begin(), heights.end());
    for (double h : heights)
        if (h >= lowest && h <= w.workspaceMax.z + 1e-12 && (m.hopHeights.empty() || h > m.hopHeights.back() + 1e-6))
            m.hopHeights.push_back(h);
    // Grids where many checks happen: every hop height and every standoff height.
    std::vector<double> gridHeights = m.hopHeights;
    for (const Point3& s : m.standoff) gridHeights.push_back(s.z);
    for (double z : gridHeights)
        if (!m.planes.count(z)) m.planes[z] = m.checker->withTravelPlane(z);
    // Detour layers: the standoff heights and the hop heights below the travel height (at most 8,
    // spread over them), each with the corner roadmap of its plan-view grid.
    std::vector<double> layerHeights;
    for (double z : gridHeights)
        if (z < w.travelHeight - 1e-9) layerHeights.push_back(z);
    std::sort(layerHeights.begin(), layerHeights.end());
    layerHeights.erase(std::unique(layerHeights.begin(), layerHeights.end(), [](double x, double y) { return y - x < 1e-6; }),
                       layerHeights.end());
    constexpr size_t kMaxLayers = 8;
    if (layerHeights.size() > kMaxLayers) {
        std::vector<double> spread;
        for (size_t k = 0; k < kMaxLayers; ++k) spread.push_back(layerHeights[k * (layerHeights.size() - 1) / (kMaxLayers - 1)]);
        layerHeights = spread;
    }
    std::vector<std::shared_ptr<const ToolCollisionChecker>> layerCheckers = detourCheckers;
    if (layerCheckers.empty()) layerCheckers.push_back(nullptr);  // the shaper's own grids
    for (const auto& detourChecker : layerCheckers)
        for (double z : layerHeights) {
            std::vector<Point3> terminals;
            for (const Point3& s : m.standoff) terminals.push_back(Point3{s.x, s.y, z});
            const CornerRoadmap roadmap(detourChecker ? *detourChecker->withTravelPlane(z) : m.at(z), terminals, step, 1);
            if (roadmap.empty()) continue;
            Impl::Layer layer{z, {}};
            for (int node = 0; node < nodes; ++node) layer.paths.push_back(roadmap.shortestPathsFrom(node));
            m.layers.push_back(std::move(layer));
        }
    for (int node = 0; node < nodes; ++node) {
        m.riseFree.emplace_back(m.hopHeights.size(), 0);
        const Point3& s = m.standoff[static_cast<size_t>(node)];
        double freeUpTo = s.z;
        for (size_t h = 0; h < m.hopHeights.size(); ++h) {
            const double z = m.hopHeights[h];
            if (z < s.z) continue;
            // The rise is free up to where it first meets an obstacle: check only the new stretch.
            if (freeUpTo >= z || m.checker->isSegmentFree(Point3{s.x, s.y, freeUpTo}, Point3{s.x, s.y, z}, step)) {
                m.riseFree.back()[h] = 1;
                freeUpTo = z;
            } else {
                break;
            }
        }
    }
}

MoveShaper::~MoveShaper() = default;

const Point3& MoveShaper::standoffPoint(int node) const { return impl_->standoff.at(static_cast<size_t>(node)); }
const ToolCollisionChecker& MoveShaper::checker() const { return *impl_->checker; }
bool MoveShaper::isSegmentFree(const Point3& a, const Point3& b) const { return impl_->segmentFree(a, b); }
bool MoveShaper::isFree(const Point3& tip) const { return impl_->at(tip.z).isFree(tip); }

std::vector<ShapedMove> MoveShaper::candidates(int from, int to, const std::vector<Point3>& aroundPath, bool threeD) const {
    const Impl& m = *impl_;
    const Point3 &a = m.standoff.at(static_cast<size_t>(from)), &b = m.standoff.at(static_cast<size_t>(to));
    std::vector<ShapedMove> out;
    ShapedMove around{MoveShape::Around, {a}};
    for (const Point3& p : aroundPath) around.waypoints.push_back(p);
    around.waypoints.push_back(b);
    out.push_back(std::move(around));
    if (!threeD || from == to) return out;
    if (m.segmentFree(a, b)) {
        out.push_back(ShapedMove{MoveShape::Direct, {a, b}});
        return out;  // nothing in 3D is shorter, or quicker
    }
    if (aroundPath.size() > 2) {
        // The detour at the standoff height (the higher end's, reached by a vertical move).
        const double z = std::max(a.z, b.z);
        ShapedMove skirt{MoveShape::Skirt, {a}};
        for (const Point3& p : aroundPath) skirt.waypoints.push_back(Point3{p.x, p.y, z});
        skirt.waypoints.push_back(b);
        bool free = true;
        for (size_t k = 1; k < skirt.waypoints.size() && free; ++k) free = m.segmentFree(skirt.waypoints[k - 1], skirt.waypoints[k]);
        if (free) out.push_back(std::move(skirt));
    }
    // The shortest detour at a lower height (rising to it, round what blocks there, down again):
    // round a column without climbing to the travel height, past low fixtures the travel-height
    // path would not see.
    for (const Impl::Layer& layer : m.layers) {
        if (layer.z < std::max(a.z, b.z)) continue;
        const std::vector<Point3>& path = layer.paths[static_cast<size_t>(from)][static_cast<size_t>(to)];
        if (path.size() <= 2) continue;  // straight there: the direct move or a hop, tried below
        const Point3 up{a.x, a.y, layer.z}, down{b.x, b.y, layer.z};
        if ((layer.z > a.z && !m.segmentFree(a, up)) || (layer.z > b.z && !m.segmentFree(down, b))) continue;
        ShapedMove skirt{MoveShape::Skirt, {a}};
        for (const Point3& p : path) appendDistinct(skirt.waypoints, p);
        appendDistinct(skirt.waypoints, b);
        out.push_back(std::move(skirt));
    }
    for (size_t h = 0; h < m.hopHeights.size(); ++h) {
        const double z = m.hopHeights[h];
        if (z < std::max(a.z, b.z)) continue;
        if (!m.riseFree[static_cast<size_t>(from)][h] || !m.riseFree[static_cast<size_t>(to)][h]) break;
        const Point3 up{a.x, a.y, z}, over{b.x, b.y, z};
        if (!m.segmentFree(up, over)) continue;
        out.push_back(ShapedMove{z > m.travelHeight + 1e-9 ? MoveShape::Lift : MoveShape::Hop, {a, up, over, b}});
        break;  // the lowest free hop is the shortest and the quickest of them
    }
    return out;
}

}  // namespace gantryplan
