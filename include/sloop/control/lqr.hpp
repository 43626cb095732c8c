#pragma once
// Linear-quadratic regulator gains and the steady-state Kalman gain, from
// the algebraic Riccati equations on fixed-size matrices:
//   continuous  A'X + XA - XBR^-1B'X + Q = 0      (lqr, K = R^-1 B'X)
//   discrete    X = A'XA - A'XB(R + B'XB)^-1 B'XA + Q   (dlqr, K = (R + B'XB)^-1 B'XA)
// The discrete equation is solved by the structure-preserving doubling
// algorithm (Chu, Fan, Lin & Wang, 2004), which converges quadratically
// from X0 = Q with no stabilizing start; the continuous one by the matrix
// sign function of the Hamiltonian with determinant scaling (Roberts 1980,
// Byers 1987). Each result carries the Riccati residual relative to the
// size of its terms, so a caller can see how well the equation holds.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/balance.hpp>
#include <sloop/core/types.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sloop {

template <int N, int M>
struct riccati_result {
    matrix<double, N, N> X;  // the stabilizing solution, symmetric
    matrix<double, M, N> K;  // the gain: u = -K x (lqr, dlqr); for kalman_gain, see there
    double residual = 0.0;   // ||Riccati(X)|| / (||Q|| + ||A'X|| + ...): how well the equation holds
    int iterations = 0;
};

namespace detail {

// Q symmetric positive semidefinite, R symmetric positive definite.
template <int N, int M>
Eigen::LLT<matrix<double, M, M>> check_weights(const char* who, const matrix<double, N, N>& Q, const matrix<double, M, M>& R) {
    require_finite_entries(who, "Q", Q, "a finite entry");
    require_finite_entries(who, "R", R, "a finite entry");
    const double qs = Q.cwiseAbs().maxCoeff(), rs = R.cwiseAbs().maxCoeff();
    if ((Q - Q.transpose()).cwiseAbs().maxCoeff() > 1e-12 * qs)
        throw std::invalid_argument(std::string(who) + ": Q must be symmetric");
    if ((R - R.transpose()).cwiseAbs().maxCoeff() > 1e-12 * rs)
        throw std::invalid_argument(std::string(who) + ": R must be symmetric");
    const Eigen::SelfAdjointEigenSolver<matrix<double, N, N>> q(Q, Eigen::EigenvaluesOnly);
    if (q.eigenvalues().minCoeff() < -1e-12 * std::max(qs, 1e-300))
        throw std::invalid_argument(std::string(who) + ": Q must be positive semidefinite (smallest eigenvalue " +
                                    format_number(q.eigenvalues().minCoeff()) + ")");
    const Eigen::LLT<matrix<double, M, M>> r(R);
    if (r.info() != Eigen::Success || !(R.diagonal().minCoeff() > 0.0))
        throw std::invalid_argument(std::string(who) + ": R must be positive definite");
    return r;
}

[[noreturn]] inline void no_stabilizing_solution(const char* who) {
    throw std::domain_error(std::string(who) +
                            ": the Riccati equation has no stabilizing solution: (A, B) is not stabilizable, or "
                            "(A, Q) has an unobservable mode on the stability boundary");
}

// The checks both equations share, and G = B R^-1 B'.
template <int N, int M>
struct riccati_setup {
    Eigen::LLT<matrix<double, M, M>> r;
    matrix<double, N, N> G;
    riccati_setup(const char* who, const matrix<double, N, N>& A, const matrix<double, N, M>& B,
                  const matrix<double, N, N>& Q, const matrix<double, M, M>& R)
        : r((require_finite_entries(who, "A", A, "a finite entry"), require_finite_entries(who, "B", B, "a finite entry"),
             check_weights<N, M>(who, Q, R))),
          G(B * r.solve(B.transpose())) {}
};

template <int N, int M>
[[nodiscard]] riccati_result<N, M> solve_dare(const char* who, const matrix<double, N, N>& A, const matrix<double, N, M>& B,
                                              const matrix<double, N, N>& Q, const matrix<double, M, M>& R) {
    const riccati_setup<N, M> in(who, A, B, Q, R);
    using mat = matrix<double, N, N>;
    const mat I = mat::Identity();
    mat Ak = A, Gk = in.G, Hk = Q;
    riccati_result<N, M> res;
    bool converged = false;
    for (int it = 1; it <= 100 && !converged; ++it) {
        const Eigen::PartialPivLU<mat> w(I + Gk * Hk);
        // I + G H grows ill-conditioned as G and H converge, harmlessly (A_k
        // goes to 0): only an exactly singular or non-finite one stops here;
        // the closed loop is checked at the end.
        if (!(w.rcond() > 0.0)) detail::no_stabilizing_solution(who);
        const mat WA = w.solve(Ak);                     // (I + G H)^-1 A
        const mat WG = w.solve(Gk);                     // (I + G H)^-1 G
        const mat Hn = Hk + Ak.transpose() * Hk * WA;  // H + A' H (I + G H)^-1 A
        Gk = Gk + Ak * WG * Ak.transpose();
        Ak = Ak * WA;
        if (!all_finite(Hn) || !all_finite(Gk)) detail::no_stabilizing_solution(who);
        converged = (Hn - Hk).cwiseAbs().maxCoeff() <= 1e-15 * Hn.cwiseAbs().maxCoeff();
        Hk = Hn;
        res.iterations = it;
    }
    if (!converged) detail::no_stabilizing_solution(who);
    res.X = 0.5 * (Hk + Hk.transpose());
    const matrix<double, M, M> S = R + B.transpose() * res.X * B;
    res.K = S.llt().solve(B.transpose() * res.X * A);
    const mat AX = A.transpose() * res.X * A;
    const mat F = AX - A.transpose() * res.X * B * res.K + Q - res.X;
    res.residual = F.cwiseAbs().maxCoeff() /
                   (Q.cwiseAbs().maxCoeff() + AX.cwiseAbs().maxCoeff() + res.X.cwiseAbs().maxCoeff());
    const Eigen::EigenSolver<mat> cl(A - B * res.K, false);
    if (!(cl.eigenvalues().cwiseAbs().maxCoeff() < 1.0)) detail::no_stabilizing_solution(who);
    return res;
}

template <int N, int M>
[[nodiscard]] riccati_result<N, M> solve_care(const char* who, const matrix<double, N, N>& A, const matrix<double, N, M>& B,
                                              const matrix<double, N, N>& Q, const matrix<double, M, M>& R) {
    const riccati_setup<N, M> in(who, A, B, Q, R);
    const auto& rl = in.r;
    const auto& G = in.G;
    using mat = matrix<double, N, N>;
    using ham = matrix<double, 2 * N, 2 * N>;
    ham Z;
    Z << A, -G, -Q, -A.transpose();
    riccati_result<N, M> res;
    bool converged = false;
    for (int it = 1; it <= 100 && !converged; ++it) {
        const Eigen::PartialPivLU<ham> lu(Z);
        if (!std::isfinite(lu.rcond()) || lu.rcond() < 1e-15) detail::no_stabilizing_solution(who);
        // Determinant scaling |det Z|^(-1/2N), from the LU's diagonal in logs.
        double log_det = 0.0;
        for (int i = 0; i < 2 * N; ++i) log_det += std::log(std::abs(lu.matrixLU()(i, i)));
        const double c = std::exp(-log_det / (2.0 * N));
        const ham Zn = 0.5 * (c * Z + lu.inverse() / c);
        if (!all_finite(Zn)) detail::no_stabilizing_solution(who);
        converged = (Zn - Z).cwiseAbs().maxCoeff() <= 1e-13 * Zn.cwiseAbs().maxCoeff();
        Z = Zn;
        res.iterations = it;
    }
    if (!converged) detail::no_stabilizing_solution(who);
    // sign(H) = W: the stable invariant subspace gives [W12; W22 + I] X = -[W11 + I; W21].
    matrix<double, 2 * N, N> lhs, rhs;
    lhs << Z.template topRightCorner<N, N>(), Z.template bottomRightCorner<N, N>() + mat::Identity();
    rhs << Z.template topLeftCorner<N, N>() + mat::Identity(), Z.template bottomLeftCorner<N, N>();
    const Eigen::ColPivHouseholderQR<matrix<double, 2 * N, N>> qr(lhs);
    if (qr.rank() < N) detail::no_stabilizing_solution(who);
    const mat X = -qr.solve(rhs);
    res.X = 0.5 * (X + X.transpose());
    res.K = rl.solve(B.transpose() * res.X);
    const mat AX = A.transpose() * res.X;
    const mat F = AX + AX.transpose() - res.X * G * res.X + Q;
    res.residual = F.cwiseAbs().maxCoeff() / (Q.cwiseAbs().maxCoeff() + 2.0 * AX.cwiseAbs().maxCoeff() +
                                               (res.X * G * res.X).cwiseAbs().maxCoeff());
    const Eigen::EigenSolver<mat> cl(A - B * res.K, false);
    if (!(cl.eigenvalues().real().maxCoeff() < 0.0)) detail::no_stabilizing_solution(who);
    return res;
}

// Both equations are solved in the coordinates x = D xb that balance A (D
// diagonal, powers of two: exact): A -> D^-1 A D, B -> D^-1 B, Q -> D Q D,
// then X = D^-1 Xb D^-1 and K = Kb D^-1. A state in micrometres beside one
// in volts no longer costs the solver its digits; the residual is that of
// the balanced equation.
template <int N, int M, class Solve>
[[nodiscard]] riccati_result<N, M> balanced_riccati(const char* who, const matrix<double, N, N>& A,
                                                    const matrix<double, N, M>& B, const matrix<double, N, N>& Q,
                                                    const matrix<double, M, M>& R, Solve solve) {
    require_finite_entries(who, "A", A, "a finite entry");
    matrix<double, N, N> Ab = A;
    const vector<double, N> d = balance_matrix(Ab);
    const vector<double, N> di = d.cwiseInverse();
    const matrix<double, N, M> Bb = di.asDiagonal() * B;
    const matrix<double, N, N> Qb = d.asDiagonal() * Q * d.asDiagonal();
    riccati_result<N, M> r = solve(who, Ab, Bb, Qb, R);
    r.X = di.asDiagonal() * r.X * di.asDiagonal();
    r.K = r.K * di.asDiagonal();
    return r;
}
}  // namespace detail

// The discrete-time LQR: u[k] = -K x[k] minimizes sum x'Qx + u'Ru for
// x[k+1] = A x[k] + B u[k] (MATLAB's dlqr).
template <int N, int M>
[[nodiscard]] riccati_result<N, M> dlqr(const matrix<double, N, N>& A, const matrix<double, N, M>& B,
                                        const matrix<double, N, N>& Q, const matrix<double, M, M>& R) {
    return detail::balanced_riccati<N, M>("dlqr", A, B, Q, R, [](const char* w, const auto& a, const auto& b, const auto& q,
                                                                  const auto& r) { return detail::solve_dare<N, M>(w, a, b, q, r); });
}

// The continuous-time LQR: u = -K x minimizes the integral of x'Qx + u'Ru
// for dx/dt = A x + B u (MATLAB's lqr).
template <int N, int M>
[[nodiscard]] riccati_result<N, M> lqr(const matrix<double, N, N>& A, const matrix<double, N, M>& B,
                                       const matrix<double, N, N>& Q, const matrix<double, M, M>& R) {
    return detail::balanced_riccati<N, M>("lqr", A, B, Q, R, [](const char* w, const auto& a, const auto& b, const auto& q,
                                                                 const auto& r) { return detail::solve_care<N, M>(w, a, b, q, r); });
}

// The steady-state Kalman gain of x[k+1] = A x + w, y = C x + v with
// process noise covariance W and measurement noise covariance V: the dual
// of dlqr. res.X is the prior covariance P; res.K is returned transposed
// into the observer gain L = A P C' (C P C' + V)^-1 (predictor form,
// x^[k+1] = A x^[k] + B u[k] + L (y[k] - C x^[k])), of size N x Ny.
template <int N, int Ny>
struct kalman_result {
    matrix<double, N, N> P;   // steady-state prior error covariance
    matrix<double, N, Ny> L;  // predictor gain
    double residual = 0.0;
};

template <int N, int Ny>
[[nodiscard]] kalman_result<N, Ny> kalman_gain(const matrix<double, N, N>& A, const matrix<double, Ny, N>& C,
                                               const matrix<double, N, N>& W, const matrix<double, Ny, Ny>& V) {
    const riccati_result<N, Ny> d = detail::balanced_riccati<N, Ny>(
        "kalman_gain", matrix<double, N, N>(A.transpose()), matrix<double, N, Ny>(C.transpose()), W, V,
        [](const char* w, const auto& a, const auto& b, const auto& q, const auto& r) {
            return detail::solve_dare<N, Ny>(w, a, b, q, r);
        });
    // dlqr's K = (V + C P C')^-1 C P A' is L' for the predictor.
    return {d.X, d.K.transpose(), d.residual};
}

}  // namespace sloop
