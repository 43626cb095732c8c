#pragma once
// Bouc-Wen models: the hysteretic oscillator of the Noel & Schoukens
// identification benchmark (a Plant), and the piezo form of the Bouc-Wen
// element driven by the input rate (a HysteresisOperator, advanced exactly).

#include <sloop/hysteresis/operator.hpp>

#include <cmath>

namespace sloop {

// mL y'' + cL y' + kL y + z = u,
// z' = alpha y' - beta (gamma |y'| |z|^(nu-1) z + delta y' |z|^nu);
// defaults are the benchmark's published parameters (Noel & Schoukens,
// "Hysteretic benchmark with a dynamic nonlinearity", 2016). State (y, y', z).
template <class S>
struct bouc_wen_oscillator {
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    static constexpr int states = 3;
    using state_type = vector<S, 3>;

    S mL = S(2);
    S cL = S(10);
    S kL = S(5e4);
    S alpha = S(5e4);
    S beta = S(1e3);
    S gamma = S(0.8);
    S delta = S(-1.1);
    S nu = S(1);

    [[nodiscard]] state_type initial_state() const { return state_type::Zero(); }

    [[nodiscard]] state_type derivative(const state_type& x, const vector<S, 1>& u) const {
        using std::abs;
        using std::pow;
        const S v = x(1);
        const S z = x(2);
        const S az = abs(z);
        S nonlinear;
        if (value_of(nu) == 1.0) {
            nonlinear = gamma * abs(v) * z + delta * v * az;  // nu = 1 needs no pow
        } else if (value_of(az) == 0.0) {
            nonlinear = S(0);
        } else {
            const S azn = pow(az, nu);
            nonlinear = gamma * abs(v) * (azn / az) * z + delta * v * azn;
        }
        state_type d;
        d(0) = v;
        d(1) = (u(0) - kL * x(0) - cL * v - z) / mL;
        d(2) = alpha * v - beta * nonlinear;
        return d;
    }
    [[nodiscard]] vector<S, 1> output(const state_type& x, const vector<S, 1>&) const {
        return vector<S, 1>::Constant(x(0));
    }

    // Checked once where a loop is built (never per step).
    void validate() const {
        constexpr const char* who = "bouc_wen_oscillator";
        if (!(value_of(mL) > 0.0) || !is_finite(mL))
            throw detail::parameter_error(who, "mL", value_of(mL), "a finite mass > 0");
        detail::require_finite(who, "cL", cL, "a finite value (the damping)");
        detail::require_finite(who, "kL", kL, "a finite value (the stiffness)");
        detail::require_finite(who, "alpha", alpha, "a finite value");
        detail::require_finite(who, "beta", beta, "a finite value");
        detail::require_finite(who, "gamma", gamma, "a finite value");
        detail::require_finite(who, "delta", delta, "a finite value");
        if (!(value_of(nu) > 0.0) || !is_finite(nu))
            throw detail::parameter_error(who, "nu", value_of(nu), "a finite exponent > 0");
    }

    template <class T>
    [[nodiscard]] bouc_wen_oscillator<T> cast() const {
        return {T(mL), T(cL), T(kL), T(alpha), T(beta), T(gamma), T(delta), T(nu)};
    }
};

// Piezo Bouc-Wen element (Low & Guo 1995; Rakotondrabe, IEEE T-ASE 2011):
// output d v - h with h' = alpha d v' - beta |v'| h - gamma v' |h|. Dividing
// by v' shows h depends on the path of v only, not its speed, so each sample
// is advanced exactly: along a monotone segment of length xi, g = sign(dv) h
// obeys dg/dxi = alpha d - beta g - gamma |g|, linear on each side of g = 0.
template <class S>
struct bouc_wen_hysteresis {
    using scalar_type = S;
    static constexpr int states = 2;
    using state_type = vector<S, 2>;  // (h, previous input)

    S d = S(1);
    S alpha = S(0.3);
    S beta = S(0.5);
    S gamma = S(0.1);
    S initial_input = S(0);

    [[nodiscard]] state_type initial_state() const { return state_type(S(0), initial_input); }

    S update(state_type& s, S v) const {
        const S dv = v - s(1);
        const double sign = value_of(dv) >= 0.0 ? 1.0 : -1.0;
        S xi = sign * dv;
        S g = sign * s(0);
        const S drive = alpha * d;
        if (value_of(xi) > 0.0) {
            if (value_of(g) * value_of(drive) < 0.0) {
                // g heads toward zero; if it reaches it inside this segment,
                // go on from zero on the other side with the other slope.
                const S c = value_of(g) >= 0.0 ? beta + gamma : beta - gamma;
                const S g_end = segment(g, drive, c, xi);
                if (value_of(g_end) * value_of(g) <= 0.0) {
                    const S xi_zero = zero_crossing(g, drive, c);
                    xi -= xi_zero;
                    g = S(0);
                } else {
                    xi = S(0);
                    g = g_end;
                }
            }
            if (value_of(xi) > 0.0) {
                const bool positive = value_of(g) > 0.0 || (value_of(g) == 0.0 && value_of(drive) >= 0.0);
                g = segment(g, drive, positive ? beta + gamma : beta - gamma, xi);
            }
        }
        s(0) = sign * g;
        s(1) = v;
        return d * v - s(0);
    }

    // Finite parameters; the sign of beta -/+ gamma is left free (a
    // negative one is a loop that grows with the input path, not an error).
    void validate() const {
        constexpr const char* who = "bouc_wen_hysteresis";
        detail::require_finite(who, "d", d, "a finite value (the piezo coefficient)");
        detail::require_finite(who, "alpha", alpha, "a finite value");
        detail::require_finite(who, "beta", beta, "a finite value");
        detail::require_finite(who, "gamma", gamma, "a finite value");
        detail::require_finite(who, "initial_input", initial_input, "a finite value");
    }

    template <class T>
    [[nodiscard]] bouc_wen_hysteresis<T> cast() const {
        return {T(d), T(alpha), T(beta), T(gamma), T(initial_input)};
    }

private:
    // g(xi) for dg/dxi = a - c g: g0 e^{-c xi} + a (1 - e^{-c xi}) / c, written
    // with expm1 so that c -> 0 gives the linear limit g0 + a xi.
    static S segment(S g0, S a, S c, S xi) {
        using std::exp;
        using std::expm1;
        const S cx = c * xi;
        const S phi = std::abs(value_of(cx)) < 1e-8 ? S(xi * (S(1) - cx / S(2))) : S(-expm1(-cx) / c);
        return g0 * exp(-cx) + a * phi;
    }
    // Where g0 e^{-c xi} + a phi = 0: xi = log1p(-c g0 / a) / c.
    static S zero_crossing(S g0, S a, S c) {
        using std::log1p;
        const S q = c * g0 / a;
        return std::abs(value_of(q)) < 1e-8 ? S(-g0 / a * (S(1) + q / S(2))) : S(log1p(-q) / c);
    }
};

}  // namespace sloop
