#pragma once
// How the loop advances a plant over one controller sample with its input
// held: exactly (zero-order hold) for a linear plant, by fixed-step RK4 with
// sub-steps for any other plant, or by the plant's own sampled(dt) when it
// provides one (a plant that knows a better way to step itself).

#include <sloop/core/concepts.hpp>
#include <sloop/sim/discretize.hpp>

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

template <class P, class S>
concept SelfSampling = requires(const P& p, S dt) { p.sampled(dt); };

// The stepper for plant p at sample time dt, running on scalar K.
template <class K, Plant P>
[[nodiscard]] auto make_stepper(const P& p, double dt, rk4_options opt = {}) {
    if constexpr (SelfSampling<P, double>) {
        // A self-sampling plant on another scalar is asked for a stepper on K.
        if constexpr (std::is_same_v<scalar_t<P>, K>)
            return p.sampled(dt);
        else
            return p.template sampled<K>(dt);
    } else if constexpr (LinearPlant<P>) {
        using S = scalar_t<P>;
        const state_space<S, P::states, P::inputs, P::outputs> ss{p.A, p.B, p.C, p.D};
        const auto d = zoh(ss, S(dt));
        return zoh_stepper<K, P::states, P::inputs, P::outputs>{d.A.template cast<K>(), d.B.template cast<K>(),
                                                                d.C.template cast<K>(), d.D.template cast<K>(),
                                                                !d.D.isZero(0.0)};
    } else {
        static_assert(std::is_same_v<scalar_t<P>, K> || requires { p.template cast<K>(); },
                      "make_stepper: a nonlinear plant on another scalar must provide cast<K>()");
        const auto& q = cast_scalar<K>(p);
        using Q = std::remove_cvref_t<decltype(q)>;
        const int n = opt.substeps < 1 ? 1 : opt.substeps;
        return rk4_stepper<K, Q>{q, K(dt / n), n};
    }
}

}  // namespace sloop
