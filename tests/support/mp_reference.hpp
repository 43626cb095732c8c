#pragma once
// High-precision references for the tests: the matrix exponential by a
// Taylor series with scaling and squaring in MPFR arithmetic (256 bits), a
// different method at far higher precision than the one under test.

#include <mpreal.h>
#include <unsupported/Eigen/MPRealSupport>

#include <Eigen/Core>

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
    int s = 0;
    mp scaled_norm = norm;
    while (scaled_norm > mp(0.25)) {
        scaled_norm /= 2;
        ++s;
    }
    const mp_matrix x = a / mpfr::pow(mp(2), s);
    const auto n = a.rows();
    mp_matrix sum = mp_matrix::Identity(n, n);
    mp_matrix term = mp_matrix::Identity(n, n);
    for (int k = 1; k < 120; ++k) {
        term = (term * x) / mp(k);
        sum += term;
    }
    for (int i = 0; i < s; ++i) sum = (sum * sum).eval();
    return sum;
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
