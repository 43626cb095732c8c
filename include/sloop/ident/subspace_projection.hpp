#pragma once
// The projection N4SID and MOESP take the extended observability matrix
// from: the block Hankel matrix of the RMS-scaled data (its block rows chosen
// and checked against the record length), its LQ factor (Householder QR of
// the transpose, never the normal equations), and the SVD of the projection
// weighted as subspace_weighting says.

#include <sloop/ident/subspace_options.hpp>

#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sloop {
namespace detail {

inline int max_block_rows(Eigen::Index n, Eigen::Index nu, Eigen::Index ny) {
    return static_cast<int>((n + 1) / (2 * (nu + ny + 1)));
}

inline int choose_block_rows(int requested, int order, Eigen::Index n, Eigen::Index nu, Eigen::Index ny,
                             const char* who) {
    const int cap = max_block_rows(n, nu, ny);
    const int i = requested > 0 ? requested : std::min(std::min(2 * order, order + 10), cap);
    if (requested < 0) throw std::invalid_argument(std::string(who) + ": block_rows must be positive (or 0 for the default)");
    if (i > cap)
        throw std::invalid_argument(std::string(who) + ": " + std::to_string(i) + " block rows need at least " +
                                    std::to_string(2 * i * (nu + ny + 1) - 1) + " samples, the record has " +
                                    std::to_string(n));
    if (i <= order)
        throw std::invalid_argument(std::string(who) + ": the order (" + std::to_string(order) +
                                    ") must be smaller than the number of block rows (" + std::to_string(i) +
                                    "); give more block rows or a longer record");
    return i;
}

// Per-channel RMS, so that volts and micrometres weigh alike in the SVD.
inline Eigen::VectorXd channel_rms(const Eigen::MatrixXd& m, const char* who, const char* what) {
    Eigen::VectorXd s = (m.colwise().squaredNorm() / static_cast<double>(m.rows())).cwiseSqrt().transpose();
    for (Eigen::Index j = 0; j < s.size(); ++j)
        if (!(s(j) > 0.0))
            throw std::invalid_argument(std::string(who) + ": " + what + " channel " + std::to_string(j) +
                                        " is identically zero");
    return s;
}

struct projection {
    Eigen::MatrixXd left;           // left singular vectors of the weighted projection
    Eigen::VectorXd singular_values;
    Eigen::MatrixXd unweight;       // W1^-1 (empty: W1 = I); the observability matrix is W1^-1 U1 S1^(1/2)
};

// The lower-triangular factor L of H = L Q' for the block Hankel matrix H of
// the scaled data us (N x m), ys (N x l), rows ordered [Uf; Up; Yp; Yf] so
// that the past Wp = [Up; Yp] is one contiguous block. Templates although
// only MatrixXd reaches them: the QR and the SVDs are then instantiated by the
// translation units that identify, not by every one that includes sloop.hpp
// (they cost the compiler tens of seconds).
template <class DU, class DY>
Eigen::MatrixXd hankel_lq(const Eigen::MatrixBase<DU>& us, const Eigen::MatrixBase<DY>& ys, int i) {
    const Eigen::Index m = us.cols(), l = ys.cols();
    const Eigen::Index j = us.rows() - 2 * i + 1;
    const Eigen::Index mi = m * i, li = l * i, r = 2 * (mi + li);
    Eigen::MatrixXd ht(j, r);  // the block Hankel matrix, transposed
    for (Eigen::Index t = 0; t < j; ++t) {
        for (Eigen::Index k = 0; k < i; ++k) {
            ht.block(t, k * m, 1, m) = us.row(t + i + k);
            ht.block(t, mi + k * m, 1, m) = us.row(t + k);
            ht.block(t, 2 * mi + k * l, 1, l) = ys.row(t + k);
            ht.block(t, 2 * mi + li + k * l, 1, l) = ys.row(t + i + k);
        }
    }
    ht /= std::sqrt(static_cast<double>(j));
    Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(ht);  // in place: the Hankel matrix can be large
    return qr.matrixQR().topRows(r).template triangularView<Eigen::Upper>().toDenseMatrix().transpose();
}

// The SVD of the projection weighted as asked (not automatic), from L.
template <class DL>
projection weighted_projection(const Eigen::MatrixBase<DL>& lower, Eigen::Index m, Eigen::Index l, int i,
                               subspace_weighting weighting, double rcond) {
    const Eigen::Index mi = m * i, li = l * i;
    const Eigen::Index p1 = mi, p2 = mi + li, p3 = li;
    const Eigen::MatrixXd l32 = lower.block(p1 + p2, p1, p3, p2);
    Eigen::MatrixXd o, unweight;
    if (weighting == subspace_weighting::none) {
        // Oblique projection of Yf along Uf on Wp: L32 L22^+ [L21 L22].
        // L22^+ by a complete orthogonal decomposition: the same minimum-norm
        // solve as through its SVD, at a tenth of the cost.
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod22(lower.block(p1, p1, p2, p2));
        if (rcond > 0.0) cod22.setThreshold(rcond);
        const Eigen::MatrixXd coeff = cod22.solve(l32.transpose()).transpose();  // L32 L22^+
        o = coeff * lower.block(p1, 0, p2, p1 + p2);
    } else {
        o = l32;  // Yf projected on the complement of Uf, restricted to the past
        if (weighting == subspace_weighting::cva) {
            // [L32 L33] F' = Yf P / sqrt(j): its SVD U S V' gives (Yf P Yf' / j)^(1/2) = U S U'.
            const Eigen::MatrixXd f = lower.block(p1 + p2, p1, p3, p2 + p3);
            Eigen::JacobiSVD<Eigen::MatrixXd> sf(f, Eigen::ComputeThinU);
            const Eigen::VectorXd& sv = sf.singularValues();
            if (sv(p3 - 1) > 1e-8 * sv(0)) {
                o = sf.matrixU() * sv.cwiseInverse().asDiagonal() * sf.matrixU().transpose() * l32;
                unweight = sf.matrixU() * sv.asDiagonal() * sf.matrixU().transpose();
            }
        }
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(o, Eigen::ComputeThinU);
    return {svd.matrixU(), svd.singularValues(), unweight};
}

}  // namespace detail
}  // namespace sloop
