#pragma once
// The modal form of a linear loop's error, e(t) = e_ss + sum_i g_i exp(l_i t),
// and the exact integral of its square over a piece of constant reference.
// Working mode by mode keeps each exponential separate, so poles that span
// ten decades neither overflow nor cancel against one another.
// Compile cost: the heavy linear algebra (a long-double eigen-decomposition
// with eigenvectors, two LU factorisations) runs on dynamic-size matrices of
// one fixed capacity, instantiated once whatever the loop sizes of a program
// (each size of its own used to cost 20-40 s of compile time); the LU
// factorisations are plain loops (sim/expm.hpp's small LU) rather than
// Eigen's PartialPivLU, and make_modal<N> only copies the active block in.

#include <sloop/core/balance.hpp>
#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <optional>
#include <utility>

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

// Loops of up to this many states (plant states + integrator + derivative
// filter) share the one instantiation of exact_ise's linear algebra.
inline constexpr int exact_ise_capacity = 16;

using wmat = Eigen::Matrix<real_w, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, exact_ise_capacity, exact_ise_capacity>;
using wvec = Eigen::Matrix<real_w, Eigen::Dynamic, 1, Eigen::ColMajor, exact_ise_capacity, 1>;
using wcmat = Eigen::Matrix<cplx, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, exact_ise_capacity, exact_ise_capacity>;
using wcvec = Eigen::Matrix<cplx, Eigen::Dynamic, 1, Eigen::ColMajor, exact_ise_capacity, 1>;
using lu_pivots = std::array<Eigen::Index, static_cast<std::size_t>(exact_ise_capacity)>;

template <int N>
constexpr void check_exact_ise_size() {
    static_assert(N <= exact_ise_capacity,
                  "exact_ise takes loops of at most 16 states (plant states + integrator + derivative "
                  "filter): the capacity sloop::detail::exact_ise_capacity of cost/modal_ise.hpp");
}

// The loop's model diagonalised after balancing: xi_hat = D^-1 xi = V alpha.
// Active states only; the capacity-sized dynamic types keep it heap-free.
struct modal_form {
    using cmat = wcmat;
    using cvec = wcvec;
    int n = 0;
    cvec lambda;   // poles
    cvec ce_v;     // ce D V: the error per unit of each modal coordinate
    cvec q;        // modal coordinates added per unit reference jump
    real_w e_ss = 0.0L;  // steady error per unit constant reference
    bool has_integrator = false;
    real_w condition = 0.0L;  // 1-norm condition number of V
};

template <int N>
using modal_loop = modal_form;

// The modal form from the balanced, graded active block (ab, bb, jb, cb, de
// as in linear_loop_model). A template with nothing to deduce so that it is
// compiled only where exact_ise is used, once per program.
template <class = void>
std::optional<modal_form> modal_from_balanced(const wmat& ab, const wvec& bb, const wvec& jb, const wvec& cb,
                                              real_w de, bool has_integrator, double max_condition) {
    const Eigen::Index n = ab.rows();
    // Steady state per unit reference, with one step of refinement. Partial
    // pivoting (sim/expm.hpp's small LU, the elimination Eigen's
    // PartialPivLU runs at these sizes) and a residual test rather than FullPivLU's rank decision,
    // whose threshold (eps times the largest pivot) calls graded matrices
    // with pivots twelve decades apart singular.
    wmat alu = ab;
    lu_pivots apiv{};
    if (!small_lu_factor(alu, apiv)) return std::nullopt;
    wvec s = -bb;
    small_lu_solve(alu, apiv, s);
    wvec resid_v = ab.lazyProduct(s) + bb;
    small_lu_solve(alu, apiv, resid_v);
    s -= resid_v;
    const real_w anorm = ab.cwiseAbs().colwise().sum().maxCoeff();
    const real_w resid = (ab.lazyProduct(s) + bb).cwiseAbs().maxCoeff();
    if (!s.allFinite() || resid > 1e-8L * (anorm * s.cwiseAbs().maxCoeff() + bb.cwiseAbs().maxCoeff()))
        return std::nullopt;
    const wvec js = jb - s;
    // Eigen's solver, compiled once for the capacity type (about 13 s at -O2,
    // most of what exact_ise costs to compile now). A plain-loop Francis QR
    // compiles in a second but lost a digit on the stiffest random loops.
    const Eigen::EigenSolver<wmat> es(ab, true);
    if (es.info() != Eigen::Success) return std::nullopt;
    const wcmat v = es.eigenvectors();
    // V^-1 column by column from one factorisation
    wcmat vlu = v;
    lu_pivots vpiv{};
    if (!small_lu_factor(vlu, vpiv)) return std::nullopt;
    wcmat vinv = wcmat::Identity(n, n);
    small_lu_solve(vlu, vpiv, vinv);
    const real_w cond = v.cwiseAbs().colwise().sum().maxCoeff() * vinv.cwiseAbs().colwise().sum().maxCoeff();
    if (!std::isfinite(cond) || cond > static_cast<real_w>(max_condition)) return std::nullopt;
    modal_form r;
    r.n = static_cast<int>(n);
    r.condition = cond;
    r.lambda = es.eigenvalues();
    r.ce_v = wcvec::Zero(n);
    r.q = wcvec::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) {
            r.ce_v(i) += cb(j) * v(j, i);
            r.q(i) += vinv(i, j) * js(j);
        }
    r.has_integrator = has_integrator;
    // With an integrator the steady error is zero exactly (z' = e = 0).
    r.e_ss = has_integrator ? 0.0L : cb.dot(s) + de;
    return r;
}

// The order in which the states enter the eigen-decomposition: fastest
// first, by the 1-norm of their row of the balanced matrix. The Hessenberg QR
// iteration keeps the small eigenvalues of a matrix graded this way (large
// entries top left) to high relative accuracy; graded the other way, the
// slow poles of a loop with a fast derivative filter come out with an
// absolute error of eps |A|: on the paper's loop (filter pole -1.8e13 rad/s
// at tf = 1e-8, slow poles of a few rad/s) 3e-6 of the ISE against 3e-11.
template <int N>
std::array<int, N> grading_order(const matrix<double, N, N>& a, int n) {
    std::array<int, N> order{};
    std::array<double, N> weight{};
    for (int i = 0; i < N; ++i) {
        order[static_cast<std::size_t>(i)] = i;
        weight[static_cast<std::size_t>(i)] = a.row(i).cwiseAbs().sum();
    }
    // insertion sort of the active states: N is a handful, and it is stable
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && weight[static_cast<std::size_t>(order[static_cast<std::size_t>(j)])] >
                                     weight[static_cast<std::size_t>(order[static_cast<std::size_t>(j - 1)])];
             --j)
            std::swap(order[static_cast<std::size_t>(j)], order[static_cast<std::size_t>(j - 1)]);
    return order;
}

// nullopt when the model is not diagonalisable to working accuracy
// (repeated or nearly repeated poles) or has a pole at s = 0.
template <int N>
std::optional<modal_form> make_modal(const linear_loop_model<N>& m, double max_condition = 1e10) {
    check_exact_ise_size<N>();
    matrix<double, N, N> a = m.A;
    const vector<double, N> dscale = balance_in_place<double, N>(a);
    const int n = m.n;
    if (n == 0) return std::nullopt;
    const std::array<int, N> order = grading_order<N>(a, n);
    // The active states of the balanced model, fastest first, in extended precision.
    wmat ab(n, n);
    wvec bb(n), jb(n), cb(n);
    for (int i = 0; i < n; ++i) {
        const int oi = order[static_cast<std::size_t>(i)];
        for (int j = 0; j < n; ++j) ab(i, j) = static_cast<real_w>(a(oi, order[static_cast<std::size_t>(j)]));
        bb(i) = static_cast<real_w>(m.B(oi) / dscale(oi));
        jb(i) = static_cast<real_w>(m.jump(oi) / dscale(oi));
        cb(i) = static_cast<real_w>(m.ce(oi) * dscale(oi));
    }
    return modal_from_balanced(ab, bb, jb, cb, static_cast<real_w>(m.de), m.integrator_index >= 0, max_condition);
}

// Integral of e^2 over [0, h) for e = es + sum g_i exp(l_i t); h may be +inf
// (then every pole must be in the open left half-plane and es == 0).
template <class = void>
real_w modal_segment(const modal_form& ml, const wcvec& alpha, real_w es, real_w h) {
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

// The modal method of exact_ise: the one walk over the reference
// (exact_ise.hpp) hands it the pieces of constant reference in order. One
// class for every loop size (a template only so that it is compiled where used).
template <class = void>
class modal_method {
public:
    using cvec = wcvec;
    explicit modal_method(const modal_form& ml) : ml_(&ml), alpha_(cvec::Zero(ml.n)) {}

    // The reference jumps by dr to r, then holds for h seconds (h = +inf: the
    // infinite tail). False once the cost is +inf (unstable, a steady error
    // over an infinite time, or overflow).
    bool piece(double dr, double r, double h) {
        const modal_form& ml = *ml_;
        alpha_ += ml.q * static_cast<real_w>(dr);
        const real_w es = ml.e_ss * static_cast<real_w>(r);
        const bool tail = std::isinf(h);
        if (tail) {
            for (int i = 0; i < ml.n; ++i)
                if (!(ml.lambda(i).real() < 0.0L)) return false;
            if (es != 0.0L) return false;
        }
        sum_ += modal_segment(ml, alpha_, es, static_cast<real_w>(h));
        if (!std::isfinite(sum_)) return false;
        if (!tail)
            for (int i = 0; i < ml.n; ++i) alpha_(i) *= std::exp(ml.lambda(i) * static_cast<real_w>(h));
        return true;
    }
    // Rounding can leave a cost that is zero in exact arithmetic a few ulps negative.
    [[nodiscard]] double total() const { return sum_ < 0.0L ? 0.0 : static_cast<double>(sum_); }

private:
    const modal_form* ml_;
    cvec alpha_;
    real_w sum_ = 0.0L;
};

}  // namespace detail
}  // namespace sloop
