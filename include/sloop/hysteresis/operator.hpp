#pragma once
// What every rate-independent hysteresis element offers (HysteresisOperator):
// a fixed-size memory state advanced once per input sample, and the play
// operator that Prandtl-Ishlinskii and Maxwell-slip models are built from.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <string_view>

namespace sloop {

// A hysteresis operator maps an input sample to an output sample and keeps
// its memory in a fixed-size Eigen vector, so that a plant can carry it in
// its state and an integrator can copy it without allocation.
template <class H>
concept HysteresisOperator =
    HasScalar<H> && requires { { H::states } -> std::convertible_to<int>; } && HasState<H> &&
    requires(const H& h, typename H::state_type& s, typename H::scalar_type v) {
        { h.update(s, v) } -> std::convertible_to<typename H::scalar_type>;
    };

// The output the operator would give for input v without committing the
// memory (what an output map y = h(x, u) needs).
template <HysteresisOperator H>
[[nodiscard]] typename H::scalar_type peek(const H& h, const typename H::state_type& s,
                                           typename H::scalar_type v) {
    typename H::state_type c = s;
    return h.update(c, v);
}

// One play (backlash) operator with threshold r >= 0: the output follows the
// input only once it is more than r away, y = max(v - r, min(v + r, y_prev)).
template <class S>
[[nodiscard]] S play(S v, S r, S previous) {
    const S lo = v - r;
    const S hi = v + r;
    if (previous < lo) return lo;
    if (previous > hi) return hi;
    return previous;
}

// Applies operator h from its initial state to every sample of v. The
// operator's parameters and the record are checked once per call, not per
// sample: a play ignores a NaN input (every comparison with it is false), so
// an unchecked NaN sample would vanish from the output without a trace.
template <HysteresisOperator H>
[[nodiscard]] Eigen::Matrix<typename H::scalar_type, Eigen::Dynamic, 1> response_of(
    const H& h, const Eigen::Matrix<typename H::scalar_type, Eigen::Dynamic, 1>& v, std::string_view who = "response_of") {
    detail::validate_if_able(h);
    detail::require_finite_entries(who, "v", v, "a finite input sample");
    Eigen::Matrix<typename H::scalar_type, Eigen::Dynamic, 1> y(v.size());
    auto s = h.initial_state();
    for (Eigen::Index k = 0; k < v.size(); ++k) y(k) = h.update(s, v(k));
    return y;
}

namespace detail {
inline void require_finite_record(const Eigen::VectorXd& v, const char* who) {
    if (!v.allFinite()) throw std::invalid_argument(std::string(who) + ": the input record holds a non-finite sample");
}
}  // namespace detail

}  // namespace sloop
