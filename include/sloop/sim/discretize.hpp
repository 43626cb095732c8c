#pragma once
// Continuous to discrete time: exact zero-order hold through the matrix
// exponential of the augmented matrix [A B; 0 0] (Van Loan's construction),
// and the bilinear (Tustin) transform.

#include <sloop/blocks/state_space.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/LU>

#include <stdexcept>

namespace sloop {


// Exact for an input held constant over each sample.
template <class S, int Nx, int Nu, int Ny>
[[nodiscard]] discrete_state_space<S, Nx, Nu, Ny> zoh(const state_space<S, Nx, Nu, Ny>& p, S dt) {
    detail::require_sample_time("zoh", "dt", dt);
    constexpr int Na = Nx + Nu;
    matrix<S, Na, Na> m = matrix<S, Na, Na>::Zero();
    m.template topLeftCorner<Nx, Nx>() = p.A * dt;
    m.template topRightCorner<Nx, Nu>() = p.B * dt;
    const matrix<S, Na, Na> e = expm(m);
    discrete_state_space<S, Nx, Nu, Ny> d;
    d.A = e.template topLeftCorner<Nx, Nx>();
    d.B = e.template topRightCorner<Nx, Nu>();
    d.C = p.C;
    d.D = p.D;
    d.dt = dt;
    return d;
}

// Bilinear transform s = (2/dt)(z - 1)/(z + 1); same transfer function as
// MATLAB's c2d(..., 'tustin') (state coordinates differ by a scaling).
template <class S, int Nx, int Nu, int Ny>
[[nodiscard]] discrete_state_space<S, Nx, Nu, Ny> tustin(const state_space<S, Nx, Nu, Ny>& p, S dt) {
    detail::require_sample_time("tustin", "dt", dt);
    using M = matrix<S, Nx, Nx>;
    const M id = M::Identity();
    const Eigen::PartialPivLU<M> lu(id - p.A * (dt / S(2)));
    if (!(std::abs(value_of(lu.determinant())) > 0.0))
        throw std::domain_error("tustin: I - A dt/2 is singular (a pole at s = 2/dt)");
    discrete_state_space<S, Nx, Nu, Ny> d;
    d.A = lu.solve(id + p.A * (dt / S(2)));
    const matrix<S, Nx, Nu> w = lu.solve(p.B);
    d.B = w * dt;
    d.C = p.C * lu.inverse();
    d.D = p.D + p.C * w * (dt / S(2));
    d.dt = dt;
    return d;
}

}  // namespace sloop
