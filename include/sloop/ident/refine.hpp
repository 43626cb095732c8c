#pragma once
// Prediction-error refinement of a subspace model, the step MATLAB's ssest
// takes after its subspace start: minimize the mean squared SIMULATION error
// over A, B and x0 (C and D stay at their start values, which removes most of
// the similarity freedom), with an optimizer policy from sloop/optim. The
// simulation is written over its scalar, so bfgs gets exact gradients from
// dual numbers propagated through it.

#include <sloop/core/dual.hpp>
#include <sloop/ident/fit.hpp>
#include <sloop/ident/subspace.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/concepts.hpp>

#include <limits>
#include <stdexcept>
#include <type_traits>

namespace sloop {

template <int Nx, int Nu, int Ny>
struct refine_result {
    discrete_state_space<double, Nx, Nu, Ny> model;
    vector<double, Nx> x0 = vector<double, Nx>::Zero();
    double cost_before = 0.0;  // mean squared simulation error, outputs scaled to unit RMS
    double cost_after = 0.0;
    long evaluations = 0;
    bool converged = false;
};

namespace detail {

// Mean squared error of the simulated, RMS-scaled outputs; +inf when the
// simulation leaves the finite range (an unstable trial model).
template <int Nx, int Nu, int Ny>
struct simulation_error {
    static constexpr int parameters = Nx * Nx + Nx * Nu + Nx;
    const Eigen::MatrixXd* us;
    const Eigen::MatrixXd* ys;
    matrix<double, Ny, Nx> c;
    matrix<double, Ny, Nu> d;

    template <class S>
    S operator()(const vector<S, parameters>& p) const {
        matrix<S, Nx, Nx> a;
        matrix<S, Nx, Nu> b;
        vector<S, Nx> x;
        for (int j = 0; j < Nx; ++j)
            for (int i = 0; i < Nx; ++i) a(i, j) = p(j * Nx + i);
        for (int j = 0; j < Nu; ++j)
            for (int i = 0; i < Nx; ++i) b(i, j) = p(Nx * Nx + j * Nx + i);
        for (int i = 0; i < Nx; ++i) x(i) = p(Nx * Nx + Nx * Nu + i);
        const matrix<S, Ny, Nx> cs = c.template cast<S>();
        S sum(0);
        for (Eigen::Index k = 0; k < us->rows(); ++k) {
            const vector<double, Nu> uk = us->row(k).transpose();
            const vector<S, Ny> e = ys->row(k).transpose().template cast<S>() - cs * x - (d * uk).template cast<S>();
            sum += e.squaredNorm();
            x = (a * x + b * uk.template cast<S>()).eval();
            if (!is_finite(sum)) return S(std::numeric_limits<double>::infinity());
        }
        return sum / S(static_cast<double>(us->rows()));
    }
};

}  // namespace detail

// Refines (model, x0) on the data u (N x Nu), y (N x Ny); the optimizer is any
// policy with minimize(f, x0) (bfgs with automatic gradients by default),
// checked against this objective by the compiler.
template <int Nx, int Nu, int Ny, class DU, class DY, class Policy = bfgs>
    requires UnboundedOptimizerFor<Policy, detail::simulation_error<Nx, Nu, Ny>,
                                   detail::simulation_error<Nx, Nu, Ny>::parameters>
[[nodiscard]] refine_result<Nx, Nu, Ny> refine(const discrete_state_space<double, Nx, Nu, Ny>& start,
                                               const std::type_identity_t<vector<double, Nx>>& x0,
                                               const Eigen::MatrixBase<DU>& u,
                                               const Eigen::MatrixBase<DY>& y, const Policy& optimizer = {}) {
    detail::check_io(u, y, 2, "refine");
    if (u.cols() != Nu || y.cols() != Ny)
        throw std::invalid_argument("refine: the data channels do not match the model's inputs and outputs");
    if (!all_finite(start.A) || !all_finite(start.B) || !all_finite(start.C) || !all_finite(start.D) || !all_finite(x0))
        throw std::invalid_argument("refine: the start model has a non-finite entry");
    const Eigen::MatrixXd ud = u.template cast<double>(), yd = y.template cast<double>();
    const Eigen::VectorXd su = detail::channel_rms(ud, "refine", "input"), sy = detail::channel_rms(yd, "refine", "output");
    const Eigen::MatrixXd us = ud * su.cwiseInverse().asDiagonal(), ys = yd * sy.cwiseInverse().asDiagonal();

    // The same model acting on the scaled data: B su, C / sy, D su / sy.
    using objective = detail::simulation_error<Nx, Nu, Ny>;
    constexpr int P = objective::parameters;
    const objective f{&us, &ys, sy.cwiseInverse().asDiagonal() * start.C,
                      sy.cwiseInverse().asDiagonal() * start.D * su.asDiagonal()};
    const matrix<double, Nx, Nu> bs = start.B * su.asDiagonal();
    vector<double, P> p;
    p << Eigen::Map<const vector<double, Nx * Nx>>(start.A.data()), Eigen::Map<const vector<double, Nx * Nu>>(bs.data()), x0;

    refine_result<Nx, Nu, Ny> r;
    r.cost_before = f(p);
    if (!std::isfinite(r.cost_before))
        throw std::domain_error("refine: the start model's simulation diverges on these data");
    const auto opt = optimizer.minimize(f, p);
    const bool better = opt.value < r.cost_before;  // never return a worse model than the start
    const vector<double, P> q = better ? vector<double, P>(opt.x) : p;
    r.model = start;
    r.model.A = Eigen::Map<const matrix<double, Nx, Nx>>(q.data());
    r.model.B = Eigen::Map<const matrix<double, Nx, Nu>>(q.data() + Nx * Nx) * su.cwiseInverse().asDiagonal();
    r.x0 = q.template tail<Nx>();
    r.cost_after = better ? opt.value : r.cost_before;
    r.evaluations = opt.evaluations;
    r.converged = opt.converged;
    return r;
}

// Refines a subspace result in place of its model and initial state.
template <int Nx, int Nu, int Ny, class DU, class DY, class Policy = bfgs>
    requires UnboundedOptimizerFor<Policy, detail::simulation_error<Nx, Nu, Ny>,
                                   detail::simulation_error<Nx, Nu, Ny>::parameters>
[[nodiscard]] refine_result<Nx, Nu, Ny> refine(const subspace_result<Nx, Nu, Ny>& start, const Eigen::MatrixBase<DU>& u,
                                               const Eigen::MatrixBase<DY>& y, const Policy& optimizer = {}) {
    return refine(start.model, start.x0, u, y, optimizer);
}

}  // namespace sloop
