#include "PolicyBatch.h"

#include <algorithm>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan::policy {

namespace {
// `b` with `rows` applied to every tensor (undefined ones stay so).
template <typename Rows>
PolicyBatch mapRows(const PolicyBatch& b, Rows rows) {
    auto f = [&](const torch::Tensor& t) { return t.defined() ? rows(t) : t; };
    return PolicyBatch{f(b.coords), f(b.demand),    f(b.capacity),      f(b.dist),   f(b.detour),
                       f(b.scale),  f(b.startNode), f(b.startMagazine), f(b.ownNode)};
}
}  // namespace

PolicyBatch PolicyBatch::repeatEach(int times) const {
    if (times == 1) return *this;
    return mapRows(*this, [times](const torch::Tensor& t) { return t.repeat_interleave(times, 0); });
}

PolicyBatch PolicyBatch::tile(int times) const {
    if (times == 1) return *this;
    return mapRows(*this, [times](const torch::Tensor& t) {
        std::vector<int64_t> repeats(static_cast<size_t>(t.dim()), 1);
        repeats.front() = times;
        return t.repeat(repeats);
    });
}

PolicyBatch makeAugmentedBatch(const std::vector<const Instance*>& instances, int augmentations, int paddedNodes) {
    if (augmentations == 1) return makeBatch(instances, 0, paddedNodes);
    std::vector<PolicyBatch> parts;
    for (int a = 0; a < augmentations; ++a) parts.push_back(makeBatch(instances, a, paddedNodes));
    // Interleave: instance-major, then symmetry.
    auto interleave = [&](auto field) {
        if (!field(parts.front()).defined()) return torch::Tensor();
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
                       interleave([](const PolicyBatch& p) { return p.startMagazine; }),
                       interleave([](const PolicyBatch& p) { return p.ownNode; })};
}

PolicyBatch makeBatch(const std::vector<const Instance*>& instances, int augmentation, int paddedNodes) {
    if (instances.empty()) throw InternalError("policy: empty batch");
    const bool padded = paddedNodes > 0;
    const int B = static_cast<int>(instances.size()), N = padded ? paddedNodes : policyNodes(*instances[0]);
    // Padding stays zero: no coordinates, demand, cost or detour.
    std::vector<float> coords(static_cast<size_t>(B) * N * 2), demand(static_cast<size_t>(B) * N), capacity(B),
        dist(static_cast<size_t>(B) * N * N), detour(dist.size()), scale(B), startMagazine(B);
    std::vector<int64_t> startNode(B, 0);
    std::vector<uint8_t> own(padded ? demand.size() : 0, 0);
    for (int b = 0; b < B; ++b) {
        const Instance& inst = *instances[b];
        if (!inst.hasCoordinates())
            throw InputError("policy: instance '" + inst.name() + "' has no coordinates");
        const int n = policyNodes(inst);
        if (padded ? n > N : n != N) throw InternalError("policy: a batch needs instances of one size, or padding to the largest");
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
        for (int i = 0; i < n; ++i) {
            if (padded) own[static_cast<size_t>(b) * N + i] = 1;
            double x = (points[i].x - minX) / s, y = (points[i].y - minY) / s;
            if (augmentation & 1) x = 1.0 - x;
            if (augmentation & 2) y = 1.0 - y;
            if (augmentation & 4) std::swap(x, y);
            coords[(static_cast<size_t>(b) * N + i) * 2] = static_cast<float>(x);
            coords[(static_cast<size_t>(b) * N + i) * 2 + 1] = static_cast<float>(y);
            demand[static_cast<size_t>(b) * N + i] = i < inst.numNodes() ? static_cast<float>(inst.demand(i)) : 0.0f;
            for (int j = 0; j < n; ++j) {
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
                       torch::tensor(startNode, torch::kLong), make(startMagazine, {B}),
                       padded ? torch::from_blob(own.data(), {B, N}, torch::kUInt8).to(torch::kBool) : torch::Tensor()};
}

}  // namespace gantryplan::policy
