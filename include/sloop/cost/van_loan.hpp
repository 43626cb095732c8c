#pragma once
// Van Loan's block exponential for the quadratic cost of a linear system over
// a step h, W(h) = int_0^h exp(A't) c'c exp(At) dt, computed on h / 2^k (where
// the block matrix is harmless) and doubled back with W(2h) = W(h) +
// F(h)' W(h) F(h): no overflow however stiff. exact_ise's fallback when the
// modal form is ill-conditioned (repeated poles).
// Compile cost: the work runs on dynamic-size matrices of one fixed capacity
// (one expm of the 2K x 2K block for every K of a program); the fixed-size
// entry points copy in and out.

#include <sloop/cost/modal_ise.hpp>
#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloop {

template <int K>
struct gramian_step {
    matrix<double, K, K> F;  // exp(A h)
    matrix<double, K, K> W;  // int_0^h exp(A't) c'c exp(At) dt
};

namespace detail {

// The largest system van_loan_gramian takes: the augmented state [xi; r] of
// the largest loop exact_ise takes.
inline constexpr int van_loan_capacity = exact_ise_capacity + 1;

using vl_mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, van_loan_capacity, van_loan_capacity>;
using vl_vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, van_loan_capacity, 1>;
using vl_row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, van_loan_capacity>;
using vl_block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 2 * van_loan_capacity,
                               2 * van_loan_capacity>;

struct shared_gramian {
    vl_mat F;
    vl_mat W;
};

// W(2h) = W(h) + F(h)' W(h) F(h), F(2h) = F(h)^2. Coefficient-based
// products: the same sums as operator*, without compiling Eigen's blocked
// GEMM kernels for matrices of a few rows (see mul in sim/expm.hpp).
// (A template, so compiled only where used.)
template <class G>
void double_step(G& g) {
    const vl_mat fw = g.F.transpose().lazyProduct(g.W);
    g.W = (g.W + fw.lazyProduct(g.F)).eval();
    g.F = g.F.lazyProduct(g.F).eval();
}

// van_loan_gramian on the shared types, compiled once. Block (the 2K x 2K
// type) is a template parameter so that the expm call depends on it: a
// non-template, or a call with nothing dependent, would compile expm in
// every translation unit that includes this header, used or not.
template <class Block = vl_block>
shared_gramian van_loan_gramian_shared(const vl_mat& a, const vl_row& c, double h) {
    if (!(h >= 0.0) || !std::isfinite(h)) throw std::invalid_argument("van_loan_gramian: h must be finite and >= 0");
    const Eigen::Index k_size = a.rows();
    const double nrm = a.cwiseAbs().colwise().sum().maxCoeff();
    int k = 0;
    double h0 = h;
    while (nrm * h0 > 0.5 && k < 2000) {
        h0 *= 0.5;
        ++k;
    }
    Block m = Block::Zero(2 * k_size, 2 * k_size);
    m.topLeftCorner(k_size, k_size) = -a.transpose() * h0;
    m.topRightCorner(k_size, k_size) = c.transpose().lazyProduct(c) * h0;
    m.bottomRightCorner(k_size, k_size) = a * h0;
    const Block e = expm(m);
    shared_gramian g;
    g.F = e.bottomRightCorner(k_size, k_size);
    g.W = g.F.transpose().lazyProduct(e.topRightCorner(k_size, k_size));
    g.W = (0.5 * (g.W + g.W.transpose())).eval();
    for (int i = 0; i < k; ++i) double_step(g);
    return g;
}

}  // namespace detail

template <int K>
[[nodiscard]] gramian_step<K> van_loan_gramian(const matrix<double, K, K>& a, const matrix<double, 1, K>& c, double h) {
    static_assert(K <= detail::van_loan_capacity,
                  "van_loan_gramian takes at most sloop::detail::van_loan_capacity = 17 states "
                  "(exact_ise_capacity + 1, in cost/modal_ise.hpp)");
    const detail::shared_gramian s = detail::van_loan_gramian_shared(detail::vl_mat(a), detail::vl_row(c), h);
    gramian_step<K> g;
    g.F = s.F;
    g.W = s.W;
    return g;
}

namespace detail {

// The Van Loan method of exact_ise: finite pieces on the augmented state
// [xi; r]; the infinite tail (if any) on the deviation from the steady
// state, doubling until exp(A t) has died. The one walk over the reference
// (exact_ise.hpp) hands it the pieces in order. One class for every loop
// size (the loop's N x N model is copied in whole, inactive states included).
template <class = void>
class van_loan_method {
public:
    template <int N>
    explicit van_loan_method(const linear_loop_model<N>& m)
        : n_full_(N), n_(m.n), a_(m.A), b_(m.B), jump_(m.jump), ce_(m.ce), de_(m.de) {
        check_exact_ise_size<N>();
        aa_ = vl_mat::Zero(N + 1, N + 1);
        aa_.topLeftCorner(N, N) = m.A;
        aa_.topRightCorner(N, 1) = m.B;
        ca_.resize(N + 1);
        ca_ << m.ce, m.de;
        xa_ = vl_vec::Zero(N + 1);
    }

    // The reference jumps by dr to r, then holds for h seconds (h = +inf: the
    // infinite tail). False once the cost is +inf.
    bool piece(double dr, double r, double h) {
        xa_.head(n_full_) += jump_ * dr;
        xa_(n_full_) = r;
        if (std::isinf(h)) return tail();
        const auto g = van_loan_gramian_shared(aa_, ca_, h);
        sum_ += xa_.dot(g.W.lazyProduct(xa_));
        xa_ = g.F.lazyProduct(xa_).eval();
        return std::isfinite(sum_) && all_finite(xa_);
    }
    [[nodiscard]] double total() const { return sum_; }

private:
    // Infinite tail with r held: needs a Hurwitz loop and no steady error.
    bool tail() {
        const Eigen::Index nf = n_full_;
        // The poles from the modal method's (long double) solver: one
        // eigen-solver instantiation serves both methods.
        const Eigen::EigenSolver<wmat> es(wmat(a_.topLeftCorner(n_, n_).template cast<real_w>()), false);
        if (es.info() != Eigen::Success)
            throw std::domain_error("exact_ise: the eigenvalues of the loop's model did not converge");
        const wcvec poles = es.eigenvalues();
        for (int i = 0; i < n_; ++i)
            if (!(poles(i).real() < 0.0L)) return false;
        vl_mat a = a_;
        for (Eigen::Index i = n_; i < nf; ++i) a(i, i) = -1.0;  // inactive states: decoupled and at rest
        vl_mat alu = a;
        std::array<Eigen::Index, van_loan_capacity> piv{};
        if (!small_lu_factor(alu, piv)) return false;
        vl_vec xss = -(b_ * xa_(nf));
        small_lu_solve(alu, piv, xss);
        const double ess = ce_.dot(xss) + de_ * xa_(nf);
        const double scale = std::abs(de_ * xa_(nf)) + std::abs(xa_(nf));
        if (std::abs(ess) > 1e-12 * scale) return false;
        const vl_vec dev = xa_.head(nf) - xss;
        // Doubling from one slowest time constant on: W(T) converges to the Lyapunov solution.
        double slow = std::numeric_limits<double>::infinity();
        for (int i = 0; i < n_; ++i) slow = std::min(slow, -static_cast<double>(poles(i).real()));
        auto g = van_loan_gramian_shared(a, ce_, 1.0 / slow);
        for (int i = 0; i < 200 && g.F.cwiseAbs().maxCoeff() > 1e-30; ++i) double_step(g);
        sum_ += dev.dot(g.W.lazyProduct(dev));
        return std::isfinite(sum_);
    }

    int n_full_;  // N: the model's fixed size
    int n_;       // its active states
    vl_mat a_;
    vl_vec b_, jump_;
    vl_row ce_;
    double de_;
    vl_mat aa_;
    vl_row ca_;
    vl_vec xa_;
    double sum_ = 0.0;
};

}  // namespace detail
}  // namespace sloop
