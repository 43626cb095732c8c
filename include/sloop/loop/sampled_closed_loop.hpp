#pragma once
// The sampled-data closed loop exactly as loop/run.hpp and control/pid.hpp run
// it, as one matrix recursion X[k+1] = Phi X[k] + Gamma r[k]: ZOH plant,
// forward-Euler integral, backward-Euler derivative filter, y[k] = C x[k] +
// D v[k-1]. The drive's limits are ignored (small-signal: no saturation). A
// discrete plant (an identified model) enters as it is, at its own dt.

#include <sloop/control/pid.hpp>
#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/sim/stepper.hpp>

namespace sloop {

// X = [x; integral; filtered; previous; v_prev]. States the run never moves
// (no ki, no kd, tf == 0, D == 0) are zero rows and columns: their zero
// eigenvalues do not change stability.
template <int Nx, int Nu>
struct sampled_loop_model {
    static constexpr int size = Nx + 3 + Nu;
    matrix<double, size, size> Phi = matrix<double, size, size>::Zero();
    vector<double, size> Gamma = vector<double, size>::Zero();
    matrix<double, 1, size> cy = matrix<double, 1, size>::Zero();  // y[k] = cy X[k]
    matrix<double, 1, size> cu = matrix<double, 1, size>::Zero();  // u[k] = cu X[k] + du r[k]
    double du = 0.0;
    std::array<bool, static_cast<std::size_t>(size)> active{};
    double dt = 0.0;
};

namespace detail {
// The plant over one sample: its ZOH, or the discrete plant itself.
template <class P>
[[nodiscard]] auto sampled_plant(const P& p, double dt) {
    if constexpr (DiscretePlant<P>) {
        require_plant_sample_time(p, dt);
        return discrete_state_space<double, P::states, P::inputs, P::outputs>{p.A, p.B, p.C, p.D, p.dt};
    } else {
        const state_space<double, P::states, P::inputs, P::outputs> ss{p.A, p.B, p.C, p.D};
        return zoh(ss, dt);
    }
}
}  // namespace detail

template <class L>
[[nodiscard]] auto sampled_closed_loop(const L& loop, double dt) {
    static_assert(detail::sampled_loop_checks<L>::ok);
    using P = typename L::plant_type;
    constexpr int Nx = P::states, Nu = P::inputs;
    using M = sampled_loop_model<Nx, Nu>;
    constexpr int K = M::size;
    const pid<double>& c = loop.controller;
    detail::check_pid(c);
    const auto d = detail::sampled_plant(loop.plant, dt);
    const matrix<double, Nu, 1> g = loop.drive.linear_map().template cast<double>();
    const int iI = Nx, iF = Nx + 1, iP = Nx + 2, iV = Nx + 3;
    M m;
    m.dt = dt;
    for (int i = 0; i < Nx; ++i) m.active[static_cast<std::size_t>(i)] = true;
    m.active[static_cast<std::size_t>(iI)] = c.ki != 0.0;
    m.active[static_cast<std::size_t>(iF)] = c.kd != 0.0 && c.filter_time > 0.0;
    m.active[static_cast<std::size_t>(iP)] = c.kd != 0.0;
    const bool has_d = !loop.plant.D.isZero(0.0);
    for (int i = 0; i < Nu; ++i) m.active[static_cast<std::size_t>(iV + i)] = has_d;
    // signals as rows over X plus a reference coefficient
    matrix<double, 1, K> y = matrix<double, 1, K>::Zero();
    y.template head<Nx>() = loop.plant.C;
    y.template segment<Nu>(iV) = loop.plant.D;
    const matrix<double, 1, K> e = -y;  // plus r
    const bool on_error = c.derivative == derivative_on::error;
    const matrix<double, 1, K> din = on_error ? e : matrix<double, 1, K>(-y);
    const double din_r = on_error ? 1.0 : 0.0;
    matrix<double, 1, K> dd = c.kd * din / (c.filter_time + dt);
    dd(iF) += c.filter_time / (c.filter_time + dt);
    dd(iP) -= c.kd / (c.filter_time + dt);
    const double dd_r = c.kd * din_r / (c.filter_time + dt);
    matrix<double, 1, K> u = c.kp * e + dd;
    u(iI) += 1.0;
    const double u_r = c.kp + dd_r;
    m.Phi.template topLeftCorner<Nx, Nx>() = d.A;
    m.Phi.template topRows<Nx>() += d.B * g * u;
    m.Gamma.template head<Nx>() = d.B * g * u_r;
    m.Phi.row(iI) = c.ki * dt * e;
    m.Phi(iI, iI) += 1.0;
    m.Gamma(iI) = c.ki * dt;
    m.Phi.row(iF) = dd;
    m.Gamma(iF) = dd_r;
    m.Phi.row(iP) = din;
    m.Gamma(iP) = din_r;
    m.Phi.template middleRows<Nu>(iV) = g * u;
    m.Gamma.template segment<Nu>(iV) = g * u_r;
    for (int i = 0; i < K; ++i)
        if (!m.active[static_cast<std::size_t>(i)]) {
            m.Phi.row(i).setZero();
            m.Phi.col(i).setZero();
            m.Gamma(i) = 0.0;
        }
    m.cy = y;
    m.cu = u;
    m.du = u_r;
    if (!all_finite(m.Phi)) throw std::domain_error("sampled_closed_loop: the loop matrix is not finite");
    return m;
}

}  // namespace sloop
