#pragma once
// Van Loan's block exponential for the quadratic cost of a linear system over
// a step h, W(h) = int_0^h exp(A't) c'c exp(At) dt, computed on h / 2^k (where
// the block matrix is harmless) and doubled back with W(2h) = W(h) +
// F(h)' W(h) F(h): no overflow however stiff. exact_ise's fallback when the
// modal form is ill-conditioned (repeated poles).

#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloop {

template <int K>
struct gramian_step {
    matrix<double, K, K> F;  // exp(A h)
    matrix<double, K, K> W;  // int_0^h exp(A't) c'c exp(At) dt
};

template <int K>
[[nodiscard]] gramian_step<K> van_loan_gramian(const matrix<double, K, K>& a, const matrix<double, 1, K>& c, double h) {
    if (!(h >= 0.0) || !std::isfinite(h)) throw std::invalid_argument("van_loan_gramian: h must be finite and >= 0");
    const double nrm = a.cwiseAbs().colwise().sum().maxCoeff();
    int k = 0;
    double h0 = h;
    while (nrm * h0 > 0.5 && k < 2000) {
        h0 *= 0.5;
        ++k;
    }
    matrix<double, 2 * K, 2 * K> m = matrix<double, 2 * K, 2 * K>::Zero();
    m.template topLeftCorner<K, K>() = -a.transpose() * h0;
    m.template topRightCorner<K, K>() = c.transpose() * c * h0;
    m.template bottomRightCorner<K, K>() = a * h0;
    const matrix<double, 2 * K, 2 * K> e = expm(m);
    gramian_step<K> g;
    g.F = e.template bottomRightCorner<K, K>();
    g.W = g.F.transpose() * e.template topRightCorner<K, K>();
    g.W = (0.5 * (g.W + g.W.transpose())).eval();
    for (int i = 0; i < k; ++i) {
        g.W = (g.W + g.F.transpose() * g.W * g.F).eval();
        g.F = (g.F * g.F).eval();
    }
    return g;
}

namespace detail {

// Finite segments on the augmented state [xi; r]; the infinite tail (if any)
// on the deviation from the steady state, doubling until exp(A t) has died.
template <int N, class R>
double exact_ise_van_loan(const linear_loop_model<N>& m, const R& ref, double horizon, long long max_segments) {
    constexpr int K = N + 1;
    matrix<double, K, K> aa = matrix<double, K, K>::Zero();
    aa.template topLeftCorner<N, N>() = m.A;
    aa.template topRightCorner<N, 1>() = m.B;
    matrix<double, 1, K> ca;
    ca << m.ce, m.de;
    vector<double, K> xa = vector<double, K>::Zero();
    double t = 0.0, sum = 0.0;
    for (long long k = 0;; ++k) {
        if (k >= max_segments)
            throw std::domain_error("exact_ise: the reference changes more than max_segments times");
        const double r = static_cast<double>(ref.value(t));
        if (!std::isfinite(r)) throw std::invalid_argument("exact_ise: the reference is not finite");
        xa.template head<N>() += m.jump * (r - xa(N));
        xa(N) = r;
        double next = static_cast<double>(ref.next_change(t));
        if (!(next > t)) throw std::domain_error("exact_ise: reference next_change(t) does not advance");
        if (next >= horizon) next = horizon;
        if (std::isinf(next)) break;
        const auto g = van_loan_gramian<K>(aa, ca, next - t);
        sum += xa.dot(g.W * xa);
        xa = (g.F * xa).eval();
        if (!std::isfinite(sum) || !all_finite(xa)) return std::numeric_limits<double>::infinity();
        if (next >= horizon) return sum;
        t = next;
    }
    // Infinite tail with r held: needs a Hurwitz loop and no steady error.
    using rmat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
    const rmat an = m.A.topLeftCorner(m.n, m.n);
    const Eigen::EigenSolver<rmat> es(an, false);
    for (int i = 0; i < m.n; ++i)
        if (!(es.eigenvalues()(i).real() < 0.0)) return std::numeric_limits<double>::infinity();
    matrix<double, N, N> a = m.A;
    for (int i = m.n; i < N; ++i) a(i, i) = -1.0;  // inactive states: decoupled and at rest
    const vector<double, N> xss = -a.partialPivLu().solve(m.B * xa(N));
    const double ess = m.ce.dot(xss) + m.de * xa(N);
    const double scale = std::abs(m.de * xa(N)) + std::abs(xa(N));
    if (std::abs(ess) > 1e-12 * scale) return std::numeric_limits<double>::infinity();
    const vector<double, N> dev = xa.template head<N>() - xss;
    // Doubling from one slowest time constant on: W(T) converges to the Lyapunov solution.
    double slow = std::numeric_limits<double>::infinity();
    for (int i = 0; i < m.n; ++i) slow = std::min(slow, -es.eigenvalues()(i).real());
    auto g = van_loan_gramian<N>(a, m.ce, 1.0 / slow);
    for (int i = 0; i < 200 && g.F.cwiseAbs().maxCoeff() > 1e-30; ++i) {
        g.W = (g.W + g.F.transpose() * g.W * g.F).eval();
        g.F = (g.F * g.F).eval();
    }
    sum += dev.dot(g.W * dev);
    return std::isfinite(sum) ? sum : std::numeric_limits<double>::infinity();
}

}  // namespace detail
}  // namespace sloop
