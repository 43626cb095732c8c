#pragma once
// Digital PID in parallel form, kp + ki/s + kd s/(Tf s + 1), run once per
// sample: forward-Euler integral, backward-Euler derivative filter (stable
// for every filter time Tf >= 0; Tf = 0 gives the plain backward difference), optional
// derivative on the measurement, and anti-windup against the drive's limits.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>

#include <cmath>
#include <type_traits>

namespace sloop {

enum class anti_windup {
    none,              // integrate whatever the drive does
    clamping,          // stop integrating while saturated and the error pushes further out
    back_calculation,  // bleed the integrator by (applied - commanded) / tracking_time
};

enum class derivative_on { error, measurement };

template <class S>
struct pid {
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    static constexpr bool lane_safe = true;  // branches are selects: runs on lanes<T, N>

    S kp = S(0);
    S ki = S(0);
    S kd = S(0);
    S filter_time = S(0);  // Tf, the derivative filter's time constant, seconds (was tf)
    anti_windup windup = anti_windup::clamping;
    derivative_on derivative = derivative_on::error;
    // Back-calculation time constant; 0 picks sqrt(Ti Td) (Astrom & Hagglund),
    // or Ti when there is no derivative action.
    S tracking_time = S(0);

    struct state_type {
        S integral = S(0);  // ki * integral of the error, in command units
        S filtered = S(0);  // output of the derivative filter
        S previous = S(0);  // previous input of the derivative (error or -y)
    };

    [[nodiscard]] state_type initial_state() const { return {}; }

    [[nodiscard]] vector<S, 1> step(state_type& s, const vector<S, 1>& r, const vector<S, 1>& y, S dt,
                                    const limits<S, 1>& range) const {
        const S e = r(0) - y(0);
        const S din = derivative == derivative_on::error ? e : S(-y(0));
        const S d = (filter_time * s.filtered + kd * (din - s.previous)) / (filter_time + dt);
        const S u = kp * e + s.integral + d;
        const S lo = range.lower(0);
        const S hi = range.upper(0);
        switch (windup) {
            case anti_windup::none:
                s.integral += ki * dt * e;
                break;
            case anti_windup::clamping: {
                // Lane by lane on lanes<T, N>; on a plain scalar the branch it reads as.
                const S push = ki * e;
                const auto held = (u > hi && push > S(0)) || (u < lo && push < S(0));
                add_where(!held, s.integral, S(ki * dt * e));
                break;
            }
            case anti_windup::back_calculation: {
                const S applied = clamp_to(u, lo, hi);
                s.integral += dt * (ki * e + (applied - u) / effective_tracking_time(dt));
                break;
            }
        }
        s.filtered = d;
        s.previous = din;
        return vector<S, 1>::Constant(u);
    }

    // Never below dt: a faster bleed than one sample makes the recursion oscillate.
    // Ti = kp/ki and Td = kd/kp are taken by magnitude: gains of mixed sign
    // would otherwise give a negative or NaN time constant.
    [[nodiscard]] S effective_tracking_time(S dt) const {
        using std::abs;
        using std::sqrt;
        S t = tracking_time;
        const auto unset = !(t > S(0));
        if (any_lane(unset)) {
            const auto has_i = ki != S(0) && kp != S(0);
            const auto has_pid = has_i && kd != S(0);
            // Computed only where some lane needs it: a plain scalar never divides by ki = 0.
            const S pi = any_lane(has_i) ? S(abs(kp / ki)) : dt;
            const S full = any_lane(has_pid) ? S(sqrt(abs((kp / ki) * (kd / kp)))) : dt;
            t = select(unset, select(has_pid, full, select(has_i, pi, dt)), t);
        }
        return select(t < dt, dt, t);
    }

    // Checked once where a loop or a cost is built, not in step(): the
    // kernel stays a few multiply-adds. A filter_time < 0 would put the filter's pole
    // outside the unit circle; an enum value outside its list would make
    // step() skip the integrator silently.
    void validate() const {
        detail::require_finite("pid", "kp", kp, "a finite value (the proportional gain)");
        detail::require_finite("pid", "ki", ki, "a finite value (the integral gain)");
        detail::require_finite("pid", "kd", kd, "a finite value (the derivative gain)");
        detail::require_finite_non_negative("pid", "filter_time", filter_time,
                                            "a finite value >= 0 (the derivative filter time constant)");
        detail::require_finite_non_negative(
            "pid", "tracking_time", tracking_time,
            "a finite value >= 0 (the back-calculation time constant; 0 picks one from the gains)");
        switch (windup) {
            case anti_windup::none:
            case anti_windup::clamping:
            case anti_windup::back_calculation: break;
            default:
                throw detail::parameter_error("pid", "windup",
                                              static_cast<double>(static_cast<std::underlying_type_t<anti_windup>>(windup)),
                                              "anti_windup::none, clamping or back_calculation");
        }
        switch (derivative) {
            case derivative_on::error:
            case derivative_on::measurement: break;
            default:
                throw detail::parameter_error(
                    "pid", "derivative",
                    static_cast<double>(static_cast<std::underlying_type_t<derivative_on>>(derivative)),
                    "derivative_on::error or derivative_on::measurement");
        }
    }

    template <class T>
    [[nodiscard]] pid<T> cast() const {
        return {T(kp), T(ki), T(kd), T(filter_time), windup, derivative, T(tracking_time)};
    }

    // Tunable (core/tunable.hpp): the gains kp, ki, kd; the filter, the
    // anti-windup and the tracking time are kept.
    static constexpr int parameter_count = 3;
    [[nodiscard]] vector<S, 3> parameters() const { return vector<S, 3>(kp, ki, kd); }
    template <class T>
    [[nodiscard]] pid<T> with_parameters(const vector<T, 3>& p) const {
        pid<T> c = cast<T>();
        c.kp = p(0);
        c.ki = p(1);
        c.kd = p(2);
        return c;
    }
};

}  // namespace sloop
