#pragma once
// Discrete to continuous time, the exact inverse of zero-order-hold
// discretization: the matrix logarithm of the augmented matrix [Ad Bd; 0 I]
// (inverse scaling and squaring). Plus c2d (= zoh) and, for one input and one
// output, the coordinates x = [y, y', ...] in which the paper's Table 1 is written.

#include <sloop/blocks/state_space.hpp>
#include <sloop/core/balance.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sloop {
namespace detail {

// Principal square root by the Denman-Beavers iteration; converges
// quadratically when no eigenvalue lies on the closed negative real axis.
template <int N>
matrix<double, N, N> sqrtm_db(const matrix<double, N, N>& a) {
    using M = matrix<double, N, N>;
    M y = a, z = M::Identity();
    for (int it = 0; it < 100; ++it) {
        const M yi = y.inverse(), zi = z.inverse();
        const M yn = 0.5 * (y + zi);
        z = 0.5 * (z + yi);
        const double change = (yn - y).cwiseAbs().maxCoeff();
        y = yn;
        if (change <= 1e-15 * y.cwiseAbs().maxCoeff()) break;
    }
    return y;
}

// log of a matrix with no eigenvalue on the closed negative real axis.
template <int N>
matrix<double, N, N> logm_real(matrix<double, N, N> a) {
    using M = matrix<double, N, N>;
    const vector<double, N> d = balance_in_place<double, N>(a);
    int k = 0;
    while ((a - M::Identity()).cwiseAbs().colwise().sum().maxCoeff() > 0.25 && k < 64) {
        a = sqrtm_db<N>(a);
        ++k;
    }
    // log(I + E) by 8-point Gauss-Legendre quadrature of the integral
    // E (I + t E)^-1 over [0, 1]: the [8/8] Pade approximant, error far
    // below double precision for ||E|| <= 0.25.
    constexpr std::array<double, 8> x{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                      -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                      0.7966664774136267,  0.9602898564975363};
    constexpr std::array<double, 8> w{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                      0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                      0.2223810344533745, 0.1012285362903763};
    const M e = a - M::Identity();
    M l = M::Zero();
    for (std::size_t j = 0; j < x.size(); ++j) {
        const double t = 0.5 * (1.0 + x[j]);
        l += (0.5 * w[j]) * (M::Identity() + t * e).partialPivLu().solve(e);
    }
    l *= std::ldexp(1.0, k);
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) l(i, j) *= d(i) / d(j);  // a = D^-1 A D, so log A = D log(a) D^-1
    return l;
}

}  // namespace detail

// The continuous model whose exact ZOH discretization over m.dt is m.
// Throws std::domain_error when A has an eigenvalue on the closed negative
// real axis: no real logarithm exists (a real pole at z <= 0 has no
// continuous-time ZOH counterpart). Also when an eigenvalue of A is zero to
// within rounding (|z| <= 64 Nx eps ||A||, A balanced): that mode decayed
// below the rounding of A over one sample, and every pole with real part
// below ln(64 Nx eps ||A||) / dt discretizes to the same A, so its
// continuous pole cannot be recovered (a shorter sample time keeps it).
// Such an eigenvalue comes out of the eigensolver as a tiny number of
// either sign (-1.9e-16 for a mode that decayed to e^-300); the logarithm
// of a positive one would be a wrong pole, silently. Above that level the
// pole is recovered with an error of about eps ||A|| / (|z| dt).
template <int Nx, int Nu, int Ny>
[[nodiscard]] state_space<double, Nx, Nu, Ny> d2c(const discrete_state_space<double, Nx, Nu, Ny>& m) {
    detail::require_sample_time("d2c", "dt", m.dt);
    if (!all_finite(m.A) || !all_finite(m.B) || !all_finite(m.C) || !all_finite(m.D))
        throw std::invalid_argument("d2c: the model has a non-finite entry");
    // Balanced (exactly, by powers of two), the eigenvalues keep the rounding
    // level of the matrix's own scale rather than of its largest entry.
    matrix<double, Nx, Nx> balanced = m.A;
    detail::balance_in_place<double, Nx>(balanced);
    const double scale = detail::norm1<double, Nx>(balanced);
    const double rounding = 64.0 * Nx * std::numeric_limits<double>::epsilon() * scale;
    const Eigen::EigenSolver<matrix<double, Nx, Nx>> es(balanced, false);
    for (int k = 0; k < Nx; ++k) {
        const std::complex<double> z = es.eigenvalues()(k);
        if (std::abs(z) <= rounding) {
            std::ostringstream msg;
            msg << "d2c: A has the eigenvalue " << z.real();
            if (z.imag() != 0.0) msg << (z.imag() > 0 ? " + " : " - ") << std::abs(z.imag()) << "i";
            msg << ", zero to within rounding (|z| <= " << rounding << " = 64 n eps ||A||): the model has a mode"
                << " that decayed below rounding over one sample (or a pure delay), so its continuous pole"
                << " (real part below about ln(" << rounding << ") / dt = " << std::log(rounding) / m.dt
                << " rad/s at dt = " << m.dt << " s) cannot be recovered; use a shorter sample time (or a lower order)";
            throw std::domain_error(msg.str());
        }
        if (z.imag() == 0.0 && z.real() < 0.0) {
            std::ostringstream msg;
            msg << "d2c: A has the real eigenvalue " << z.real()
                << " < 0, which has no real logarithm: no continuous model discretizes to this one by ZOH";
            throw std::domain_error(msg.str());
        }
    }
    constexpr int Na = Nx + Nu;
    matrix<double, Na, Na> aug = matrix<double, Na, Na>::Identity();
    aug.template topLeftCorner<Nx, Nx>() = m.A;
    aug.template topRightCorner<Nx, Nu>() = m.B;
    const matrix<double, Na, Na> l = detail::logm_real<Na>(aug) / m.dt;
    if (!all_finite(l))
        throw std::domain_error("d2c: the matrix logarithm of [A B; 0 I] is not finite (A is too close to singular)");
    state_space<double, Nx, Nu, Ny> c;
    c.A = l.template topLeftCorner<Nx, Nx>();
    c.B = l.template topRightCorner<Nx, Nu>();
    c.C = m.C;
    c.D = m.D;
    return c;
}

// Exact ZOH discretization, named as the inverse of d2c.
template <int Nx, int Nu, int Ny>
[[nodiscard]] discrete_state_space<double, Nx, Nu, Ny> c2d(const state_space<double, Nx, Nu, Ny>& c, double dt) {
    return zoh(c, dt);
}

// Coordinates x' = O x with O = [C; CA; ...; CA^(n-1)]: C becomes [1 0 ... 0]
// and, in continuous time, x' = [y, dy/dt, ...] as in the paper's Table 1.
// Works for state_space and discrete_state_space alike.
template <template <class, int, int, int> class Model, int Nx>
[[nodiscard]] Model<double, Nx, 1, 1> observable_coordinates(const Model<double, Nx, 1, 1>& m) {
    matrix<double, Nx, Nx> o;
    matrix<double, 1, Nx> row = m.C;
    for (int k = 0; k < Nx; ++k) {
        o.row(k) = row;
        row = row * m.A;
    }
    const Eigen::FullPivLU<matrix<double, Nx, Nx>> lu(o);
    if (lu.rank() < Nx || lu.rcond() < 1e-14)
        throw std::domain_error("observable_coordinates: the model is not observable (singular observability matrix)");
    Model<double, Nx, 1, 1> r = m;
    r.A = o * m.A * lu.inverse();
    r.B = o * m.B;
    r.C = m.C * lu.inverse();
    return r;
}

}  // namespace sloop
