#include "gantryplan/highlevel/DeliveryFlow.h"

#include <algorithm>
#include <limits>
#include <map>
#include <queue>

namespace gantryplan {

namespace {
// Dinic's algorithm on a small graph.
class MaxFlow {
public:
    explicit MaxFlow(int nodes) : adj_(nodes), level_(nodes), it_(nodes) {}
    int addEdge(int from, int to, long long capacity) {
        adj_[from].push_back(static_cast<int>(edges_.size()));
        edges_.push_back({to, capacity});
        adj_[to].push_back(static_cast<int>(edges_.size()));
        edges_.push_back({from, 0});
        return static_cast<int>(edges_.size()) - 2;
    }
    long long flowOn(int edge) const { return edges_[edge ^ 1].capacity; }
    long long run(int source, int sink) {
        long long total = 0;
        while (bfs(source, sink)) {
            std::fill(it_.begin(), it_.end(), 0);
            while (long long pushed = dfs(source, sink, std::numeric_limits<long long>::max())) total += pushed;
        }
        return total;
    }

private:
    struct Edge {
        int to;
        long long capacity;
    };
    bool bfs(int s, int t) {
        std::fill(level_.begin(), level_.end(), -1);
        std::queue<int> q;
        level_[s] = 0;
        q.push(s);
        while (!q.empty()) {
            const int u = q.front();
            q.pop();
            for (int e : adj_[u])
                if (edges_[e].capacity > 0 && level_[edges_[e].to] < 0) {
                    level_[edges_[e].to] = level_[u] + 1;
                    q.push(edges_[e].to);
                }
        }
        return level_[t] >= 0;
    }
    long long dfs(int u, int t, long long limit) {
        if (u == t) return limit;
        for (int& i = it_[u]; i < static_cast<int>(adj_[u].size()); ++i) {
            Edge& e = edges_[adj_[u][i]];
            if (e.capacity <= 0 || level_[e.to] != level_[u] + 1) continue;
            const long long got = dfs(e.to, t, std::min(limit, e.capacity));
            if (got > 0) {
                e.capacity -= got;
                edges_[adj_[u][i] ^ 1].capacity += got;
                return got;
            }
        }
        return 0;
    }
    std::vector<Edge> edges_;
    std::vector<std::vector<int>> adj_;
    std::vector<int> level_, it_;
};
}  // namespace

std::optional<std::vector<std::vector<int>>> assignDeliveries(const std::vector<std::vector<int>>& routes,
                                                              const std::vector<int>& demand, int capacity) {
    return assignDeliveries(routes, demand, std::vector<int>(routes.size(), capacity));
}

std::optional<std::vector<std::vector<int>>> assignDeliveries(const std::vector<std::vector<int>>& routes,
                                                              const std::vector<int>& demand, const std::vector<int>& capacities) {
    std::map<int, int> taskIndex;
    for (const auto& r : routes)
        for (int node : r) taskIndex.emplace(node, 0);
    int next = 0;
    for (auto& [node, index] : taskIndex) index = next++;
    const int R = static_cast<int>(routes.size()), T = next;
    const int source = R + T, sink = R + T + 1;
    MaxFlow flow(R + T + 2);
    long long needed = 0;
    for (int node = 1; node < static_cast<int>(demand.size()); ++node) {
        if (demand[node] == 0) continue;
        auto it = taskIndex.find(node);
        if (it == taskIndex.end()) return std::nullopt;  // a task no route visits
        flow.addEdge(R + it->second, sink, demand[node]);
        needed += demand[node];
    }
    std::vector<std::vector<int>> edgeOf(R);
    for (int r = 0; r < R; ++r) {
        flow.addEdge(source, r, capacities.at(static_cast<size_t>(r)));
        for (int node : routes[r]) edgeOf[r].push_back(flow.addEdge(r, R + taskIndex.at(node), demand[node]));
    }
    if (flow.run(source, sink) != needed) return std::nullopt;
    std::vector<std::vector<int>> nails(R);
    for (int r = 0; r < R; ++r)
        for (int e : edgeOf[r]) nails[r].push_back(static_cast<int>(flow.flowOn(e)));
    return nails;
}

}  // namespace gantryplan
