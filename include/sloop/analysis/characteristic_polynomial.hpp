#pragma once
// The characteristic polynomial of a continuous-time linear PID loop, built
// from the plant's transfer function (Faddeev-LeVerrier) and the PID's, so
// that its coefficients are affine in each of kp, ki and kd.

#include <sloop/analysis/polynomial.hpp>
#include <sloop/loop/linear_loop.hpp>

namespace sloop {

// Numerator C adj(sI - A) b + d det(sI - A) and denominator det(sI - A) of
// the plant seen from the controller command (drive included).
template <class L>
struct plant_polynomials {
    static constexpr int n = L::plant_type::states;
    polynomial<n> num, den;
};

template <class L>
[[nodiscard]] plant_polynomials<L> plant_transfer(const L& loop) {
    constexpr int n = L::plant_type::states;
    const auto [b, d] = loop_plant_input(loop);
    const matrix<double, n, n> a = loop.plant.A;
    const matrix<double, 1, n> c = loop.plant.C;
    plant_polynomials<L> r;
    r.den.degree = n;
    r.num.degree = n;
    r.den.c[0] = 1.0;
    matrix<double, n, n> mk = matrix<double, n, n>::Identity();
    for (int k = 1; k <= n; ++k) {
        if (k > 1) mk = (a * mk).eval() + r.den.c[static_cast<std::size_t>(k - 1)] * matrix<double, n, n>::Identity();
        r.num.c[static_cast<std::size_t>(k)] = (c * mk * b)(0, 0);
        r.den.c[static_cast<std::size_t>(k)] = -(a * mk).trace() / double(k);
    }
    for (int k = 0; k <= n; ++k) r.num.c[static_cast<std::size_t>(k)] += d * r.den[k];
    return r;
}

// Highest degree first, capacity plant states + 2. The structure (which
// controller states exist) follows linear_closed_loop: st forces a state in.
template <class L>
[[nodiscard]] polynomial<linear_loop_size<L>> characteristic_polynomial(const L& loop, linear_structure st = {}) {
    detail::check_linear_loop<L>();
    constexpr int N = linear_loop_size<L>;
    const pid<double>& c = loop.controller;
    detail::check_pid(c);
    const auto pt = plant_transfer(loop);
    const bool integ = c.ki != 0.0 || st.force_integrator;
    const bool has_d = c.kd != 0.0 || st.force_filter;
    const bool filt = has_d && c.tf > 0.0;
    polynomial<2> dc, nc;  // controller denominator and numerator
    polynomial<1> s_fac, f_fac;
    s_fac.degree = integ ? 1 : 0;
    s_fac.c = {1.0, 0.0};
    f_fac.degree = filt ? 1 : 0;
    f_fac.c = filt ? std::array<double, 2>{c.tf, 1.0} : std::array<double, 2>{1.0, 0.0};
    dc = poly_multiply<2>(s_fac, f_fac);
    // kp dc + ki dc / s + kd s dc / (tf s + 1)
    polynomial<2> t;
    nc.degree = dc.degree;
    for (int k = 0; k <= dc.degree; ++k) nc.c[static_cast<std::size_t>(k)] = c.kp * dc[k];
    if (integ) {
        t = poly_multiply<2>(polynomial<0>{{c.ki}, 0}, f_fac);
        nc = poly_add(nc, t);
    }
    if (has_d) {
        polynomial<1> ds;
        ds.degree = 1;
        ds.c = {c.kd, 0.0};
        t = poly_multiply<2>(ds, s_fac);  // dc / (tf s + 1) is the integrator factor alone
        nc = poly_add(nc, t);
    }
    const auto a = poly_multiply<N>(dc, pt.den);
    const auto b = poly_multiply<N>(nc, pt.num);
    polynomial<N> p = poly_add(a, b);
    p.trim();
    return p;
}

}  // namespace sloop
