#pragma once
// Model order from the singular values of a subspace projection: the order
// is where the largest logarithmic gap lies (SLICOT IB01AD's rule when no
// tolerance is given), searched up to max_order.

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>

namespace sloop {

[[nodiscard]] inline int suggest_order(const Eigen::VectorXd& singular_values, int max_order = 0) {
    const Eigen::Index n = singular_values.size();
    if (n < 2) throw std::invalid_argument("suggest_order: at least two singular values are needed");
    for (Eigen::Index k = 0; k < n; ++k)
        if (!std::isfinite(singular_values(k)) || singular_values(k) < 0.0)
            throw std::invalid_argument("suggest_order: singular values must be finite and non-negative");
    if (!(singular_values(0) > 0.0)) throw std::domain_error("suggest_order: all singular values are zero");
    const Eigen::Index last = max_order > 0 ? std::min<Eigen::Index>(max_order, n - 1) : n - 1;
    int best = 1;
    double best_gap = -1.0;
    for (Eigen::Index k = 0; k < last; ++k) {
        const double a = singular_values(k), b = singular_values(k + 1);
        if (!(a > 0.0)) break;  // beyond the numerical rank
        // A zero after a non-zero value is an exact rank: the order itself.
        const double gap = b > 0.0 ? std::log10(a / b) : INFINITY;
        if (gap > best_gap) {
            best_gap = gap;
            best = static_cast<int>(k + 1);
        }
        if (b == 0.0) break;
    }
    return best;
}

}  // namespace sloop
