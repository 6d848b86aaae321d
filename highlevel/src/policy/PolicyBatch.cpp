#include "PolicyBatch.h"

#include <algorithm>
#include <stdexcept>
#include "core/Error.h"

namespace gantryplan::policy {

PolicyBatch PolicyBatch::repeatEach(int times) const {
    if (times == 1) return *this;
    return PolicyBatch{coords.repeat_interleave(times, 0), demand.repeat_interleave(times, 0),
                       capacity.repeat_interleave(times, 0), dist.repeat_interleave(times, 0),
                       detour.repeat_interleave(times, 0), scale.repeat_interleave(times, 0),
                       startNode.repeat_interleave(times, 0), startMagazine.repeat_interleave(times, 0)};
}

PolicyBatch makeAugmentedBatch(const std::vector<const Instance*>& instances, int augmentations) {
    if (augmentations == 1) return makeBatch(instances, 0);
    std::vector<PolicyBatch> parts;
    for (int a = 0; a < augmentations; ++a) parts.push_back(makeBatch(instances, a));
    // Interleave: instance-major, then symmetry.
    auto interleave = [&](auto field) {
        std::vector<torch::Tensor> t;
        for (const PolicyBatch& p : parts) t.push_back(field(p).unsqueeze(1));
        torch::Tensor stacked = torch::cat(t, 1);  // (B, A, ...)
        std::vector<int64_t> shape{stacked.size(0) * stacked.size(1)};
        for (int64_t d = 2; d < stacked.dim(); ++d) shape.push_back(stacked.size(d));
        return stacked.reshape(shape);
    };
    return PolicyBatch{interleave([](const PolicyBatch& p) { return p.coords; }),
                       interleave([](const PolicyBatch& p) { return p.demand; }),
                       interleave([](const PolicyBatch& p) { return p.capacity; }),
                       interleave([](const PolicyBatch& p) { return p.dist; }),
                       interleave([](const PolicyBatch& p) { return p.detour; }),
                       interleave([](const PolicyBatch& p) { return p.scale; }),
                       interleave([](const PolicyBatch& p) { return p.startNode; }),
                       interleave([](const PolicyBatch& p) { return p.startMagazine; })};
}

int policyNodes(const Instance& instance) { return instance.numNodes() + (instance.hasStart() ? 1 : 0); }

PolicyBatch makeBatch(const std::vector<const Instance*>& instances, int augmentation) {
    if (instances.empty()) throw InternalError("policy: empty batch");
    const int B = static_cast<int>(instances.size()), N = policyNodes(*instances[0]);
    std::vector<float> coords(static_cast<size_t>(B) * N * 2), demand(static_cast<size_t>(B) * N), capacity(B),
        dist(static_cast<size_t>(B) * N * N), detour(dist.size()), scale(B), startMagazine(B);
    std::vector<int64_t> startNode(B, 0);
    for (int b = 0; b < B; ++b) {
        const Instance& inst = *instances[b];
        if (!inst.hasCoordinates())
            throw InputError("policy: instance '" + inst.name() + "' has no coordinates");
        if (policyNodes(inst) != N) throw InternalError("policy: a batch needs instances of one size");
        // The start, when there is one, is the last node: owed nothing, left once, never entered.
        std::vector<Point3> points = inst.coordinates();
        auto cost = [&](int i, int j) {
            const int start = inst.numNodes();
            if (i == start && j == start) return 0.0;
            if (i == start) return inst.startCost(j);
            if (j == start) return inst.startCost(i);  // read by the encoder only
            return inst.cost(i, j);
        };
        if (inst.hasStart()) {
            if (!inst.start().position) throw InputError("policy: the start of instance '" + inst.name() + "' has no position");
            points.push_back(*inst.start().position);
            startNode[b] = inst.numNodes();
        }
        startMagazine[b] = static_cast<float>(inst.firstTourCapacity());
        double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
        for (const Point3& p : points)
            minX = std::min(minX, p.x), minY = std::min(minY, p.y), maxX = std::max(maxX, p.x), maxY = std::max(maxY, p.y);
        const double s = std::max({maxX - minX, maxY - minY, 1e-9});
        scale[b] = static_cast<float>(s);
        capacity[b] = static_cast<float>(inst.capacity());
        for (int i = 0; i < N; ++i) {
            double x = (points[i].x - minX) / s, y = (points[i].y - minY) / s;
            if (augmentation & 1) x = 1.0 - x;
            if (augmentation & 2) y = 1.0 - y;
            if (augmentation & 4) std::swap(x, y);
            coords[(static_cast<size_t>(b) * N + i) * 2] = static_cast<float>(x);
            coords[(static_cast<size_t>(b) * N + i) * 2 + 1] = static_cast<float>(y);
            demand[static_cast<size_t>(b) * N + i] = i < inst.numNodes() ? static_cast<float>(inst.demand(i)) : 0.0f;
            for (int j = 0; j < N; ++j) {
                const size_t at = (static_cast<size_t>(b) * N + i) * N + j;
                const Point3& p = points[i];
                const Point3& q = points[j];
                dist[at] = static_cast<float>(cost(i, j) / s);
                detour[at] = static_cast<float>((cost(i, j) - euclideanDistance(p, q, inst.dimensions())) / s);
            }
        }
    }
    auto make = [](std::vector<float>& v, std::vector<int64_t> shape) {
        return torch::from_blob(v.data(), shape, torch::kFloat32).clone();
    };
    return PolicyBatch{make(coords, {B, N, 2}),    make(demand, {B, N}),   make(capacity, {B}),
                       make(dist, {B, N, N}),      make(detour, {B, N, N}), make(scale, {B}),
                       torch::tensor(startNode, torch::kLong), make(startMagazine, {B})};
}

}  // namespace gantryplan::policy
