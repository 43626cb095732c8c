#pragma once
// Exact power-of-two balancing of a square matrix (Parlett-Reinsch), one
// home for the matrix exponential (sim/), the eigenvalues of the analysis
// layer, the modal ISE (cost/) and the ZOH conversions (ident/).

#include <sloop/core/types.hpp>

#include <Eigen/Core>

#include <cmath>

namespace sloop {
namespace detail {

// The column type of a square matrix type M: fixed size for a fixed-size M,
// dynamic with M's maximum otherwise (heap-free either way).
template <class M>
using column_of = Eigen::Matrix<typename M::Scalar, M::RowsAtCompileTime, 1, Eigen::ColMajor, M::MaxRowsAtCompileTime, 1>;

// Parlett-Reinsch balancing by powers of two: returns d with
// diag(d)^-1 M diag(d) better scaled; exact in floating point.
template <class M>
column_of<M> balance_matrix(M& m) {
    using S = typename M::Scalar;
    using std::abs;
    const Eigen::Index n = m.rows();
    column_of<M> d = column_of<M>::Ones(n);
    constexpr S radix = S(2);
    bool converged = false;
    for (int sweep = 0; sweep < 64 && !converged; ++sweep) {
        converged = true;
        for (Eigen::Index i = 0; i < n; ++i) {
            S c = S(0), r = S(0);
            for (Eigen::Index j = 0; j < n; ++j) {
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
vector<S, N> balance_in_place(matrix<S, N, N>& m) {
    return balance_matrix(m);
}

}  // namespace detail
}  // namespace sloop
