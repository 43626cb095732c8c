#pragma once
// Matrix exponential of a fixed-size matrix: exact power-of-two balancing,
// then scaling and squaring with the Pade approximant of the lowest degree
// that meets double precision (Higham, SIAM J. Matrix Anal. Appl. 26(4),
// 2005, Table 2.3 and Algorithm 2.3). The balancing keeps badly scaled
// plants such as the paper's (entries from 1 to 2e7) accurate.

#include <sloop/core/types.hpp>

#include <Eigen/LU>

#include <array>
#include <cmath>
#include <stdexcept>

namespace sloop {
namespace detail {

// Parlett-Reinsch balancing by powers of two: returns d with
// diag(d)^-1 M diag(d) better scaled; exact in floating point.
template <class S, int N>
vector<S, N> balance_in_place(matrix<S, N, N>& m) {
    using std::abs;
    vector<S, N> d = vector<S, N>::Ones();
    constexpr S radix = S(2);
    bool converged = false;
    for (int sweep = 0; sweep < 64 && !converged; ++sweep) {
        converged = true;
        for (int i = 0; i < N; ++i) {
            S c = S(0), r = S(0);
            for (int j = 0; j < N; ++j) {
                if (j == i) continue;
                c += abs(m(j, i));
                r += abs(m(i, j));
            }
            if (c == S(0) || r == S(0)) continue;
            const S before = c + r;
            S f = S(1);
            while (c < r / radix) {
                f *= radix;
                c *= radix * radix;
            }
            while (c >= r * radix) {
                f /= radix;
                c /= radix * radix;
            }
            // c is now the column norm times f^2: (c + r) / f is the new sum.
            if ((c + r) / f < S(0.95) * before) {
                converged = false;
                d(i) *= f;
                m.col(i) *= f;
                m.row(i) /= f;
            }
        }
    }
    return d;
}

template <class S, int N>
S norm1(const matrix<S, N, N>& m) {
    return m.cwiseAbs().colwise().sum().maxCoeff();
}

// The Pade ratio r = (v - u)^-1 (v + u) and its difference from I,
// (v - u)^-1 (2 u), both from one factorization: the difference keeps
// entries near 1 exact, the ratio keeps entries near 0 exact.
template <class S, int N>
struct pade_result {
    matrix<S, N, N> ratio;
    matrix<S, N, N> minus_identity;
};

template <class S, int N>
pade_result<S, N> pade_solve(const matrix<S, N, N>& u, const matrix<S, N, N>& v) {
    const Eigen::PartialPivLU<matrix<S, N, N>> lu(v - u);
    return {lu.solve(v + u), lu.solve(S(2) * u)};
}

template <class S, int N, std::size_t K>
pade_result<S, N> pade_low(const matrix<S, N, N>& a, const std::array<double, K>& b) {
    using M = matrix<S, N, N>;
    const M id = M::Identity();
    const M a2 = a * a;
    M u_even = M::Zero();  // sum of odd-index terms / a
    M v = M::Zero();
    M power = id;  // a^(2j)
    for (std::size_t j = 0; 2 * j < K; ++j) {
        v += S(b[2 * j]) * power;
        if (2 * j + 1 < K) u_even += S(b[2 * j + 1]) * power;
        power = power * a2;
    }
    const M u = a * u_even;
    return pade_solve<S, N>(u, v);
}

template <class S, int N>
pade_result<S, N> pade13(const matrix<S, N, N>& a) {
    using M = matrix<S, N, N>;
    constexpr std::array<double, 14> b{64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                                       1187353796428800.0,  129060195264000.0,   10559470521600.0,
                                       670442572800.0,      33522128640.0,       1323241920.0,
                                       40840800.0,          960960.0,            16380.0,
                                       182.0,               1.0};
    const M id = M::Identity();
    const M a2 = a * a;
    const M a4 = a2 * a2;
    const M a6 = a4 * a2;
    const M u = a * (a6 * (S(b[13]) * a6 + S(b[11]) * a4 + S(b[9]) * a2) + S(b[7]) * a6 + S(b[5]) * a4 +
                     S(b[3]) * a2 + S(b[1]) * id);
    const M v = a6 * (S(b[12]) * a6 + S(b[10]) * a4 + S(b[8]) * a2) + S(b[6]) * a6 + S(b[4]) * a4 +
                S(b[2]) * a2 + S(b[0]) * id;
    return pade_solve<S, N>(u, v);
}

}  // namespace detail

// exp(a) for a fixed-size square matrix of double (or float, computed in
// double). Throws on non-finite input.
template <class Derived>
[[nodiscard]] auto expm(const Eigen::MatrixBase<Derived>& a_in) {
    using S = typename Derived::Scalar;
    constexpr int N = Derived::RowsAtCompileTime;
    static_assert(N != Eigen::Dynamic && N == Derived::ColsAtCompileTime,
                  "expm takes a fixed-size square matrix");
    if constexpr (!std::is_same_v<S, double>) {
        return expm(a_in.template cast<double>().eval()).template cast<S>().eval();
    } else {
        using M = matrix<double, N, N>;
        M a = a_in;
        if (!all_finite(a)) throw std::domain_error("expm: the matrix has a non-finite entry");
        const vector<double, N> d = detail::balance_in_place<double, N>(a);
        const double nrm = detail::norm1<double, N>(a);
        detail::pade_result<double, N> p;
        int s = 0;
        if (nrm <= 1.495585217958292e-2) {
            p = detail::pade_low<double, N>(a, std::array<double, 4>{120, 60, 12, 1});
        } else if (nrm <= 2.539398330063230e-1) {
            p = detail::pade_low<double, N>(a, std::array<double, 6>{30240, 15120, 3360, 420, 30, 1});
        } else if (nrm <= 9.504178996162932e-1) {
            p = detail::pade_low<double, N>(
                a, std::array<double, 8>{17297280, 8648640, 1995840, 277200, 25200, 1512, 56, 1});
        } else if (nrm <= 2.097847961257068) {
            p = detail::pade_low<double, N>(a, std::array<double, 10>{17643225600.0, 8821612800.0,
                                                                      2075673600.0, 302702400.0, 30270240.0,
                                                                      2162160.0, 110880.0, 3960.0, 90.0, 1.0});
        } else {
            s = std::max(0, static_cast<int>(std::ceil(std::log2(nrm / 5.371920351148152))));
            p = detail::pade13<double, N>(M(a * std::ldexp(1.0, -s)));
        }
        // Square both forms: (I + f)^2 = I + (2 f + f^2) keeps the relative
        // accuracy of slow modes that round to 1 after scaling (plain
        // squaring loses 2^s ulps there); plain squaring keeps diagonal
        // entries that decayed towards 0, where 1 + f would cancel.
        M f = p.minus_identity;
        M plain = p.ratio;
        for (int i = 0; i < s; ++i) {
            f = (2.0 * f + f * f).eval();
            plain = (plain * plain).eval();
        }
        M e = f + M::Identity();
        for (int i = 0; i < N; ++i)
            if (std::abs(plain(i, i)) < 0.5) e(i, i) = plain(i, i);
        // undo the balancing: a = D^-1 A D, so exp(A) = D exp(a) D^-1
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) e(i, j) *= d(i) / d(j);
        return e;
    }
}

}  // namespace sloop
