#pragma once
// Robustness constraints for tune: the tuned loop must be stable and keep a
// sensitivity peak, a phase margin or a delay margin within a limit,
// continuous or as sampled at dt (issue 11, item 5). The ISE alone rewards
// fragile gains; Garpinger, Hagglund & Astrom (Criteria and trade-offs in PID
// design, IFAC 2012) tune against a cost under a constraint on Ms, as these
// do. Each is a feasible(loop) predicate, composable with both_constraints;
// a saturating drive is judged by its small-signal loop.

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/types.hpp>
#include <sloop/frequency/margins.hpp>
#include <sloop/loop/small_signal.hpp>

#include <cmath>
#include <stdexcept>

namespace sloop {

namespace detail {

// dt == 0: the continuous loop by Routh-Hurwitz; dt > 0: the sampled loop's
// spectral radius. A loop without a polynomial (not well-posed) is unstable.
template <class L>
bool small_signal_stable(const L& loop, double dt) {
    const auto lin = small_signal_loop(loop);
    if (dt > 0.0) return sampled_spectral_radius(lin, dt) < 1.0 - 1e-9;
    try {
        return routh_hurwitz(characteristic_polynomial(lin)).stable;
    } catch (const std::domain_error&) {
        return false;
    }
}

inline void check_robust_dt(const char* who, double dt) {
    if (!(dt >= 0.0) || !std::isfinite(dt))
        throw parameter_error(who, "dt", dt, "0 (continuous) or a positive finite sample time (s)");
}

}  // namespace detail

// max |S(j w)| <= ms over the band (up to pi/dt when sampled), and stable:
// a small peak alone does not make a loop stable.
struct max_sensitivity {
    double ms = 1.4;
    double dt = 0.0;  // 0: continuous; > 0: the loop sampled at dt

    template <class L>
    bool operator()(const L& loop) const {
        if (!(ms >= 1.0) || !std::isfinite(ms))
            throw detail::parameter_error("max_sensitivity", "ms", ms, "a finite limit >= 1 on max |S|");
        detail::check_robust_dt("max_sensitivity", dt);
        if (!detail::small_signal_stable(loop, dt)) return false;
        const auto p = dt > 0.0 ? sensitivity_peaks(loop, dt) : sensitivity_peaks(loop);
        return p.ms <= ms;
    }
};

// The phase margin (MATLAB's, the gain crossover nearest instability) is at
// least `degrees`, and the loop is stable. A loop whose |L| never crosses 1
// has no phase margin to lose: it passes.
struct min_phase_margin {
    double degrees = 45.0;
    double dt = 0.0;

    template <class L>
    bool operator()(const L& loop) const {
        if (!(degrees > 0.0 && degrees < 180.0))
            throw detail::parameter_error("min_phase_margin", "degrees", degrees, "a phase margin in (0, 180) degrees");
        detail::check_robust_dt("min_phase_margin", dt);
        if (!detail::small_signal_stable(loop, dt)) return false;
        const auto m = dt > 0.0 ? margins(loop, dt) : margins(loop);
        for (const auto& c : m.phase_margins)
            if (c.margin < degrees) return false;
        return true;
    }
};

// The delay margin (s) is at least `seconds`, and the loop is stable.
struct min_delay_margin {
    double seconds = 1e-6;
    double dt = 0.0;

    template <class L>
    bool operator()(const L& loop) const {
        if (!(seconds > 0.0) || !std::isfinite(seconds))
            throw detail::parameter_error("min_delay_margin", "seconds", seconds, "a positive finite delay (s)");
        detail::check_robust_dt("min_delay_margin", dt);
        if (!detail::small_signal_stable(loop, dt)) return false;
        const auto m = dt > 0.0 ? margins(loop, dt) : margins(loop);
        return m.delay_margin >= seconds;
    }
};

}  // namespace sloop
