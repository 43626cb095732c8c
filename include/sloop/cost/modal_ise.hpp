#pragma once
// The modal form of a linear loop's error, e(t) = e_ss + sum_i g_i exp(l_i t),
// and the exact integral of its square over a piece of constant reference.
// Working mode by mode keeps each exponential separate, so poles that span
// ten decades neither overflow nor cancel against one another.

#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <complex>
#include <optional>

namespace sloop {
namespace detail {

// The modal sums run in extended precision: with poles ten decades apart
// the slow eigenpairs of the balanced matrix keep about three more digits.
using real_w = long double;
using cplx = std::complex<real_w>;

// (exp(z) - 1) / z, accurate near z = 0 where the quotient cancels.
inline cplx phi1(cplx z) {
    if (std::abs(z) < 0.5) {
        cplx term = 1.0L, sum = 1.0L;
        for (int k = 2; k < 40; ++k) {
            term *= z / static_cast<real_w>(k);
            sum += term;
            if (std::abs(term) < 1e-21L * std::abs(sum)) break;
        }
        return sum;
    }
    return (std::exp(z) - 1.0L) / z;
}

// The loop's model diagonalised after balancing: xi_hat = D^-1 xi = V alpha.
// Active states only; the max-size dynamic types keep it heap-free.
template <int N>
struct modal_loop {
    using cmat = Eigen::Matrix<cplx, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
    using cvec = Eigen::Matrix<cplx, Eigen::Dynamic, 1, 0, N, 1>;
    int n = 0;
    cvec lambda;   // poles
    cvec ce_v;     // ce D V: the error per unit of each modal coordinate
    cvec q;        // modal coordinates added per unit reference jump
    real_w e_ss = 0.0L;  // steady error per unit constant reference
    bool has_integrator = false;
    real_w condition = 0.0L;  // 1-norm condition number of V
};

// nullopt when the model is not diagonalisable to working accuracy
// (repeated or nearly repeated poles) or has a pole at s = 0.
template <int N>
std::optional<modal_loop<N>> make_modal(const linear_loop_model<N>& m, double max_condition = 1e10) {
    using rmat = Eigen::Matrix<real_w, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
    using rvec = Eigen::Matrix<real_w, Eigen::Dynamic, 1, 0, N, 1>;
    using out = modal_loop<N>;
    matrix<double, N, N> a = m.A;
    const vector<double, N> dscale = balance_in_place<double, N>(a);
    const int n = m.n;
    const rmat ab = a.topLeftCorner(n, n).template cast<real_w>();
    // Steady state per unit reference on the fixed-size matrix (inactive
    // states decoupled at -1 and at rest), in extended precision.
    using fmat = matrix<real_w, N, N>;
    using fvec = vector<real_w, N>;
    fmat af = a.template cast<real_w>();
    fvec bf = fvec::Zero(), jf = fvec::Zero(), cf = fvec::Zero();
    for (int i = 0; i < N; ++i) {
        if (i >= n) {
            af(i, i) = -1.0L;
            continue;
        }
        bf(i) = static_cast<real_w>(m.B(i) / dscale(i));
        jf(i) = static_cast<real_w>(m.jump(i) / dscale(i));
        cf(i) = static_cast<real_w>(m.ce(i) * dscale(i));
    }
    const Eigen::FullPivLU<fmat> alu(af);
    if (!alu.isInvertible()) return std::nullopt;
    const fvec s = -alu.solve(bf);
    const real_w anorm = af.cwiseAbs().colwise().sum().maxCoeff();
    const real_w resid = (af * s + bf).cwiseAbs().maxCoeff();
    if (!s.allFinite() || resid > 1e-8L * (anorm * s.cwiseAbs().maxCoeff() + bf.cwiseAbs().maxCoeff()))
        return std::nullopt;
    rvec js = rvec::Zero(n), cb = rvec::Zero(n);
    for (int i = 0; i < n; ++i) {
        js(i) = jf(i) - s(i);
        cb(i) = cf(i);
    }
    const Eigen::EigenSolver<rmat> es(ab, true);
    if (es.info() != Eigen::Success) return std::nullopt;
    const typename out::cmat v = es.eigenvectors();
    const Eigen::PartialPivLU<typename out::cmat> vlu(v);
    const typename out::cmat vinv = vlu.inverse();
    const real_w cond = v.cwiseAbs().colwise().sum().maxCoeff() * vinv.cwiseAbs().colwise().sum().maxCoeff();
    if (!std::isfinite(cond) || cond > static_cast<real_w>(max_condition)) return std::nullopt;
    out r;
    r.n = n;
    r.condition = cond;
    r.lambda = es.eigenvalues();
    r.ce_v = (cb.transpose().template cast<cplx>() * v).transpose();
    r.q = vinv * js.template cast<cplx>();
    r.has_integrator = m.integrator_index >= 0;
    // With an integrator the steady error is zero exactly (z' = e = 0).
    r.e_ss = r.has_integrator ? 0.0L : cf.dot(s) + static_cast<real_w>(m.de);
    return r;
}

// Integral of e^2 over [0, h) for e = es + sum g_i exp(l_i t); h may be +inf
// (then every pole must be in the open left half-plane and es == 0).
template <int N>
real_w modal_segment(const modal_loop<N>& ml, const typename modal_loop<N>::cvec& alpha, real_w es, real_w h) {
    const int n = ml.n;
    const bool inf = std::isinf(h);
    cplx cross = 0.0L, quad = 0.0L;
    for (int i = 0; i < n; ++i) {
        const cplx gi = ml.ce_v(i) * alpha(i);
        if (gi == cplx(0.0L)) continue;
        if (es != 0.0L) cross += gi * (inf ? -1.0L / ml.lambda(i) : h * phi1(ml.lambda(i) * h));
        for (int j = 0; j < n; ++j) {
            const cplx gj = ml.ce_v(j) * alpha(j);
            const cplx l = ml.lambda(i) + ml.lambda(j);
            quad += gi * gj * (inf ? -1.0L / l : h * phi1(l * h));
        }
    }
    const real_w tail = inf ? 0.0L : es * es * h;
    return tail + 2.0L * es * cross.real() + quad.real();
}

}  // namespace detail
}  // namespace sloop
