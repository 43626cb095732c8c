#pragma once
// Non-negative least squares, min ||A x - b|| subject to x >= 0, by the
// active-set method of Lawson & Hanson ("Solving Least Squares Problems",
// 1974, ch. 23), on a problem scaled by powers of two. Offline fitting
// only: it allocates.

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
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

namespace detail {
// Lawson-Hanson on a problem whose columns and right-hand side have their
// largest entry in [0.5, 1), so that the Kuhn-Tucker tolerance below is a
// relative one and the norms in it neither overflow nor underflow.
template <class MA, class VB>
Eigen::VectorXd nnls_scaled(const MA& a, const VB& b, int max_iterations) {
    const Eigen::Index n = a.cols();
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
            const Eigen::VectorXd z = passive_solve(a, b, passive);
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

// The binary exponent e of a vector's largest magnitude, 2^(e-1) <= max < 2^e (0 for a zero vector).
template <class V>
int max_exponent(const V& v) {
    const double m = v.cwiseAbs().maxCoeff();
    if (m == 0.0) return 0;
    int e = 0;
    (void)std::frexp(m, &e);
    return e;
}
}  // namespace detail

// Every column of A and b is scaled by a power of two first (exact in
// binary, and x >= 0 is kept since the scales are positive), which makes the
// answer independent of the units of each column: entries near 1e200 or
// 1e-300 are solved like entries near 1.
template <class DA, class DB>
[[nodiscard]] Eigen::VectorXd nnls(const Eigen::MatrixBase<DA>& a_in, const Eigen::MatrixBase<DB>& b_in,
                                   int max_iterations = 0) {
    const Eigen::Ref<const Eigen::MatrixXd> a(a_in);  // no copy of a plain matrix
    const Eigen::Ref<const Eigen::VectorXd> b(b_in);
    if (a.rows() != b.size()) throw std::invalid_argument("nnls: A must have as many rows as b has entries");
    if (!a.allFinite() || !b.allFinite()) throw std::invalid_argument("nnls: A and b must be finite");
    const Eigen::Index n = a.cols();
    if (max_iterations <= 0) max_iterations = static_cast<int>(3 * n + 10);
    if (n == 0 || b.size() == 0) return Eigen::VectorXd::Zero(n);
    // b = 0: x = 0 is optimal (the gradient A' b vanishes).
    if (b.cwiseAbs().maxCoeff() == 0.0) return Eigen::VectorXd::Zero(n);
    const int eb = detail::max_exponent(b);
    const Eigen::VectorXd bs = b.unaryExpr([eb](double v) { return std::ldexp(v, -eb); });
    Eigen::MatrixXd as(a.rows(), n);
    std::vector<int> ec(static_cast<std::size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) {
        const int e = detail::max_exponent(a.col(j));
        ec[static_cast<std::size_t>(j)] = e;
        as.col(j) = a.col(j).unaryExpr([e](double v) { return std::ldexp(v, -e); });
    }
    Eigen::VectorXd x = detail::nnls_scaled(as, bs, max_iterations);
    for (Eigen::Index j = 0; j < n; ++j) {
        x(j) = std::ldexp(x(j), eb - ec[static_cast<std::size_t>(j)]);
        if (!std::isfinite(x(j)))
            throw std::domain_error("nnls: the solution overflows a double (x(" + std::to_string(j) +
                                    ") exceeds 1.8e308); rescale the problem");
    }
    return x;
}

}  // namespace sloop
