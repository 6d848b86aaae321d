#pragma once
// Integer split deliveries for fixed routes: a max-flow from the routes (Q nails each) to the
// tasks they visit (their demands). Integral capacities give integral flows, so any route set
// that can serve the demands fractionally can serve them in whole nails.
#include <optional>
#include <vector>

namespace gantryplan {

// routes[r] lists the task nodes route r visits; demand[node] for every node. Returns the nails
// route r delivers to routes[r][p] (may be 0), or nullopt when the routes cannot cover the demand.
std::optional<std::vector<std::vector<int>>> assignDeliveries(const std::vector<std::vector<int>>& routes,
                                                              const std::vector<int>& demand, int capacity);
// The same with route r carrying at most capacities[r] nails (a continued plan's first tour
// carries what is left in the magazine).
std::optional<std::vector<std::vector<int>>> assignDeliveries(const std::vector<std::vector<int>>& routes,
                                                              const std::vector<int>& demand, const std::vector<int>& capacities);

}  // namespace gantryplan
