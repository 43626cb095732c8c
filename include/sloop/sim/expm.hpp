#pragma once
// Matrix exponential of a fixed-size matrix: exact power-of-two balancing,
// then scaling and squaring with the Pade approximant of the lowest degree
// that meets double precision (Higham, SIAM J. Matrix Anal. Appl. 26(4),
// 2005, Table 2.3 and Algorithm 2.3). The balancing keeps badly scaled
// plants such as the paper's (entries from 1 to 2e7) accurate; a shift takes
// out a common decay, and the squaring keeps each entry in the form that
// holds its relative accuracy, so that slow modes that round to 1 after
// scaling and modes that decayed to e^-100 and below are both accurate to
// the digits the problem allows (tests/sim/expm_mpfr_test.cpp).

#include <sloop/core/types.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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

// exp(A) = exp(mu) exp(A - mu I). When every mode decays, shifting by the
// largest diagonal entry takes the common decay out as one scalar: the
// slowest modes then sit near 0, where the Pade approximant does not cancel
// and the squaring keeps them to their own precision. mu <= 0 keeps every
// entry of exp(A - mu I) at least as large as that of exp(A) (nothing
// underflows that the result needs), and mu >= lognorm - 700 bounds
// ||exp(A - mu I)|| by exp(700) (nothing overflows), lognorm = max over rows
// of a_ii + sum |a_ij| being the logarithmic infinity-norm.
template <int N>
double decay_shift(const matrix<double, N, N>& a) {
    double top = a(0, 0), lognorm = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < N; ++i) {
        double row = a(i, i);
        for (int j = 0; j < N; ++j)
            if (j != i) row += std::abs(a(i, j));
        top = std::max(top, a(i, i));
        lognorm = std::max(lognorm, row);
    }
    return std::min(0.0, std::max(top, lognorm - 700.0));
}

// s squarings of the Pade result, each entry held in the form that keeps
// its relative accuracy. Both forms, X and F = X - I, pass an error on
// alike (dX -> X dX + dX X); they differ only in the rounding each square
// adds. Off-diagonal entries are equal in both, and the plain sum
// (X X)_ij = sum_l x_il x_lj adds at most the rounding of its own terms,
// while the F form, 2 f_ij + sum_l f_il f_lj, cancels to nothing once the
// modes decay (f_ii -> -1): the former code's I + F squaring returned 0 for
// an entry of 1.9e-45. So off-diagonal entries square plainly. A diagonal
// entry near 1 is kept as f_ii, whose square 2 f + f^2 + sum_{l != i} x_il x_li
// rounds relative to f (a slow mode that rounds to 1 after scaling keeps its
// digits); the plain form x_ii^2 + ... rounds relative to x_ii^2 = 1 + 2 f + f^2,
// smaller than 2 |f| + f^2 once f < -1/4, where it takes over.
template <int N>
matrix<double, N, N> square_keeping_digits(const pade_result<double, N>& p, int s) {
    using M = matrix<double, N, N>;
    M x;                  // the matrix itself, diagonal included
    vector<double, N> f;  // its diagonal minus 1
    // From the Pade solve, a column of the ratio is accurate relative to
    // itself where the column has decayed, the difference from I where it
    // stays near e_j: take each column from the form in which it is smaller.
    for (int j = 0; j < N; ++j) {
        const bool slow = p.minus_identity.col(j).cwiseAbs().sum() < p.ratio.col(j).cwiseAbs().sum();
        x.col(j) = slow ? p.minus_identity.col(j) : p.ratio.col(j);
        if (slow) {
            f(j) = p.minus_identity(j, j);
            x(j, j) = 1.0 + f(j);
        } else {
            f(j) = p.ratio(j, j) - 1.0;
        }
    }
    for (int k = 0; k < s; ++k) {
        M q = x * x;
        for (int i = 0; i < N; ++i) {
            if (f(i) >= -0.25) {
                double c = 0.0;
                for (int l = 0; l < N; ++l)
                    if (l != i) c += x(i, l) * x(l, i);
                f(i) = f(i) * (2.0 + f(i)) + c;
                q(i, i) = 1.0 + f(i);
            } else {
                f(i) = q(i, i) - 1.0;
            }
        }
        x = q;
    }
    return x;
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
        const double mu = detail::decay_shift<N>(a);
        a.diagonal().array() -= mu;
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
        M e = detail::square_keeping_digits<N>(p, s);
        // undo the balancing: a = D^-1 A D, so exp(A) = D exp(a) D^-1
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) e(i, j) *= d(i) / d(j);
        if (mu < 0.0) {
            // two halves: exp(mu) alone underflows below mu = -745 while the
            // product may still be representable
            const double half = std::exp(0.5 * mu);
            e *= half;
            e *= half;
        }
        return e;
    }
}

}  // namespace sloop
