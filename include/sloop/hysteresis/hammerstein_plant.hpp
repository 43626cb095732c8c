#pragma once
// A rate-independent hysteresis element in front of linear dynamics (a
// Hammerstein plant): u -> H[u] -> dx/dt = A x + B H, y = C x + D H. Its
// sampled(dt) updates H once per sample and advances the linear part exactly
// (zero-order hold), so it runs in closed_loop, simulate and ise unchanged.

#include <sloop/blocks/state_space.hpp>
#include <sloop/hysteresis/operator.hpp>
#include <sloop/sim/discretize.hpp>

#include <limits>
#include <type_traits>
#include <utility>

namespace sloop {

// Two hysteresis operators in series with a clamp between them: a
// compensator (an inverse operator) feeding an actuator through its drive
// limits, e.g. 0..180 V.
template <HysteresisOperator A, HysteresisOperator B>
struct hysteresis_cascade {
    static_assert(std::is_same_v<scalar_t<A>, scalar_t<B>>, "hysteresis_cascade: both operators must use one scalar");
    using S = scalar_t<A>;
    using scalar_type = S;
    static constexpr int states = A::states + B::states;
    using state_type = vector<S, states>;

    A first;
    B second;
    S lower = S(-std::numeric_limits<double>::infinity());
    S upper = S(std::numeric_limits<double>::infinity());

    [[nodiscard]] state_type initial_state() const {
        state_type s;
        s.template head<A::states>() = first.initial_state();
        s.template tail<B::states>() = second.initial_state();
        return s;
    }
    S update(state_type& s, S v) const {
        typename A::state_type sa = s.template head<A::states>();
        typename B::state_type sb = s.template tail<B::states>();
        S w = first.update(sa, v);
        if (w < lower) w = lower;
        if (w > upper) w = upper;
        const S y = second.update(sb, w);
        s.template head<A::states>() = sa;
        s.template tail<B::states>() = sb;
        return y;
    }
    void validate() const {
        detail::validate_if_able(first);
        detail::validate_if_able(second);
        const double lo = value_of(lower), hi = value_of(upper);
        if (!(lo < std::numeric_limits<double>::infinity()))
            throw detail::parameter_error("hysteresis_cascade", "lower", lo, "a number below +inf (-inf for no limit)");
        if (!(hi > -std::numeric_limits<double>::infinity()))
            throw detail::parameter_error("hysteresis_cascade", "upper", hi, "a number above -inf (+inf for no limit)");
        if (!(lo <= hi))
            throw detail::parameter_error("hysteresis_cascade", "lower", lo,
                                          "a lower limit <= upper = " + detail::format_number(hi));
    }
    template <class T>
    [[nodiscard]] auto cast() const {
        using CA = decltype(first.template cast<T>());
        using CB = decltype(second.template cast<T>());
        return hysteresis_cascade<CA, CB>{first.template cast<T>(), second.template cast<T>(), T(lower), T(upper)};
    }
};

template <HysteresisOperator H, int Nx>
struct hammerstein_stepper {
    using S = scalar_t<H>;
    using scalar_type = S;
    static constexpr int states = Nx + H::states;
    using state_type = vector<S, states>;
    H hysteresis;
    matrix<S, Nx, Nx> A;
    vector<S, Nx> B;
    matrix<S, 1, Nx> C;
    S D;

    [[nodiscard]] state_type initial_state() const {
        state_type x = state_type::Zero();
        x.template tail<H::states>() = hysteresis.initial_state();
        return x;
    }
    [[nodiscard]] vector<S, 1> output(const state_type& x, const vector<S, 1>& u) const {
        const typename H::state_type m = x.template tail<H::states>();
        const S w = D == S(0) ? S(0) : peek(hysteresis, m, u(0));
        return vector<S, 1>::Constant((C * x.template head<Nx>())(0) + D * w);
    }
    void advance(state_type& x, const vector<S, 1>& u) const {
        typename H::state_type m = x.template tail<H::states>();
        const S w = hysteresis.update(m, u(0));
        // Segment assignments, not a comma initializer: with Nx = 1 GCC warns
        // about a packet load on the one-element temporary.
        const vector<S, Nx> xl = A * x.template head<Nx>() + B * w;
        x.template head<Nx>() = xl;
        x.template tail<H::states>() = m;
    }
};

template <HysteresisOperator H, int Nx>
struct hammerstein_plant {
    using S = scalar_t<H>;
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    static constexpr int states = Nx + H::states;
    using state_type = vector<S, states>;  // (linear state, hysteresis memory)

    H hysteresis;
    state_space<S, Nx, 1, 1> linear;

    [[nodiscard]] state_type initial_state() const {
        state_type x;
        x.template head<Nx>() = linear.initial_state();
        x.template tail<H::states>() = hysteresis.initial_state();
        return x;
    }
    // For an integrator: the memory is frozen between samples (it changes
    // only when the input does, and the loop holds the input).
    [[nodiscard]] state_type derivative(const state_type& x, const vector<S, 1>& u) const {
        const typename H::state_type m = x.template tail<H::states>();
        const vector<S, 1> w = vector<S, 1>::Constant(peek(hysteresis, m, u(0)));
        state_type d = state_type::Zero();
        d.template head<Nx>() = linear.derivative(x.template head<Nx>(), w);
        return d;
    }
    [[nodiscard]] vector<S, 1> output(const state_type& x, const vector<S, 1>& u) const {
        const typename H::state_type m = x.template tail<H::states>();
        return linear.output(x.template head<Nx>(), vector<S, 1>::Constant(peek(hysteresis, m, u(0))));
    }
    // Exact between samples: ZOH of the linear part with H[u_k] held. The
    // discretization runs on the plant's scalar; K is the loop's scalar (a
    // dual-number controller drives a double plant through a dual stepper).
    template <class K = S>
    [[nodiscard]] auto sampled(double dt) const {
        const auto d = zoh(linear, S(dt));
        if constexpr (std::is_same_v<K, S>) {
            return hammerstein_stepper<H, Nx>{hysteresis, d.A, d.B, d.C, d.D(0, 0)};
        } else {
            using HK = decltype(hysteresis.template cast<K>());
            return hammerstein_stepper<HK, Nx>{hysteresis.template cast<K>(), d.A.template cast<K>(),
                                               d.B.template cast<K>(), d.C.template cast<K>(), K(d.D(0, 0))};
        }
    }
    // Checked once where a loop is built (never per step).
    void validate() const {
        detail::validate_if_able(hysteresis);
        linear.validate();
    }
    template <class T>
    [[nodiscard]] auto cast() const {
        using CH = decltype(hysteresis.template cast<T>());
        return hammerstein_plant<CH, Nx>{hysteresis.template cast<T>(), linear.template cast<T>()};
    }
};

template <HysteresisOperator H, int Nx>
[[nodiscard]] hammerstein_plant<H, Nx> hammerstein(H hysteresis, const state_space<scalar_t<H>, Nx, 1, 1>& linear) {
    return {std::move(hysteresis), linear};
}

}  // namespace sloop
