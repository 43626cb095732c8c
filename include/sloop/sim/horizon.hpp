#pragma once
// The time grid of a sampled simulation: a sample time and a duration.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/types.hpp>

#include <cmath>
#include <stdexcept>

namespace sloop {

template <class S>
struct horizon {
    S dt = S(1e-6);
    S duration = S(0);

    // Number of controller samples, t_k = k dt for k = 0 .. steps() - 1.
    [[nodiscard]] long long steps() const {
        validate();
        return std::llround(value_of(duration) / value_of(dt));
    }

    void validate() const {
        detail::require_sample_time("horizon", "dt", dt);
        if (!(value_of(duration) >= 0.0) || !is_finite(duration))
            throw std::invalid_argument("horizon: duration must be non-negative and finite");
        if (value_of(duration) / value_of(dt) > 1e12)
            throw std::invalid_argument("horizon: more than 1e12 steps; raise dt or shorten the duration");
    }
};

template <class S>
horizon(S, S) -> horizon<S>;

}  // namespace sloop
