#pragma once
// How the loop advances a plant over one controller sample with its input
// held: exactly (zero-order hold) for a linear plant, by fixed-step RK4 with
// sub-steps for any other plant, or by the plant's own sampled(dt) when it
// provides one (a plant that knows a better way to step itself). A discrete
// plant is advanced by its own recursion, once per sample, at its own dt.

#include <sloop/core/concepts.hpp>
#include <sloop/sim/discretize.hpp>

#include <cmath>
#include <type_traits>

namespace sloop {

template <class K, int Nx, int Nu, int Ny>
struct zoh_stepper {
    using scalar_type = K;
    using state_type = vector<K, Nx>;
    matrix<K, Nx, Nx> A;
    matrix<K, Nx, Nu> B;
    matrix<K, Ny, Nx> C;
    matrix<K, Ny, Nu> D;
    // Most plants have no feedthrough; skipping D keeps the previous input
    // off the sample-to-sample dependency chain.
    bool feedthrough = true;

    [[nodiscard]] state_type initial_state() const { return state_type::Zero(); }
    [[nodiscard]] vector<K, Ny> output(const state_type& x, const vector<K, Nu>& u) const {
        if (!feedthrough) return C * x;
        return C * x + D * u;
    }
    void advance(state_type& x, const vector<K, Nu>& u) const { x = A * x + B * u; }
};

namespace detail {

// One classical Runge-Kutta step of length h for x' = f(x, u(t)), given the
// input at the step's start, midpoint and end (all three equal for a held
// input). The one RK4 of the library: rk4_stepper and response() call it.
template <class P, class X, class S, class U>
void rk4_step(const P& plant, X& x, S h, const U& u0, const U& um, const U& u1) {
    const X k1 = plant.derivative(x, u0);
    const X k2 = plant.derivative(X(x + (h / S(2)) * k1), um);
    const X k3 = plant.derivative(X(x + (h / S(2)) * k2), um);
    const X k4 = plant.derivative(X(x + h * k3), u1);
    x = x + (h / S(6)) * (k1 + S(2) * k2 + S(2) * k3 + k4);
}

}  // namespace detail

struct rk4_options {
    int substeps = 8;
};

template <class K, Plant P>
struct rk4_stepper {
    using scalar_type = K;
    using state_type = typename P::state_type;
    P plant;
    K h;  // sub-step length
    int substeps;

    [[nodiscard]] state_type initial_state() const { return plant.initial_state(); }
    [[nodiscard]] auto output(const state_type& x, const vector<K, P::inputs>& u) const { return plant.output(x, u); }
    void advance(state_type& x, const vector<K, P::inputs>& u) const {
        for (int i = 0; i < substeps; ++i) detail::rk4_step(plant, x, h, u, u, u);
    }
};

// A discrete plant of any kind: one next() per controller sample.
template <class K, DiscretePlant P>
struct discrete_stepper {
    using scalar_type = K;
    using state_type = typename P::state_type;
    P plant;

    [[nodiscard]] state_type initial_state() const { return plant.initial_state(); }
    [[nodiscard]] auto output(const state_type& x, const vector<K, P::inputs>& u) const { return plant.output(x, u); }
    void advance(state_type& x, const vector<K, P::inputs>& u) const { x = plant.next(x, u); }
};

namespace detail {
// The exact stepper of a discrete linear model (A, B, C, D), on scalar K.
template <class K, class M>
[[nodiscard]] auto zoh_stepper_of(const M& d) {
    using S = std::remove_cvref_t<decltype(d.A)>;
    constexpr int Nx = S::RowsAtCompileTime;
    constexpr int Nu = std::remove_cvref_t<decltype(d.B)>::ColsAtCompileTime;
    constexpr int Ny = std::remove_cvref_t<decltype(d.C)>::RowsAtCompileTime;
    return zoh_stepper<K, Nx, Nu, Ny>{d.A.template cast<K>(), d.B.template cast<K>(), d.C.template cast<K>(),
                                      d.D.template cast<K>(), !d.D.isZero(0.0)};
}

// A discrete plant runs only at its own sample time: anything else would
// silently rescale time. Equal to 1e-9 relative (a dt read back from a file).
template <DiscretePlant P>
void require_plant_sample_time(const P& p, double dt) {
    const double own = static_cast<double>(value_of(p.dt));
    if (!(std::abs(own - dt) <= 1e-9 * std::abs(own)))
        throw parameter_error("run", "dt", dt,
                              "the discrete plant's own sample time, dt = " + format_number(own) +
                                  " s (run the loop at that dt, or convert the plant with d2c and zoh)");
}
}  // namespace detail

template <class P, class S>
concept SelfSampling = requires(const P& p, S dt) { p.sampled(dt); };

// The stepper for plant p at sample time dt, running on scalar K.
template <class K, LoopPlant P>
[[nodiscard]] auto make_stepper(const P& p, double dt, rk4_options opt = {}) {
    if constexpr (DiscretePlant<P>) {
        detail::require_plant_sample_time(p, dt);
        if constexpr (HasStateSpaceMatrices<P>) {
            return detail::zoh_stepper_of<K>(p);
        } else {
            static_assert(std::is_same_v<scalar_t<P>, K> || requires { p.template cast<K>(); },
                          "make_stepper: a discrete plant on another scalar must provide cast<K>()");
            const auto& q = cast_scalar<K>(p);
            return discrete_stepper<K, std::remove_cvref_t<decltype(q)>>{q};
        }
    } else if constexpr (SelfSampling<P, double>) {
        // A self-sampling plant on another scalar is asked for a stepper on K.
        if constexpr (std::is_same_v<scalar_t<P>, K>)
            return p.sampled(dt);
        else
            return p.template sampled<K>(dt);
    } else if constexpr (LinearPlant<P>) {
        using S = scalar_t<P>;
        const state_space<S, P::states, P::inputs, P::outputs> ss{p.A, p.B, p.C, p.D};
        return detail::zoh_stepper_of<K>(zoh(ss, S(dt)));
    } else {
        static_assert(std::is_same_v<scalar_t<P>, K> || requires { p.template cast<K>(); },
                      "make_stepper: a nonlinear plant on another scalar must provide cast<K>()");
        const auto& q = cast_scalar<K>(p);
        using Q = std::remove_cvref_t<decltype(q)>;
        if (opt.substeps < 1)
            throw detail::parameter_error("run", "integrator.substeps", opt.substeps, "at least 1 RK4 step per sample");
        return rk4_stepper<K, Q>{q, K(dt / opt.substeps), opt.substeps};
    }
}

}  // namespace sloop
