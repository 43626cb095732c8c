#pragma once
// The characteristic polynomial of a continuous-time linear PID loop, built
// from the plant's transfer function (poles, zeros and gain) and the PID's,
// so that its coefficients are affine in each of kp, ki and kd.

#include <sloop/analysis/eigenvalues.hpp>
#include <sloop/analysis/polynomial.hpp>
#include <sloop/loop/linear_loop.hpp>

#include <string>

namespace sloop {

// Numerator C adj(sI - A) b + d det(sI - A) and denominator det(sI - A) of
// the plant seen from the controller command (drive included), from the
// poles, zeros and gain of the balanced plant (analysis/eigenvalues.hpp):
// the Faddeev-LeVerrier traces this replaced lost the low coefficients of
// stiff plants (poles decades apart) and so the loop's slow poles.
template <class L>
struct plant_polynomials {
    static constexpr int n = L::plant_type::states;
    polynomial<n> num, den;
};

template <class L>
[[nodiscard]] plant_polynomials<L> plant_transfer(const L& loop) {
    constexpr int n = L::plant_type::states;
    static_assert(n <= detail::shared_eigen_capacity,
                  "linear loop analysis handles plants of up to 16 states (detail::shared_eigen_capacity)");
    const auto [b, d] = loop_plant_input(loop);
    detail::shared_eigen_matrix a = loop.plant.A;
    detail::shared_eigen_vector bb = b;
    detail::shared_eigen_row cc = loop.plant.C;
    // one diagonal similarity for a, b and c: the transfer function is unchanged
    const auto scale = detail::balance_shared(a);
    for (int i = 0; i < n; ++i) {
        bb(i) /= scale(i);
        cc(i) *= scale(i);
    }
    plant_polynomials<L> r;
    std::array<std::complex<double>, detail::shared_eigen_capacity> poles{};
    detail::shared_eigenvalues(a, poles.data(), "plant_transfer (poles)");
    r.den.degree = n;
    detail::monic_from_roots(poles.data(), n, r.den.c.data());
    r.num.degree = detail::transfer_numerator(a, bb, cc, d, r.num.c.data());
    return r;
}

namespace detail {

// The PID as num(s) / den(s) for a given structure: den = s^integ (tf s + 1)^filt,
// num = kp den + ki (tf s + 1)^filt + kd s^(1 + integ) (present terms only).
// num is linear in (kp, ki, kd) once the structure is fixed.
struct pid_polynomials {
    polynomial<2> num, den;
};

inline pid_polynomials pid_transfer(double kp, double ki, double kd, double tf, bool integ, bool has_d) {
    const bool filt = has_d && tf > 0.0;
    polynomial<1> s_fac, f_fac;
    s_fac.degree = integ ? 1 : 0;
    s_fac.c = {1.0, 0.0};
    f_fac.degree = filt ? 1 : 0;
    f_fac.c = filt ? std::array<double, 2>{tf, 1.0} : std::array<double, 2>{1.0, 0.0};
    pid_polynomials r;
    r.den = poly_multiply<2>(s_fac, f_fac);
    r.num.degree = r.den.degree;
    for (int k = 0; k <= r.den.degree; ++k) r.num.c[static_cast<std::size_t>(k)] = kp * r.den[k];
    if (integ) r.num = poly_add(r.num, poly_multiply<2>(polynomial<0>{{ki}, 0}, f_fac));
    if (has_d) {
        polynomial<1> ds;
        ds.degree = 1;
        ds.c = {kd, 0.0};
        r.num = poly_add(r.num, poly_multiply<2>(ds, s_fac));  // den / (tf s + 1) is the integrator factor alone
    }
    return r;
}

// An ideal derivative (tf == 0) on a plant with feedthrough D != 0 makes the
// command contain its own derivative: no closed loop exists (as in
// linear_closed_loop), and the polynomial would describe nothing.
template <class L>
void check_proper(const L& loop, bool has_d, double tf, const char* who) {
    if (has_d && tf == 0.0 && loop_plant_input(loop).d != 0.0)
        throw std::domain_error(std::string(who) +
                                ": an ideal derivative (tf == 0) with a plant feedthrough D != 0 is improper; "
                                "give the derivative a filter (tf > 0)");
}

// a den_c + b num_c at full degree N (leading entries may be zero), so that
// polynomials of one structure share coefficient positions.
template <int N, int Np>
std::array<double, N + 1> loop_polynomial_full(const polynomial<2>& dc, const polynomial<2>& nc,
                                               const polynomial<Np>& den, const polynomial<Np>& num, bool with_den) {
    polynomial<N> a;
    if (with_den) a = poly_multiply<N>(dc, den);
    const polynomial<N> b = poly_multiply<N>(nc, num);
    const polynomial<N> p = poly_add(a, b);
    std::array<double, N + 1> full{};
    for (int k = 0; k <= p.degree; ++k) full[static_cast<std::size_t>(N - p.degree + k)] = p[k];
    return full;
}

}  // namespace detail

// Highest degree first, capacity plant states + 2. The structure (which
// controller states exist) follows linear_closed_loop: st forces a state in.
template <class L>
[[nodiscard]] polynomial<linear_loop_size<L>> characteristic_polynomial(const L& loop, linear_structure st = {}) {
    static_assert(detail::linear_loop_checks<L>::ok);
    constexpr int N = linear_loop_size<L>;
    const pid<double>& c = loop.controller;
    detail::check_pid(c);
    const auto pt = plant_transfer(loop);
    const bool integ = c.ki != 0.0 || st.force_integrator;
    const bool has_d = c.kd != 0.0 || st.force_filter;
    detail::check_proper<L>(loop, has_d, c.filter_time, "characteristic_polynomial");
    const auto ctl = detail::pid_transfer(c.kp, c.ki, c.kd, c.filter_time, integ, has_d);
    polynomial<N> p;
    p.degree = N;
    p.c = detail::loop_polynomial_full<N>(ctl.den, ctl.num, pt.den, pt.num, true);
    p.trim();
    return p;
}

}  // namespace sloop
