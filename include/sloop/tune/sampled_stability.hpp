#pragma once
// Stability of a sampled PID loop around a linear plant: the spectral radius
// of the one-sample map of (plant state, integral, derivative filter, previous
// derivative input), with the drive replaced by its small-signal gain. A
// saturating drive can hide an unstable linear loop behind a bounded limit
// cycle (finite ISE), so tune rejects such gains with this test.

#include <sloop/core/concepts.hpp>
#include <sloop/sim/discretize.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace sloop {

// Small-signal gain of a single-channel static drive, taken in the middle of
// the range where it acts linearly (a saturation's rail would read 0).
template <class D>
double drive_gain(const D& drive) {
    const auto lim = drive.input_limits();
    const double lo = value_of(lim.lower(0)), hi = value_of(lim.upper(0));
    double mid = 0.0, h = 1e-6;
    if (std::isfinite(lo) && std::isfinite(hi)) {
        mid = 0.5 * (lo + hi);
        h = 1e-6 * (hi - lo);
    }
    using S = scalar_t<D>;
    const auto a = drive(vector<S, 1>::Constant(S(mid + h)));
    const auto b = drive(vector<S, 1>::Constant(S(mid - h)));
    return (value_of(a(0)) - value_of(b(0))) / (2.0 * h);
}

// Spectral radius of the sampled loop (reference zero, no anti-windup action).
template <class L>
    requires LinearPlant<typename L::plant_type>
double sampled_spectral_radius(const L& loop, double dt) {
    using P = typename L::plant_type;
    constexpr int nx = P::states, n = nx + 3;
    static_assert(P::inputs == 1 && P::outputs == 1, "sampled_spectral_radius: single-input single-output plants only");
    const auto& p = loop.plant;
    if (value_of(p.D(0, 0)) != 0.0)
        throw std::invalid_argument("sampled_spectral_radius: a plant feedthrough D != 0 is not supported");
    const state_space<double, nx, 1, 1> ss{p.A.template cast<double>(), p.B.template cast<double>(),
                                           p.C.template cast<double>(), p.D.template cast<double>()};
    const auto d = zoh(ss, dt);
    const auto& c = loop.controller;
    const double kp = value_of(c.kp), ki = value_of(c.ki), kd = value_of(c.kd), tf = value_of(c.tf);
    const double k = drive_gain(loop.drive);
    const matrix<double, 1, nx> C = ss.C;
    // Rows: e = -C x; d = a F + b (e - P); u = kp e + I + d.
    const double a = tf / (tf + dt), b = kd / (tf + dt);
    matrix<double, 1, n> e_row = matrix<double, 1, n>::Zero();
    e_row.template head<nx>() = -C;
    matrix<double, 1, n> d_row = b * e_row;
    d_row(nx + 1) += a;
    d_row(nx + 2) -= b;
    matrix<double, 1, n> u_row = kp * e_row + d_row;
    u_row(nx) += 1.0;
    matrix<double, n, n> M = matrix<double, n, n>::Zero();
    M.template topLeftCorner<nx, nx>() = d.A;
    M.template topRows<nx>() += d.B * k * u_row;
    M.row(nx) = ki * dt * e_row;
    M(nx, nx) += 1.0;
    M.row(nx + 1) = d_row;
    M.row(nx + 2) = e_row;
    if (!M.allFinite()) return std::numeric_limits<double>::infinity();
    const Eigen::EigenSolver<matrix<double, n, n>> es(M, false);
    return es.eigenvalues().cwiseAbs().maxCoeff();
}

// The constraint tune uses on sampled loops: spectral radius below 1 - margin.
struct sampled_stability {
    double dt = 1e-5;
    double margin = 1e-9;
    template <class L>
    bool operator()(const L& loop) const {
        return sampled_spectral_radius(loop, dt) < 1.0 - margin;
    }
};

}  // namespace sloop
