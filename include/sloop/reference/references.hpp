#pragma once
// Reference signals. All are zero before t = 0 (a loop starts at rest), so a
// reference that is non-zero at t = 0 is a step there. Piecewise-constant ones
// (step, pwm) also say when they next change, which exact cost integrals use.

#include <sloop/core/concepts.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace sloop {

template <class S>
struct step {
    using scalar_type = S;
    S amplitude = S(1);
    S time = S(0);  // when the step happens
    S offset = S(0);

    [[nodiscard]] S value(S t) const {
        if (t < S(0)) return S(0);
        return t >= time ? offset + amplitude : offset;
    }
    // First instant strictly after t at which the value jumps (+inf if none).
    [[nodiscard]] S next_change(S t) const {
        if (t < S(0) && S(0) < time) return S(0);
        return t < time ? time : std::numeric_limits<S>::infinity();
    }
};

// High (offset + amplitude) for the first `duty` fraction of each period,
// low (offset) for the rest, starting high at t = 0. A non-empty
// duty_sequence replaces `duty`: period k uses duty_sequence[k % size],
// which is the paper's duty-cycle PWM (its Fig. 13).
template <class S>
struct pwm {
    using scalar_type = S;
    S amplitude = S(1);
    S frequency = S(1);  // Hz
    S duty = S(0.5);     // fraction of the period spent high, in [0, 1]
    S offset = S(0);
    std::vector<S> duty_sequence{};

    [[nodiscard]] S duty_of_period(long long k) const {
        if (duty_sequence.empty()) return duty;
        const auto n = static_cast<long long>(duty_sequence.size());
        return duty_sequence[static_cast<std::size_t>(((k % n) + n) % n)];
    }

    [[nodiscard]] S value(S t) const {
        if (t < S(0)) return S(0);
        const S periods = t * frequency;
        const S whole = std::floor(periods);
        const S d = duty_sequence.empty() ? duty : duty_of_period(static_cast<long long>(whole));
        return periods - whole < d ? offset + amplitude : offset;
    }

    [[nodiscard]] S next_change(S t) const {
        if (t < S(0)) return S(0);
        const S periods = t * frequency;
        auto k = static_cast<long long>(std::floor(periods));
        // Walk at most two periods: a duty of 0 or 1 removes an edge.
        for (int guard = 0; guard < 2 * static_cast<int>(duty_sequence.size() + 2); ++guard, ++k) {
            const S fall = (S(k) + duty_of_period(k)) / frequency;
            const S rise = S(k + 1) / frequency;
            const S dk = duty_of_period(k);
            const S dnext = duty_of_period(k + 1);
            if (dk > S(0) && dk < S(1) && fall > t) return fall;
            // At a period boundary the value changes unless it stays high (duty 1
            // then > 0) or stays low (duty < 1 then duty 0).
            const bool was_high = dk >= S(1);
            const bool is_high = dnext > S(0);
            if (rise > t && was_high != is_high) return rise;
        }
        return std::numeric_limits<S>::infinity();
    }

    void validate() const {
        if (!(frequency > S(0))) throw std::invalid_argument("pwm: frequency must be positive");
        auto ok = [](S d) { return d >= S(0) && d <= S(1); };
        if (!ok(duty)) throw std::invalid_argument("pwm: duty must lie in [0, 1]");
        for (S d : duty_sequence)
            if (!ok(d)) throw std::invalid_argument("pwm: every duty in duty_sequence must lie in [0, 1]");
    }
};

// Symmetric triangle from offset (t = 0) up to offset + amplitude at half a
// period and back: continuous at t = 0, like a ramp-up experiment.
template <class S>
struct triangle {
    using scalar_type = S;
    S amplitude = S(1);
    S frequency = S(1);
    S offset = S(0);

    [[nodiscard]] S value(S t) const {
        using std::abs;
        using std::floor;
        if (t < S(0)) return S(0);
        const S p = t * frequency;
        const S phase = p - floor(p);
        return offset + amplitude * (S(1) - abs(S(2) * phase - S(1)));
    }
};

template <class S>
struct sine {
    using scalar_type = S;
    S amplitude = S(1);
    S frequency = S(1);
    S phase = S(0);  // radians
    S offset = S(0);

    [[nodiscard]] S value(S t) const {
        using std::sin;
        if (t < S(0)) return S(0);
        return offset + amplitude * sin(S(2) * std::numbers::pi_v<S> * frequency * t + phase);
    }
};

template <class R>
concept PiecewiseConstantReference = Reference<R> && requires(const R& r, scalar_t<R> t) {
    { r.next_change(t) } -> std::convertible_to<scalar_t<R>>;
};

}  // namespace sloop
