#pragma once
// High-precision references for the tests: the matrix exponential by a
// Taylor series with scaling and squaring in MPFR arithmetic (256 bits), a
// different method at far higher precision than the one under test.

#include <mpreal.h>
#include <unsupported/Eigen/MPRealSupport>

#include <Eigen/Core>
#include <Eigen/LU>

namespace sloop_test {

using mp = mpfr::mpreal;
using mp_matrix = Eigen::Matrix<mp, Eigen::Dynamic, Eigen::Dynamic>;

inline void use_mp_precision(int bits = 256) { mp::set_default_prec(bits); }

inline mp_matrix mp_expm(const mp_matrix& a) {
    mp norm = 0;
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
        mp col = 0;
        for (Eigen::Index i = 0; i < a.rows(); ++i) col += mpfr::abs(a(i, j));
        if (col > norm) norm = col;
    }
    // Scaled to a norm of at most 2^-8, the Taylor terms fall by 2^-8 or
    // more each: the series stops once a term is below 2^-(precision + 8)
    // (at most 40 terms at 256 bits).
    int s = 0;
    mp scaled_norm = norm;
    while (scaled_norm > mp(1.0 / 256)) {
        scaled_norm /= 2;
        ++s;
    }
    const mp_matrix x = a / mpfr::pow(mp(2), s);
    const auto n = a.rows();
    mp_matrix sum = mp_matrix::Identity(n, n);
    mp_matrix term = mp_matrix::Identity(n, n);
    const mp small = mpfr::pow(mp(2), -static_cast<long>(mp::get_default_prec()) - 8);
    for (int k = 1; k < 200; ++k) {
        term = (term * x) / mp(k);
        sum += term;
        if (term.cwiseAbs().maxCoeff() < small) break;
    }
    for (int i = 0; i < s; ++i) sum = (sum * sum).eval();
    return sum;
}

// The solution P of a' P + P a + q = 0 (a Hurwitz), from the Kronecker
// form solved by full-pivoting LU in MPFR: the cost of an ISE integral over
// an infinite horizon, x0' P x0, independent of any eigen-decomposition.
inline mp_matrix mp_lyap(const mp_matrix& a, const mp_matrix& q) {
    const Eigen::Index n = a.rows();
    mp_matrix k = mp_matrix::Zero(n * n, n * n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
            for (Eigen::Index p = 0; p < n; ++p) {
                k(i * n + p, j * n + p) += a(j, i);
                k(i * n + p, i * n + j) += a(j, p);
            }
    Eigen::Matrix<mp, Eigen::Dynamic, 1> rhs(n * n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index p = 0; p < n; ++p) rhs(i * n + p) = -q(i, p);
    const Eigen::Matrix<mp, Eigen::Dynamic, 1> v = k.fullPivLu().solve(rhs);
    mp_matrix P(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index p = 0; p < n; ++p) P(i, p) = v(i * n + p);
    return P;
}

template <class Derived>
mp_matrix to_mp(const Eigen::MatrixBase<Derived>& m) {
    mp_matrix out(m.rows(), m.cols());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = mp(static_cast<double>(m(i, j)));
    return out;
}

// Largest elementwise relative error of `got` against `ref`, counting
// entries below `floor` times the largest reference entry as absolute.
template <class Derived>
double max_rel_error(const Eigen::MatrixBase<Derived>& got, const mp_matrix& ref, double floor = 1e-300) {
    mp big = 0;
    for (Eigen::Index i = 0; i < ref.rows(); ++i)
        for (Eigen::Index j = 0; j < ref.cols(); ++j)
            if (mpfr::abs(ref(i, j)) > big) big = mpfr::abs(ref(i, j));
    double worst = 0;
    for (Eigen::Index i = 0; i < ref.rows(); ++i)
        for (Eigen::Index j = 0; j < ref.cols(); ++j) {
            const mp diff = mpfr::abs(mp(static_cast<double>(got(i, j))) - ref(i, j));
            mp scale = mpfr::abs(ref(i, j));
            if (scale < big * mp(floor)) scale = big;
            if (scale == 0) scale = 1;
            const double e = (diff / scale).toDouble();
            if (e > worst) worst = e;
        }
    return worst;
}

}  // namespace sloop_test
