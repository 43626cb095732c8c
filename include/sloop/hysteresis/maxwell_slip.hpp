#pragma once
// Maxwell-slip model (Goldfarb & Celanovic, "Modeling piezoelectric stack
// actuators for control of micromanipulation", IEEE Control Systems 1997):
// N elasto-slide elements in parallel, each a spring of stiffness k_i in
// series with a slider that breaks away at force f_i, plus a linear spring.

#include <sloop/hysteresis/prandtl_ishlinskii.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

namespace sloop {

template <class S, int N>
struct maxwell_slip {
    static_assert(N >= 1, "maxwell_slip: at least one elasto-slide element (N >= 1) is needed");
    using scalar_type = S;
    static constexpr int states = N;
    using state_type = vector<S, N>;  // slider positions, relative to input_offset

    vector<S, N> stiffness = vector<S, N>::Ones();
    vector<S, N> breakaway = vector<S, N>::Ones();  // force at which element i slips
    S linear_stiffness = S(0);                      // an element that never slips
    S input_offset = S(0);
    S output_offset = S(0);
    state_type initial = state_type::Zero();

    [[nodiscard]] state_type initial_state() const { return initial; }

    // Element i stretches until |k_i (x - s_i)| = f_i, then its slider s_i
    // follows: s_i is a play of x with threshold f_i / k_i.
    S update(state_type& s, S v) const {
        const S x = v - input_offset;
        S force = output_offset + linear_stiffness * x;
        for (int i = 0; i < N; ++i) {
            s(i) = play(x, breakaway(i) / stiffness(i), s(i));
            force += stiffness(i) * (x - s(i));
        }
        return force;
    }

    // Throws std::invalid_argument for a non-finite input sample or a bad parameter.
    [[nodiscard]] Eigen::Matrix<S, Eigen::Dynamic, 1> response(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
        return response_of(*this, v, "maxwell_slip::response");
    }

    // update() divides by each stiffness, so they must be > 0.
    void validate() const {
        constexpr std::string_view who = "maxwell_slip";
        for (int i = 0; i < N; ++i) {
            if (!(value_of(stiffness(i)) > 0.0) || !is_finite(stiffness(i)))
                throw detail::parameter_error(who, "stiffness(" + std::to_string(i) + ")", value_of(stiffness(i)),
                                              "a finite stiffness > 0");
            if (!(value_of(breakaway(i)) >= 0.0) || !is_finite(breakaway(i)))
                throw detail::parameter_error(who, "breakaway(" + std::to_string(i) + ")", value_of(breakaway(i)),
                                              "a finite breakaway force >= 0");
        }
        detail::require_finite(who, "linear_stiffness", linear_stiffness, "a finite value");
        detail::require_finite(who, "input_offset", input_offset, "a finite value");
        detail::require_finite(who, "output_offset", output_offset, "a finite value");
        detail::require_finite_entries(who, "initial", initial, "a finite slider position");
    }

    // The same map as a Prandtl-Ishlinskii operator with N + 1 plays:
    // k (x - F_r[x]) expands to weights (k_lin + sum k_i, -k_1, ..., -k_N)
    // on thresholds (0, f_1/k_1, ..., f_N/k_N); this gives the inverse.
    [[nodiscard]] prandtl_ishlinskii<S, N + 1> to_prandtl_ishlinskii() const {
        prandtl_ishlinskii<S, N + 1> pi;
        pi.weights(0) = linear_stiffness + stiffness.sum();
        pi.thresholds(0) = S(0);
        pi.initial(0) = S(0);
        for (int i = 0; i < N; ++i) {
            if (!(value_of(stiffness(i)) > 0.0) || !(value_of(breakaway(i)) >= 0.0))
                throw std::domain_error("maxwell_slip: stiffness must be positive and breakaway non-negative");
            pi.thresholds(i + 1) = breakaway(i) / stiffness(i);
            pi.weights(i + 1) = -stiffness(i);
            pi.initial(i + 1) = initial(i);
        }
        pi.input_offset = input_offset;
        pi.output_offset = output_offset;
        return pi;
    }

    template <class T>
    [[nodiscard]] maxwell_slip<T, N> cast() const {
        return {stiffness.template cast<T>(), breakaway.template cast<T>(), T(linear_stiffness), T(input_offset),
                T(output_offset), initial.template cast<T>()};
    }
};

}  // namespace sloop
