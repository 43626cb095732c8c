#pragma once
// Non-negative least squares, min ||A x - b|| subject to x >= 0, by the
// active-set method of Lawson & Hanson ("Solving Least Squares Problems",
// 1974, ch. 23). Offline fitting only: it allocates.

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sloop {

// Templates, although they take dynamic matrices: the QR is then instantiated
// only where a fit is made, not in every translation unit that includes sloop.hpp.
namespace detail {
// Least squares on the columns flagged in `passive`, zero elsewhere.
template <class MA, class VB>
Eigen::VectorXd passive_solve(const MA& a, const VB& b, const std::vector<bool>& passive) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < a.cols(); ++j)
        if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
    Eigen::MatrixXd sub(a.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) sub.col(static_cast<Eigen::Index>(c)) = a.col(cols[c]);
    const Eigen::VectorXd zs = sub.colPivHouseholderQr().solve(b);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(a.cols());
    for (std::size_t c = 0; c < cols.size(); ++c) z(cols[c]) = zs(static_cast<Eigen::Index>(c));
    return z;
}
}  // namespace detail

template <class DA, class DB>
[[nodiscard]] Eigen::VectorXd nnls(const Eigen::MatrixBase<DA>& a_in, const Eigen::MatrixBase<DB>& b_in,
                                   int max_iterations = 0) {
    const Eigen::Ref<const Eigen::MatrixXd> a(a_in);  // no copy of a plain matrix
    const Eigen::Ref<const Eigen::VectorXd> b(b_in);
    if (a.rows() != b.size()) throw std::invalid_argument("nnls: A must have as many rows as b has entries");
    if (!a.allFinite() || !b.allFinite()) throw std::invalid_argument("nnls: A and b must be finite");
    const Eigen::Index n = a.cols();
    if (max_iterations <= 0) max_iterations = static_cast<int>(3 * n + 10);
    const double tol = 10.0 * std::numeric_limits<double>::epsilon() * a.norm() * b.norm() * static_cast<double>(n);
    std::vector<bool> passive(static_cast<std::size_t>(n), false);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int outer = 0; outer < max_iterations; ++outer) {
        const Eigen::VectorXd grad = a.transpose() * (b - a * x);  // the dual variable
        Eigen::Index best = -1;
        double gmax = tol;
        for (Eigen::Index j = 0; j < n; ++j)
            if (!passive[static_cast<std::size_t>(j)] && grad(j) > gmax) {
                gmax = grad(j);
                best = j;
            }
        if (best < 0) return x;  // Kuhn-Tucker conditions hold
        passive[static_cast<std::size_t>(best)] = true;
        for (int inner = 0; inner <= n; ++inner) {
            const Eigen::VectorXd z = detail::passive_solve(a, b, passive);
            bool feasible = true;
            for (Eigen::Index j = 0; j < n; ++j)
                if (passive[static_cast<std::size_t>(j)] && z(j) <= 0.0) feasible = false;
            if (feasible) {
                x = z;
                break;
            }
            // Step from x toward z until the first passive entry reaches zero.
            double alpha = 1.0;
            Eigen::Index blocking = -1;
            for (Eigen::Index j = 0; j < n; ++j)
                if (passive[static_cast<std::size_t>(j)] && z(j) <= 0.0) {
                    const double aj = x(j) / (x(j) - z(j));
                    if (aj < alpha || blocking < 0) {
                        alpha = aj;
                        blocking = j;
                    }
                }
            x += alpha * (z - x);
            x(blocking) = 0.0;
            for (Eigen::Index j = 0; j < n; ++j)
                if (passive[static_cast<std::size_t>(j)] && x(j) <= 0.0) {
                    passive[static_cast<std::size_t>(j)] = false;
                    x(j) = 0.0;
                }
        }
    }
    throw std::runtime_error("nnls: the active-set iteration did not converge");
}

}  // namespace sloop
