#include "lowlevel/ToolCollisionChecker.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <stdexcept>
#include <cmath>

namespace gantryplan {

struct ToolCollisionChecker::Impl {
    std::shared_ptr<const octomap::OcTree> map;
    std::shared_ptr<fcl::OcTree<double>> tree;  // null when the map has no occupied voxel
    std::shared_ptr<fcl::CollisionGeometry<double>> tool;
    std::unique_ptr<fcl::CollisionObject<double>> treeObject;
    double toolHeight;
    double margin = 0;
    Workcell workcell;  // bounds and tool, for grown()
    Point3 min, max;
};

ToolCollisionChecker::ToolCollisionChecker(std::shared_ptr<const octomap::OcTree> map, const Workcell& w, double margin)
    : impl_(std::make_unique<Impl>()) {
    if (margin < 0) throw std::invalid_argument("collision margin must be >= 0");
    impl_->margin = margin;
    impl_->workcell = w;
    impl_->map = std::move(map);
    impl_->min = w.workspaceMin;
    impl_->max = w.workspaceMax;
    impl_->toolHeight = w.tool.height;
    if (w.tool.kind == ToolShape::Kind::Box)
        impl_->tool = std::make_shared<fcl::Box<double>>(w.tool.sizeX + 2 * margin, w.tool.sizeY + 2 * margin, w.tool.height);
    else
        impl_->tool = std::make_shared<fcl::Cylinder<double>>(w.tool.radius + margin, w.tool.height);
    bool anyOccupied = false;
    for (auto it = impl_->map->begin_leafs(); it != impl_->map->end_leafs() && !anyOccupied; ++it)
        anyOccupied = impl_->map->isNodeOccupied(*it);
    if (anyOccupied) {
        // FCL copies the thresholds at construction: set them on the wrapper to the map's own.
        impl_->tree = std::make_shared<fcl::OcTree<double>>(impl_->map);
        impl_->tree->setOccupancyThres(impl_->map->getOccupancyThres());
        impl_->tree->setFreeThres(impl_->map->getOccupancyThres());
        impl_->treeObject = std::make_unique<fcl::CollisionObject<double>>(impl_->tree);
    }
}

ToolCollisionChecker::~ToolCollisionChecker() = default;

double ToolCollisionChecker::mapResolution() const { return impl_->map->getResolution(); }
double ToolCollisionChecker::margin() const { return impl_->margin; }

std::shared_ptr<const ToolCollisionChecker> ToolCollisionChecker::grown(double extra) const {
    return std::make_shared<const ToolCollisionChecker>(impl_->map, impl_->workcell, impl_->margin + extra);
}

bool ToolCollisionChecker::isFree(const Point3& tip) const {
    const Point3 &lo = impl_->min, &hi = impl_->max;
    const double eps = 1e-9;
    if (tip.x < lo.x - eps || tip.y < lo.y - eps || tip.z < lo.z - eps || tip.x > hi.x + eps || tip.y > hi.y + eps ||
        tip.z > hi.z + eps)
        return false;
    if (!impl_->tree) return true;
    fcl::Transform3<double> pose = fcl::Transform3<double>::Identity();
    pose.translation() = fcl::Vector3<double>(tip.x, tip.y, tip.z + impl_->toolHeight / 2);
    fcl::CollisionObject<double> toolObject(impl_->tool, pose);
    fcl::CollisionRequest<double> request;
    fcl::CollisionResult<double> result;
    fcl::collide(&toolObject, impl_->treeObject.get(), request, result);
    return !result.isCollision();
}

bool ToolCollisionChecker::isSegmentFree(const Point3& a, const Point3& b, double step) const {
    const double length = std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 0; k <= pieces; ++k) {
        const double t = static_cast<double>(k) / pieces;
        if (!isFree(Point3{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)})) return false;
    }
    return true;
}

bool ToolCollisionChecker::isPathFree(const std::vector<Point3>& path, double step) const {
    for (size_t i = 1; i < path.size(); ++i)
        if (!isSegmentFree(path[i - 1], path[i], step)) return false;
    return path.size() != 1 || isFree(path[0]);
}

}  // namespace gantryplan
