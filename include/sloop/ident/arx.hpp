#pragma once
// ARX models A(q) y = B(q) u + e by linear least squares (Householder QR of
// the regressor, no normal equations), one input and one output:
// y[k] + a1 y[k-1] + ... + a_Na y[k-Na] = b1 u[k-Nk] + ... + b_Nb u[k-Nk-Nb+1] + e[k],
// and the equivalent discrete state-space model (observer canonical form).

#include <sloop/blocks/state_space.hpp>
#include <sloop/ident/data.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sloop {

template <int Na, int Nb, int Nk>
struct arx_model {
    static_assert(Na >= 1 && Nb >= 1 && Nk >= 0, "arx: Na and Nb must be at least 1 and the delay Nk non-negative");
    static constexpr int order = std::max(Na, Nk + Nb - 1);
    vector<double, Na> a = vector<double, Na>::Zero();
    vector<double, Nb> b = vector<double, Nb>::Zero();
    double noise_variance = 0.0;  // mean squared equation error
    double dt = 1.0;

    // The same input-output map as a state-space model, D = b1 when Nk = 0.
    [[nodiscard]] discrete_state_space<double, order, 1, 1> state_space() const {
        constexpr int n = order;
        vector<double, n + 1> num = vector<double, n + 1>::Zero();  // coefficients of z^0 .. z^-n
        vector<double, n + 1> den = vector<double, n + 1>::Zero();
        den(0) = 1.0;
        den.segment(1, Na) = a;
        num.segment(Nk, Nb) = b;
        discrete_state_space<double, n, 1, 1> m;
        for (int i = 0; i < n; ++i) {
            m.A(i, 0) = -den(i + 1);
            if (i + 1 < n) m.A(i, i + 1) = 1.0;
            m.B(i, 0) = num(i + 1) - den(i + 1) * num(0);
        }
        m.C(0, 0) = 1.0;
        m.D(0, 0) = num(0);
        m.dt = dt;
        return m;
    }
};

// u, y: one column each (rows are samples).
template <int Na, int Nb, int Nk = 1, class DU, class DY>
[[nodiscard]] arx_model<Na, Nb, Nk> arx(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y, double dt = 1.0) {
    constexpr int p = Na + Nb;
    constexpr int start = std::max(Na, Nk + Nb - 1);
    detail::check_io(u, y, start + 2 * p, "arx");
    if (u.cols() != 1 || y.cols() != 1) throw std::invalid_argument("arx: one input and one output column are needed");
    const Eigen::Index rows = y.rows() - start;
    // Each signal scaled by a power of two near its largest entry (exact):
    // data near the top of the double range would overflow the QR's norms
    // and return inf or NaN coefficients (found by the fuzzer).
    const auto pow2_scale = [](double maxabs) {
        return maxabs > 0.0 && std::isfinite(maxabs) ? std::ldexp(1.0, std::ilogb(maxabs)) : 1.0;
    };
    const double su = pow2_scale(u.cwiseAbs().maxCoeff()), sy = pow2_scale(y.cwiseAbs().maxCoeff());
    Eigen::MatrixXd phi(rows, p);
    Eigen::VectorXd rhs(rows);
    for (Eigen::Index r = 0; r < rows; ++r) {
        const Eigen::Index k = r + start;
        for (int i = 0; i < Na; ++i) phi(r, i) = -y(k - 1 - i, 0) / sy;
        for (int i = 0; i < Nb; ++i) phi(r, Na + i) = u(k - Nk - i, 0) / su;
        rhs(r) = y(k, 0) / sy;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(phi);
    if (qr.rank() < p)
        throw std::domain_error("arx: the regressor is rank deficient; the input does not excite Na + Nb parameters");
    const Eigen::VectorXd theta = qr.solve(rhs);
    arx_model<Na, Nb, Nk> m;
    m.a = theta.head(Na);
    m.b = theta.tail(Nb) * (sy / su);  // y = -a y_lag + b u in the data's own units
    m.noise_variance = (rhs - phi * theta).squaredNorm() / static_cast<double>(rows) * sy * sy;
    if (!m.a.allFinite() || !m.b.allFinite() || !std::isfinite(m.noise_variance))
        throw std::domain_error("arx: the least-squares solution or its equation error is not finite in double "
                                "(the data span more than the double range allows)");
    m.dt = dt;
    return m;
}

}  // namespace sloop
