#pragma once
// Matrix exponential of a fixed-size matrix (or of a dynamic-size one with a
// fixed maximum size, heap-free, for callers that share one instantiation
// across sizes): exact power-of-two balancing,
// then scaling and squaring with the Pade approximant of the lowest degree
// that meets double precision (Higham, SIAM J. Matrix Anal. Appl. 26(4),
// 2005, Table 2.3 and Algorithm 2.3). The balancing keeps badly scaled
// plants such as the paper's (entries from 1 to 2e7) accurate; a shift takes
// out a common decay, and the squaring keeps each entry in the form that
// holds its relative accuracy, so that slow modes that round to 1 after
// scaling and modes that decayed to e^-100 and below are both accurate to
// the digits the problem allows (tests/sim/expm_mpfr_test.cpp).

#include <sloop/core/balance.hpp>
#include <sloop/core/types.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace sloop {
namespace detail {

// The algorithm below is written once over the matrix type M: a fixed-size
// matrix<double, N, N> (each size its own instantiation, fully unrolled) or a
// dynamic-size matrix with a fixed maximum (one instantiation for every size
// up to the maximum, no heap). Both run the same operations in the same order
// (column_of<M>, M's column type, is in core/balance.hpp).

// An uninitialised n x n matrix of type M (for a fixed size, n is its size).
template <class M>
M square_of_size(Eigen::Index n) {
    M m;
    m.resize(n, n);
    return m;
}

// The products of the algorithm. A fixed size keeps Eigen's operator* (as it
// always had); the dynamic-size type takes the coefficient-based product,
// whose result is the same sum of the same terms: operator* would compile
// Eigen's blocked GEMM kernels (seconds of compile time) for matrices of a
// few dozen rows at most, where blocking gains nothing.
template <class M>
M mul(const M& a, const M& b) {
    if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
        return a.lazyProduct(b);
    } else {
        return a * b;
    }
}

// LU with partial pivoting of a small square matrix (real or complex) in
// place: P a = L U with L unit lower, piv[k] the row swapped with row k.
// The unblocked elimination Eigen's PartialPivLU runs up to 16 rows (largest
// modulus pivot, column scaled by division, rank-one update) in plain loops,
// which compile in a fraction of its time; for the dynamic-size callers.
// False when a pivot is zero or not finite.
template <class Mat, class Piv>
bool small_lu_factor(Mat& lu, Piv& piv) {
    using std::abs;
    const Eigen::Index n = lu.rows();
    // coeffRef: these loops are the hot path of their callers, and operator()'s
    // bounds assertion (on unless NDEBUG) would double their time
    auto a = [&lu](Eigen::Index i, Eigen::Index j) -> auto& { return lu.coeffRef(i, j); };
    bool ok = true;
    for (Eigen::Index k = 0; k < n; ++k) {
        Eigen::Index p = k;
        auto best = abs(a(k, k));
        for (Eigen::Index i = k + 1; i < n; ++i)
            if (abs(a(i, k)) > best) {
                best = abs(a(i, k));
                p = i;
            }
        piv[static_cast<std::size_t>(k)] = p;
        if (!(best > 0) || !std::isfinite(best)) {
            ok = false;
            continue;
        }
        if (p != k)
            for (Eigen::Index j = 0; j < n; ++j) std::swap(a(k, j), a(p, j));
        for (Eigen::Index i = k + 1; i < n; ++i) a(i, k) /= a(k, k);
        for (Eigen::Index j = k + 1; j < n; ++j)
            for (Eigen::Index i = k + 1; i < n; ++i) a(i, j) -= a(i, k) * a(k, j);
    }
    return ok;
}

// x = a^-1 x (x a vector or a matrix of right-hand sides) from small_lu_factor's result.
template <class Mat, class Piv, class X>
void small_lu_solve(const Mat& lu, const Piv& piv, X& x) {
    const Eigen::Index n = lu.rows();
    auto l = [&lu](Eigen::Index i, Eigen::Index j) { return lu.coeff(i, j); };
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
        auto y = [&x, c](Eigen::Index i) -> auto& { return x.coeffRef(i, c); };
        for (Eigen::Index k = 0; k < n; ++k) std::swap(y(k), y(piv[static_cast<std::size_t>(k)]));
        // by columns of L and U (contiguous); each y(i) takes its terms in
        // the order of a row-by-row substitution
        for (Eigen::Index j = 0; j < n; ++j)
            for (Eigen::Index i = j + 1; i < n; ++i) y(i) -= l(i, j) * y(j);
        for (Eigen::Index j = n - 1; j >= 0; --j) {
            y(j) /= l(j, j);
            for (Eigen::Index i = 0; i < j; ++i) y(i) -= l(i, j) * y(j);
        }
    }
}

template <class M>
typename M::Scalar norm1_of(const M& m) {
    return m.cwiseAbs().colwise().sum().maxCoeff();
}

template <class S, int N>
S norm1(const matrix<S, N, N>& m) {
    return norm1_of(m);
}

// The Pade ratio r = (v - u)^-1 (v + u) and its difference from I,
// (v - u)^-1 (2 u), both from one factorization: the difference keeps
// entries near 1 exact, the ratio keeps entries near 0 exact.
template <class M>
struct pade_result {
    M ratio;
    M minus_identity;
};

template <class M>
pade_result<M> pade_solve(const M& u, const M& v) {
    using S = typename M::Scalar;
    if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
        // v - u is well conditioned for the degrees chosen (Higham 2005): a
        // zero pivot cannot occur for finite input
        M lu = v - u;
        std::array<Eigen::Index, static_cast<std::size_t>(M::MaxRowsAtCompileTime)> piv{};
        small_lu_factor(lu, piv);
        pade_result<M> r{v + u, S(2) * u};
        small_lu_solve(lu, piv, r.ratio);
        small_lu_solve(lu, piv, r.minus_identity);
        return r;
    } else {
        const Eigen::PartialPivLU<M> lu(v - u);
        return {lu.solve(v + u), lu.solve(S(2) * u)};
    }
}

template <class M, std::size_t K>
pade_result<M> pade_low(const M& a, const std::array<double, K>& b) {
    using S = typename M::Scalar;
    const Eigen::Index n = a.rows();
    const M id = M::Identity(n, n);
    const M a2 = mul<M>(a, a);
    M u_even = M::Zero(n, n);  // sum of odd-index terms / a
    M v = M::Zero(n, n);
    M power = id;  // a^(2j)
    for (std::size_t j = 0; 2 * j < K; ++j) {
        v += S(b[2 * j]) * power;
        if (2 * j + 1 < K) u_even += S(b[2 * j + 1]) * power;
        power = mul<M>(power, a2);
    }
    const M u = mul<M>(a, u_even);
    return pade_solve<M>(u, v);
}

template <class M>
pade_result<M> pade13(const M& a) {
    using S = typename M::Scalar;
    constexpr std::array<double, 14> b{64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                                       1187353796428800.0,  129060195264000.0,   10559470521600.0,
                                       670442572800.0,      33522128640.0,       1323241920.0,
                                       40840800.0,          960960.0,            16380.0,
                                       182.0,               1.0};
    const Eigen::Index n = a.rows();
    const M id = M::Identity(n, n);
    const M a2 = mul<M>(a, a);
    const M a4 = mul<M>(a2, a2);
    const M a6 = mul<M>(a4, a2);
    const M u = mul<M>(a, M(mul<M>(a6, M(S(b[13]) * a6 + S(b[11]) * a4 + S(b[9]) * a2)) + S(b[7]) * a6 +
                           S(b[5]) * a4 + S(b[3]) * a2 + S(b[1]) * id));
    const M v = mul<M>(a6, M(S(b[12]) * a6 + S(b[10]) * a4 + S(b[8]) * a2)) + S(b[6]) * a6 + S(b[4]) * a4 +
                S(b[2]) * a2 + S(b[0]) * id;
    return pade_solve<M>(u, v);
}

// exp(A) = exp(mu) exp(A - mu I). When every mode decays, shifting by the
// largest diagonal entry takes the common decay out as one scalar: the
// slowest modes then sit near 0, where the Pade approximant does not cancel
// and the squaring keeps them to their own precision. mu <= 0 keeps every
// entry of exp(A - mu I) at least as large as that of exp(A) (nothing
// underflows that the result needs), and mu >= lognorm - 700 bounds
// ||exp(A - mu I)|| by exp(700) (nothing overflows), lognorm = max over rows
// of a_ii + sum |a_ij| being the logarithmic infinity-norm.
template <class M>
double decay_shift(const M& a) {
    const Eigen::Index n = a.rows();
    double top = a(0, 0), lognorm = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < n; ++i) {
        double row = a(i, i);
        for (Eigen::Index j = 0; j < n; ++j)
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
template <class M>
M square_keeping_digits(const pade_result<M>& p, int s) {
    const Eigen::Index n = p.ratio.rows();
    M x = square_of_size<M>(n);   // the matrix itself, diagonal included
    column_of<M> f;               // its diagonal minus 1
    f.resize(n);
    // From the Pade solve, a column of the ratio is accurate relative to
    // itself where the column has decayed, the difference from I where it
    // stays near e_j: take each column from the form in which it is smaller.
    for (Eigen::Index j = 0; j < n; ++j) {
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
        M q = mul<M>(x, x);
        for (Eigen::Index i = 0; i < n; ++i) {
            if (f(i) >= -0.25) {
                double c = 0.0;
                for (Eigen::Index l = 0; l < n; ++l)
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

// exp(a) for a square matrix of double of type M (non-empty).
template <class M>
M expm_of(M a) {
    const Eigen::Index n = a.rows();
    if (!all_finite(a)) throw std::domain_error("expm: the matrix has a non-finite entry");
    const column_of<M> d = balance_matrix(a);
    const double mu = decay_shift(a);
    a.diagonal().array() -= mu;
    const double nrm = norm1_of(a);
    pade_result<M> p;
    int s = 0;
    if (nrm <= 1.495585217958292e-2) {
        p = pade_low<M>(a, std::array<double, 4>{120, 60, 12, 1});
    } else if (nrm <= 2.539398330063230e-1) {
        p = pade_low<M>(a, std::array<double, 6>{30240, 15120, 3360, 420, 30, 1});
    } else if (nrm <= 9.504178996162932e-1) {
        p = pade_low<M>(a, std::array<double, 8>{17297280, 8648640, 1995840, 277200, 25200, 1512, 56, 1});
    } else if (nrm <= 2.097847961257068) {
        p = pade_low<M>(a, std::array<double, 10>{17643225600.0, 8821612800.0, 2075673600.0, 302702400.0,
                                                   30270240.0, 2162160.0, 110880.0, 3960.0, 90.0, 1.0});
    } else {
        s = std::max(0, static_cast<int>(std::ceil(std::log2(nrm / 5.371920351148152))));
        p = pade13<M>(M(a * std::ldexp(1.0, -s)));
    }
    M e = square_keeping_digits<M>(p, s);
    // undo the balancing: a = D^-1 A D, so exp(A) = D exp(a) D^-1
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) e(i, j) *= d(i) / d(j);
    if (mu < 0.0) {
        // two halves: exp(mu) alone underflows below mu = -745 while the
        // product may still be representable
        const double half = std::exp(0.5 * mu);
        e *= half;
        e *= half;
    }
    return e;
}

}  // namespace detail

// exp(a) for a square matrix of double (or float, computed in double): a
// fixed-size one, or a dynamic-size one with a fixed maximum size (no heap;
// one instantiation serves every size up to the maximum). Throws on
// non-finite input, and on a non-square or empty dynamic-size one.
template <class Derived>
[[nodiscard]] auto expm(const Eigen::MatrixBase<Derived>& a_in) {
    using S = typename Derived::Scalar;
    constexpr int R = Derived::RowsAtCompileTime, C = Derived::ColsAtCompileTime;
    constexpr int MR = Derived::MaxRowsAtCompileTime, MC = Derived::MaxColsAtCompileTime;
    static_assert((R != Eigen::Dynamic && R == C) ||
                      (R == Eigen::Dynamic && C == Eigen::Dynamic && MR != Eigen::Dynamic && MR == MC),
                  "expm takes a fixed-size square matrix, or a dynamic-size one with a fixed and equal "
                  "maximum number of rows and columns (Eigen::Matrix<S, Dynamic, Dynamic, 0, M, M>)");
    if constexpr (!std::is_same_v<S, double>) {
        return expm(a_in.template cast<double>().eval()).template cast<S>().eval();
    } else {
        using M = Eigen::Matrix<double, R, R, Eigen::ColMajor, MR, MR>;
        if constexpr (R == Eigen::Dynamic) {
            if (a_in.rows() != a_in.cols() || a_in.rows() == 0)
                throw std::invalid_argument("expm: the matrix is " + std::to_string(a_in.rows()) + " x " +
                                            std::to_string(a_in.cols()) + ", expected a non-empty square matrix");
        }
        return detail::expm_of<M>(M(a_in));
    }
}

}  // namespace sloop
