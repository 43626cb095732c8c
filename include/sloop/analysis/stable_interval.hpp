#pragma once
// The exact set of one PID gain (kp, ki or kd, the others held) for which the
// continuous loop is stable. The characteristic polynomial is affine in that
// gain, p0 + g p1, so stability can change only where a root crosses the
// imaginary axis (s = 0, s = j w) or passes through infinity (the leading
// coefficient vanishes): those gains are found, then each piece between them
// is classified by Routh-Hurwitz. The crossing frequencies are the positive
// real roots of a polynomial built from p0 and p1 in exact integer
// arithmetic and isolated by Sturm bisection, so none is lost however stiff
// the loop (a floating-point companion matrix loses every root but the
// largest when they span many decades).

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/exact_polynomial.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>

#include <algorithm>
#include <complex>
#include <limits>
#include <string>
#include <vector>

namespace sloop {

struct gain_interval {
    double lower = 0.0, upper = 0.0;  // open interval, endpoints may be +-inf
};

struct stable_gain_set {
    // The interval that holds the loop's present gain. When that gain is not
    // stable it is the empty interval lower = +inf, upper = -inf (no value
    // lies between), never NaN, and contains_current is false.
    double lower = std::numeric_limits<double>::infinity();
    double upper = -std::numeric_limits<double>::infinity();
    bool contains_current = false;
    std::vector<gain_interval> intervals;  // the whole stable set, a union of open intervals
    // No value of the gain makes the loop stable (the others held).
    [[nodiscard]] bool empty() const { return intervals.empty(); }
};

namespace detail {

inline bool is_pid_gain(double pid<double>::*g) {
    return g == &pid<double>::kp || g == &pid<double>::ki || g == &pid<double>::kd;
}

inline const char* pid_gain_name(double pid<double>::*g) {
    return g == &pid<double>::kp ? "kp" : g == &pid<double>::ki ? "ki" : g == &pid<double>::kd ? "kd" : "?";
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

// p(jw) = R(w) + j I(w) in exact integers (a common power-of-two scale),
// from coefficients highest first at degree n.
inline void exact_axis_parts(const double* p, int n, exact::big_poly& re, exact::big_poly& im) {
    const std::vector<exact::big_int> k = exact::scaled_integers(p, n + 1);
    re.assign(static_cast<std::size_t>(n + 1), exact::big_int{});
    im.assign(static_cast<std::size_t>(n + 1), exact::big_int{});
    for (int m = 0; m <= n; ++m) {
        const exact::big_int& v = k[static_cast<std::size_t>(n - m)];
        const bool minus = (m / 2) % 2 == 1;
        (m % 2 == 0 ? re : im)[static_cast<std::size_t>(m)] = minus ? -v : v;
    }
    exact::trim_poly(re);
    exact::trim_poly(im);
}

inline exact::big_poly poly_product(const exact::big_poly& a, const exact::big_poly& b) {
    if (a.empty() || b.empty()) return {};
    exact::big_poly r(a.size() + b.size() - 1);
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j) r[i + j] = r[i + j] + a[i] * b[j];
    exact::trim_poly(r);
    return r;
}

// Every gain at which p0 + g p1 (both highest first, degree n) has a root at
// s = 0, on the imaginary axis, or at infinity (its degree drops). Not a
// template: one copy whatever the loop size.
inline std::vector<double> axis_crossing_gains(const double* p0, const double* p1, int n) {
    std::vector<double> cand;
    auto root_of = [&](double a0, double a1) {
        if (a1 != 0.0) cand.push_back(-a0 / a1 + 0.0);  // + 0.0: no -0 endpoint
    };
    root_of(p0[n], p1[n]);  // root at s = 0
    int top = 0;
    while (top < n && p0[top] == 0.0 && p1[top] == 0.0) ++top;
    root_of(p0[top], p1[top]);  // degree drop
    // A root s = j w, w > 0, for some real g needs Im(p0(jw) conj(p1(jw))) = 0:
    // h(w) = R0 I1 - R1 I0, odd in w, h(w) = w q(w^2). q is exact, so its
    // positive roots are exactly the candidate frequencies of these coefficients.
    exact::big_poly r0, i0, r1, i1;
    exact_axis_parts(p0, n, r0, i0);
    exact_axis_parts(p1, n, r1, i1);
    exact::big_poly h = poly_product(r0, i1);
    const exact::big_poly b = poly_product(r1, i0);
    if (h.size() < b.size()) h.resize(b.size());
    for (std::size_t k = 0; k < b.size(); ++k) h[k] = h[k] - b[k];
    exact::trim_poly(h);
    exact::big_poly q;
    for (std::size_t k = 1; k < h.size(); k += 2) q.push_back(h[k]);
    exact::trim_poly(q);
    for (const long double mu : exact::positive_real_roots(q)) {
        const long double w = std::sqrt(mu);
        const std::complex<long double> s(0.0L, w);
        std::complex<long double> v0 = 0.0L, v1 = 0.0L;
        for (int k = 0; k <= n; ++k) {
            v0 = v0 * s + static_cast<long double>(p0[k]);
            v1 = v1 * s + static_cast<long double>(p1[k]);
        }
        const long double n1 = std::norm(v1);
        // p1(jw) = 0: no gain moves this root (p0(jw) = 0 too, or no root at jw)
        if (!(n1 > 0.0L) || !std::isfinite(static_cast<double>(n1))) continue;
        const long double gv = -(v0.real() * v1.real() + v0.imag() * v1.imag()) / n1;
        if (std::isfinite(static_cast<double>(gv))) cand.push_back(static_cast<double>(gv) + 0.0);
    }
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    return cand;
}

}  // namespace detail

// Throws std::invalid_argument when g is not kp, ki or kd or any gain of the
// loop (the present value of g included) is not finite; std::domain_error
// when varying g gives an improper loop (kd with tf == 0 and D != 0).
template <class L>
[[nodiscard]] stable_gain_set stable_interval(const L& loop, double pid<double>::*g) {
    if (!detail::is_pid_gain(g)) throw std::invalid_argument("stable_interval: the gain must be kp, ki or kd");
    const double now = loop.controller.*g;
    if (!std::isfinite(now))
        throw detail::analysis_argument_error("stable_interval", detail::pid_gain_name(g), now,
                                              "a finite present value of the gain that is varied");
    static_assert(detail::linear_loop_checks<L>::ok);
    detail::check_pid(loop.controller);
    constexpr int N = linear_loop_size<L>;
    const auto st = detail::structure_for<L>(g);
    const pid<double>& c = loop.controller;
    const bool integ = c.ki != 0.0 || st.force_integrator;
    const bool has_d = c.kd != 0.0 || st.force_filter;
    detail::check_proper<L>(loop, has_d, c.filter_time, "stable_interval");
    const auto pt = plant_transfer(loop);
    // p(g) = dc den + (nc0 + g nc1) num: p0 and p1 assembled apart (p(1) - p(0)
    // would cancel the large den terms and leave their rounding in p1).
    const pid<double> c0 = detail::with_gain(loop, g, 0.0).controller;
    const auto ctl0 = detail::pid_transfer(c0.kp, c0.ki, c0.kd, c0.filter_time, integ, has_d);
    const auto ctl1 = detail::pid_transfer(g == &pid<double>::kp ? 1.0 : 0.0, g == &pid<double>::ki ? 1.0 : 0.0,
                                           g == &pid<double>::kd ? 1.0 : 0.0, c.filter_time, integ, has_d);
    const std::array<double, N + 1> p0 = detail::loop_polynomial_full<N>(ctl0.den, ctl0.num, pt.den, pt.num, true);
    const std::array<double, N + 1> p1 = detail::loop_polynomial_full<N>(ctl1.den, ctl1.num, pt.den, pt.num, false);
    const std::vector<double> cand = detail::axis_crossing_gains(p0.data(), p1.data(), N);
    auto stable_at = [&](double v) {
        polynomial<N> p;
        p.degree = N;
        for (int k = 0; k <= N; ++k) p.c[static_cast<std::size_t>(k)] = p0[static_cast<std::size_t>(k)] + v * p1[static_cast<std::size_t>(k)];
        for (double x : p.c)
            if (!std::isfinite(x)) return false;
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
        else mid = 0.5 * lo + 0.5 * hi;
        if (stable_at(mid)) out.intervals.push_back({lo, hi});
    }
    for (const auto& iv : out.intervals)
        if (now > iv.lower && now < iv.upper) {
            out.lower = iv.lower;
            out.upper = iv.upper;
            out.contains_current = true;
        }
    return out;
}

}  // namespace sloop
