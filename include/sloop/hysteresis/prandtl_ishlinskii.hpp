#pragma once
// Prandtl-Ishlinskii operator: a weighted sum of N play operators,
// y = c_out + sum_i w_i F_{r_i}[v - c_in], and its exact inverse, which is
// again a Prandtl-Ishlinskii operator (Krejci & Kuhnen 2001; Kuhnen 2003).

#include <sloop/hysteresis/operator.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

namespace sloop {

template <class S, int N>
struct prandtl_ishlinskii {
    static_assert(N >= 1, "prandtl_ishlinskii: at least one play operator (N >= 1) is needed");
    using scalar_type = S;
    static constexpr int states = N;
    using state_type = vector<S, N>;

    // Ascending; thresholds(0) = 0 makes the first play the identity, the
    // elastic part the inverse construction needs.
    vector<S, N> thresholds = vector<S, N>::Zero();
    vector<S, N> weights = vector<S, N>::Zero();
    S input_offset = S(0);   // c_in: the input at which the virgin memory sits
    S output_offset = S(0);  // c_out
    state_type initial = state_type::Zero();  // play outputs at the start

    [[nodiscard]] state_type initial_state() const { return initial; }

    // Per-sample kernel: N plays and a dot product, no allocation.
    S update(state_type& s, S v) const {
        const S w = v - input_offset;
        S y = output_offset;
        for (int i = 0; i < N; ++i) {
            s(i) = play(w, thresholds(i), s(i));
            y += weights(i) * s(i);
        }
        return y;
    }

    // Throws std::invalid_argument for a non-finite input sample or parameter.
    [[nodiscard]] Eigen::Matrix<S, Eigen::Dynamic, 1> response(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
        return response_of(*this, v, "prandtl_ishlinskii::response");
    }

    // Finite parameters and thresholds >= 0 (a play with a negative
    // threshold has crossed bounds and no meaning). Weights may have any
    // sign: a Maxwell-slip model maps to negative ones.
    void validate() const {
        constexpr std::string_view who = "prandtl_ishlinskii";
        detail::require_finite_entries(who, "weights", weights, "a finite weight");
        for (int i = 0; i < N; ++i)
            if (!(value_of(thresholds(i)) >= 0.0) || !is_finite(thresholds(i)))
                throw detail::parameter_error(who, "thresholds(" + std::to_string(i) + ")", value_of(thresholds(i)),
                                              "a finite threshold >= 0");
        detail::require_finite(who, "input_offset", input_offset, "a finite value");
        detail::require_finite(who, "output_offset", output_offset, "a finite value");
        detail::require_finite_entries(who, "initial", initial, "a finite play output");
    }

    // The loading curve y = sum_i w_i (v - r_i)^+ has slope W_i = w_0 + ... + w_i
    // between r_i and r_{i+1}; the operator is invertible iff every W_i > 0.
    void check_invertible() const {
        if (!all_finite(thresholds) || !all_finite(weights))
            throw std::invalid_argument("prandtl_ishlinskii: thresholds and weights must be finite");
        if (value_of(thresholds(0)) != 0.0)
            throw std::domain_error("prandtl_ishlinskii::inverse: the first threshold must be 0 (an elastic part)");
        S partial = S(0);
        for (int i = 0; i < N; ++i) {
            if (i > 0 && !(value_of(thresholds(i)) > value_of(thresholds(i - 1))))
                throw std::domain_error("prandtl_ishlinskii::inverse: thresholds must be strictly increasing");
            partial += weights(i);
            if (!(value_of(partial) > 0.0))
                throw std::domain_error(
                    "prandtl_ishlinskii::inverse: a partial weight sum w_0 + ... + w_i is not positive, so the "
                    "operator is not strictly increasing and has no inverse");
        }
    }

    // Inverse of the operator whose play memory is s. With W_i = w_0+...+w_i:
    // r'_i = sum_{j<=i} w_j (r_i - r_j), w'_0 = 1/w_0,
    // w'_i = -w_i / (W_i W_{i-1}), z'_i = W_i z_i + sum_{j>i} w_j z_j
    // (Kuhnen, "Modeling, identification and compensation of complex
    // hysteretic nonlinearities", Eur. J. Control 9, 2003, eqs. 14-17).
    [[nodiscard]] prandtl_ishlinskii inverse(const state_type& s) const {
        check_invertible();
        prandtl_ishlinskii inv;
        S previous_sum = S(0);
        for (int i = 0; i < N; ++i) {
            S r = S(0);
            for (int j = 0; j <= i; ++j) r += weights(j) * (thresholds(i) - thresholds(j));
            const S sum = previous_sum + weights(i);
            inv.thresholds(i) = r;
            inv.weights(i) = i == 0 ? S(1) / weights(0) : S(-weights(i) / (sum * previous_sum));
            S z = sum * s(i);
            for (int j = i + 1; j < N; ++j) z += weights(j) * s(j);
            inv.initial(i) = z;
            previous_sum = sum;
        }
        inv.input_offset = output_offset;
        inv.output_offset = input_offset;
        return inv;
    }
    [[nodiscard]] prandtl_ishlinskii inverse() const { return inverse(initial); }

    template <class T>
    [[nodiscard]] prandtl_ishlinskii<T, N> cast() const {
        return {thresholds.template cast<T>(), weights.template cast<T>(), T(input_offset), T(output_offset),
                initial.template cast<T>()};
    }
};

}  // namespace sloop
