#include "gantryplan/highlevel/SubsetTsp.h"

#include <limits>
#include <stdexcept>

#include "gantryplan/core/Error.h"

namespace gantryplan {

SubsetTsp::SubsetTsp(const Instance& instance, std::vector<int> customers, const std::vector<double>* costFromOrigin)
    : instance_(instance), customers_(std::move(customers)), m_(static_cast<int>(customers_.size())) {
    if (m_ > kMaxCustomers)
        throw InputError("subset TSP supports at most " + std::to_string(kMaxCustomers) + " customers, got " +
                                    std::to_string(m_));
    const std::uint32_t full = 1u << m_;
    const double inf = std::numeric_limits<double>::infinity();
    path_.assign(static_cast<size_t>(full) * m_, inf);
    tour_.assign(full, inf);
    auto fromOrigin = [&](int node) { return costFromOrigin ? costFromOrigin->at(static_cast<size_t>(node)) : instance.cost(0, node); };
    tour_[0] = costFromOrigin ? fromOrigin(0) : 0.0;
    std::vector<double> c(static_cast<size_t>(m_) * m_);
    for (int a = 0; a < m_; ++a)
        for (int b = 0; b < m_; ++b) c[a * m_ + b] = instance.cost(customers_[a], customers_[b]);
    for (int j = 0; j < m_; ++j) path_[(static_cast<size_t>(1u << j)) * m_ + j] = fromOrigin(customers_[j]);
    for (std::uint32_t s = 1; s < full; ++s) {
        const double* row = &path_[static_cast<size_t>(s) * m_];
        double best = inf;
        for (int j = 0; j < m_; ++j) {
            if (!(s >> j & 1u)) continue;
            const double here = row[j];
            if (here == inf) continue;
            best = std::min(best, here + instance.cost(customers_[j], 0));
            const double* cj = &c[j * m_];
            for (int k = 0; k < m_; ++k) {
                if (s >> k & 1u) continue;
                double& target = path_[static_cast<size_t>(s | (1u << k)) * m_ + k];
                const double v = here + cj[k];
                if (v < target) target = v;
            }
        }
        tour_[s] = best;
    }
}

std::vector<int> SubsetTsp::tourOrder(std::uint32_t subset) const {
    std::vector<int> reversed;
    if (subset == 0) return reversed;
    auto tol = [](double v) { return 1e-9 * (1.0 + std::abs(v)); };
    int end = -1;
    for (int j = 0; j < m_; ++j)
        if ((subset >> j & 1u) &&
            std::abs(path_[static_cast<size_t>(subset) * m_ + j] + instance_.cost(customers_[j], 0) - tour_[subset]) <=
                tol(tour_[subset])) {
            end = j;
            break;
        }
    std::uint32_t s = subset;
    while (end >= 0) {
        reversed.push_back(customers_[end]);
        const double here = path_[static_cast<size_t>(s) * m_ + end];
        s &= ~(1u << end);
        if (s == 0) break;
        int prev = -1;
        double bestErr = std::numeric_limits<double>::infinity();
        for (int k = 0; k < m_; ++k) {
            if (!(s >> k & 1u)) continue;
            const double err = std::abs(path_[static_cast<size_t>(s) * m_ + k] +
                                        instance_.cost(customers_[k], customers_[end]) - here);
            if (err < bestErr) bestErr = err, prev = k;
        }
        end = prev;
    }
    return std::vector<int>(reversed.rbegin(), reversed.rend());
}

}  // namespace gantryplan
