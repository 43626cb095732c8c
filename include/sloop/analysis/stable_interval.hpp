#pragma once
// The exact set of one PID gain (kp, ki or kd, the others held) for which the
// continuous loop is stable. The characteristic polynomial is affine in that
// gain, p0 + g p1, so stability can change only where a root crosses the
// imaginary axis (s = 0, s = j w) or passes through infinity (the leading
// coefficient vanishes): those gains are found exactly, then each piece
// between them is classified by Routh-Hurwitz.

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <vector>

namespace sloop {

struct gain_interval {
    double lower = 0.0, upper = 0.0;  // open interval, endpoints may be +-inf
};

struct stable_gain_set {
    // The interval that holds the loop's present gain; NaN when that gain is unstable.
    double lower = std::numeric_limits<double>::quiet_NaN();
    double upper = std::numeric_limits<double>::quiet_NaN();
    bool contains_current = false;
    std::vector<gain_interval> intervals;  // the whole stable set, a union of open intervals
};

namespace detail {

inline bool is_pid_gain(double pid<double>::*g) {
    return g == &pid<double>::kp || g == &pid<double>::ki || g == &pid<double>::kd;
}

template <class L>
L with_gain(const L& loop, double pid<double>::*g, double v) {
    L l = loop;
    l.controller.*g = v;
    return l;
}

template <class L>
linear_structure structure_for(double pid<double>::*g) {
    linear_structure st;
    st.force_integrator = g == &pid<double>::ki;
    st.force_filter = g == &pid<double>::kd;
    return st;
}

}  // namespace detail

template <class L>
[[nodiscard]] stable_gain_set stable_interval(const L& loop, double pid<double>::*g) {
    if (!detail::is_pid_gain(g)) throw std::invalid_argument("stable_interval: the gain must be kp, ki or kd");
    constexpr int N = linear_loop_size<L>;
    const auto st = detail::structure_for<L>(g);
    auto poly_at = [&](double v) {
        polynomial<N> p = characteristic_polynomial(detail::with_gain(loop, g, v), st);
        polynomial<N> full;  // aligned at full capacity so p0 and p1 share positions
        full.degree = N;
        for (int k = 0; k <= p.degree; ++k) full.c[static_cast<std::size_t>(N - p.degree + k)] = p[k];
        return full;
    };
    const polynomial<N> p0 = poly_at(0.0);
    polynomial<N> p1 = poly_at(1.0);
    for (int k = 0; k <= N; ++k) p1.c[static_cast<std::size_t>(k)] -= p0[k];
    std::vector<double> cand;
    auto root_of = [&](double a0, double a1) {
        if (a1 != 0.0) cand.push_back(-a0 / a1);
    };
    root_of(p0[N], p1[N]);  // root at s = 0
    int top = 0;
    while (top < N && p0[top] == 0.0 && p1[top] == 0.0) ++top;
    root_of(p0[top], p1[top]);  // degree drop
    // p(jw) = R(w) + j I(w); a crossing needs R0 I1 - R1 I0 = 0 (odd in w).
    // Coefficients lowest power of w first: (j w)^m = j^m w^m.
    std::array<double, N + 1> r0{}, i0{}, r1{}, i1{};
    for (int k = 0; k <= N; ++k) {
        const int m = N - k;
        const double sgn = (m / 2) % 2 == 0 ? 1.0 : -1.0;
        auto& R0 = r0[static_cast<std::size_t>(m)];
        auto& I0 = i0[static_cast<std::size_t>(m)];
        auto& R1 = r1[static_cast<std::size_t>(m)];
        auto& I1 = i1[static_cast<std::size_t>(m)];
        if (m % 2 == 0) {
            R0 = sgn * p0[k];
            R1 = sgn * p1[k];
        } else {
            I0 = sgn * p0[k];
            I1 = sgn * p1[k];
        }
    }
    std::array<double, 2 * N + 1> h{};
    for (int a = 0; a <= N; ++a)
        for (int b = 0; b <= N; ++b)
            h[static_cast<std::size_t>(a + b)] += r0[static_cast<std::size_t>(a)] * i1[static_cast<std::size_t>(b)] -
                                                  r1[static_cast<std::size_t>(a)] * i0[static_cast<std::size_t>(b)];
    // h(w) = w q(w^2): q has coefficient h[2j+1] at mu^j; positive real roots mu.
    std::array<double, N + 1> q{};
    int qd = -1;
    for (int j = 0; 2 * j + 1 <= 2 * N; ++j) {
        q[static_cast<std::size_t>(j)] = h[static_cast<std::size_t>(2 * j + 1)];
        if (q[static_cast<std::size_t>(j)] != 0.0) qd = j;
    }
    using cmat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
    if (qd >= 1) {
        // Companion matrix of q / q[qd], scaled by powers of a typical root size.
        cmat comp = cmat::Zero(qd, qd);
        for (int i = 1; i < qd; ++i) comp(i, i - 1) = 1.0;
        for (int i = 0; i < qd; ++i) comp(i, qd - 1) = -q[static_cast<std::size_t>(i)] / q[static_cast<std::size_t>(qd)];
        const Eigen::EigenSolver<cmat> es(comp, false);
        for (int i = 0; i < qd; ++i) {
            const std::complex<double> z = es.eigenvalues()(i);
            if (!(z.real() > 0.0) || std::abs(z.imag()) > 1e-6 * std::abs(z)) continue;
            long double mu = z.real();
            for (int it = 0; it < 8; ++it) {  // Newton polish in extended precision
                long double f = 0.0L, df = 0.0L;
                for (int j = qd; j >= 0; --j) {
                    df = df * mu + f;
                    f = f * mu + static_cast<long double>(q[static_cast<std::size_t>(j)]);
                }
                if (df == 0.0L) break;
                mu -= f / df;
            }
            if (!(mu > 0.0L)) continue;
            const std::complex<long double> s(0.0L, std::sqrt(mu));
            std::complex<long double> v0 = 0.0L, v1 = 0.0L;
            for (int k = 0; k <= N; ++k) {
                v0 = v0 * s + static_cast<long double>(p0[k]);
                v1 = v1 * s + static_cast<long double>(p1[k]);
            }
            if (std::norm(v1) == 0.0L) continue;
            const long double gv = -(v0.real() * v1.real() + v0.imag() * v1.imag()) / std::norm(v1);
            const long double resid = std::abs(v0 + gv * v1);
            if (resid <= 1e-6L * (std::abs(v0) + std::abs(gv * v1))) cand.push_back(static_cast<double>(gv));
        }
    }
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    auto stable_at = [&](double v) {
        polynomial<N> p;
        p.degree = N;
        for (int k = 0; k <= N; ++k) p.c[static_cast<std::size_t>(k)] = p0[k] + v * p1[k];
        p.trim();
        if (p.degree == 0 && p.c[0] == 0.0) return false;
        return routh_hurwitz(p).stable;
    };
    stable_gain_set out;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> edges{-inf};
    edges.insert(edges.end(), cand.begin(), cand.end());
    edges.push_back(inf);
    for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
        const double lo = edges[i], hi = edges[i + 1];
        double mid;
        if (std::isinf(lo) && std::isinf(hi)) mid = 0.0;
        else if (std::isinf(lo)) mid = hi - std::max(1.0, std::abs(hi));
        else if (std::isinf(hi)) mid = lo + std::max(1.0, std::abs(lo));
        else mid = 0.5 * (lo + hi);
        if (stable_at(mid)) out.intervals.push_back({lo, hi});
    }
    const double now = loop.controller.*g;
    for (const auto& iv : out.intervals)
        if (now > iv.lower && now < iv.upper) {
            out.lower = iv.lower;
            out.upper = iv.upper;
            out.contains_current = true;
        }
    return out;
}

}  // namespace sloop
