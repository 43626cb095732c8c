#pragma once
// Discrete SISO filters for the controller side of a loop: a transfer
// function in z (direct form II transposed, no heap), the bilinear (Tustin)
// transform of a continuous one with optional prewarping, and the usual
// second-order sections of nanopositioning: a notch on a resonance, a
// low-pass, a lead-lag. Each is generic over its scalar (dual numbers run
// through it) and evaluates its own frequency response.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>

#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sloop {

// H(z) = (b0 + b1 z^-1 + ... ) / (a0 + a1 z^-1 + ...), run as
// y[k] = (sum b_i u[k-i] - sum_{i>=1} a_i y[k-i]) / a0. Nb numerator and Na
// denominator coefficients, Na >= 1; a filter of order max(Nb, Na) - 1.
template <class S, int Nb, int Na>
struct discrete_transfer_function {
    static_assert(Nb >= 1 && Na >= 1, "discrete_transfer_function: at least one coefficient on each side");
    using scalar_type = S;
    static constexpr int order = (Nb > Na ? Nb : Na) - 1;
    std::array<S, static_cast<std::size_t>(Nb)> b{};
    std::array<S, static_cast<std::size_t>(Na)> a{};
    double dt = 1.0;  // the sample time it was designed for, seconds

    // The delay line of direct form II transposed: order entries.
    struct state_type {
        std::array<S, static_cast<std::size_t>(order > 0 ? order : 1)> w{};
    };
    [[nodiscard]] state_type initial_state() const { return {}; }

    [[nodiscard]] S step(state_type& s, const S& u) const {
        const S inv_a0 = S(1) / a[0];
        const S y = (coefficient(b, 0) * u + (order > 0 ? s.w[0] : S(0))) * inv_a0;
        for (int i = 0; i < order; ++i) {
            const S next = i + 1 < order ? s.w[static_cast<std::size_t>(i + 1)] : S(0);
            s.w[static_cast<std::size_t>(i)] = coefficient(b, i + 1) * u - coefficient(a, i + 1) * y + next;
        }
        return y;
    }

    // H(z) at z = exp(j w dt), w in rad/s.
    [[nodiscard]] std::complex<double> response(double w) const {
        const std::complex<double> zi = std::exp(std::complex<double>(0.0, -w * dt));  // z^-1
        std::complex<double> num = 0.0, den = 0.0, p = 1.0;
        for (int i = 0; i <= order; ++i) {
            num += value_of(coefficient(b, i)) * p;
            den += value_of(coefficient(a, i)) * p;
            p *= zi;
        }
        return num / den;
    }

    // Finite coefficients, a0 != 0, a positive finite dt. The entry's name is
    // formed only on the throwing path (no allocation when all is well).
    void validate() const {
        const auto check = [](const auto& c, const char* side, const char* what) {
            for (std::size_t i = 0; i < c.size(); ++i)
                if (!is_finite(c[i])) {
                    std::string name = side;
                    name.append("[").append(std::to_string(i)).append("]");
                    throw detail::parameter_error("discrete_transfer_function", name, value_of(c[i]), what);
                }
        };
        check(b, "b", "a finite numerator coefficient");
        check(a, "a", "a finite denominator coefficient");
        if (!(value_of(a[0]) != 0.0))
            throw detail::parameter_error("discrete_transfer_function", "a[0]", value_of(a[0]),
                                          "a non-zero leading denominator coefficient");
        detail::require_sample_time("discrete_transfer_function", "dt", dt);
    }

    template <class T>
    [[nodiscard]] discrete_transfer_function<T, Nb, Na> cast() const {
        discrete_transfer_function<T, Nb, Na> f;
        for (std::size_t i = 0; i < b.size(); ++i) f.b[i] = T(b[i]);
        for (std::size_t i = 0; i < a.size(); ++i) f.a[i] = T(a[i]);
        f.dt = dt;
        return f;
    }

private:
    template <std::size_t M>
    static S coefficient(const std::array<S, M>& c, int i) {
        return i < static_cast<int>(M) ? c[static_cast<std::size_t>(i)] : S(0);
    }
};

// A filter block for a controller's output: a scalar step(state&, u).
template <class F>
concept SampledFilter = HasScalar<F> && HasState<F> && requires(const F& f, typename F::state_type& s, const scalar_t<F>& u) {
    { f.step(s, u) } -> std::convertible_to<scalar_t<F>>;
};

// The bilinear transform of H(s) = (n0 s^N + ... + nN) / (d0 s^N + ... + dN)
// (coefficients highest power first, as MATLAB and scipy write them):
// s = K (z - 1) / (z + 1) with K = 2 / dt, or K = w / tan(w dt / 2) when
// prewarped at w rad/s, so that H(z) equals H(s) exactly at that frequency.
template <int N>
[[nodiscard]] discrete_transfer_function<double, N + 1, N + 1> bilinear(const std::array<double, N + 1>& num,
                                                                        const std::array<double, N + 1>& den, double dt,
                                                                        double prewarp = 0.0) {
    detail::require_sample_time("bilinear", "dt", dt);
    if (!(prewarp >= 0.0) || !std::isfinite(prewarp) || prewarp * dt >= std::numbers::pi)
        throw detail::parameter_error("bilinear", "prewarp", prewarp,
                                      "0 (none) or a frequency in (0, pi/dt) rad/s, below Nyquist");
    const double k = prewarp > 0.0 ? prewarp / std::tan(prewarp * dt / 2.0) : 2.0 / dt;
    // Multiply through by (z + 1)^N, in powers of z^-1: a term c s^(N-i)
    // becomes c K^(N-i) (1 - z^-1)^(N-i) (1 + z^-1)^i.
    const auto transform = [&](const std::array<double, N + 1>& c) {
        std::array<double, N + 1> out{};
        for (int i = 0; i <= N; ++i) {
            const int p = N - i;  // power of s
            std::array<double, N + 1> poly{};
            poly[0] = c[static_cast<std::size_t>(i)] * std::pow(k, p);
            int deg = 0;
            const auto times = [&](double sign) {  // poly *= (1 + sign z^-1)
                for (int j = deg + 1; j >= 1; --j) poly[static_cast<std::size_t>(j)] += sign * poly[static_cast<std::size_t>(j - 1)];
                ++deg;
            };
            for (int j = 0; j < p; ++j) times(-1.0);
            for (int j = 0; j < i; ++j) times(+1.0);
            for (int j = 0; j <= N; ++j) out[static_cast<std::size_t>(j)] += poly[static_cast<std::size_t>(j)];
        }
        return out;
    };
    discrete_transfer_function<double, N + 1, N + 1> f;
    f.b = transform(num);
    f.a = transform(den);
    if (!(f.a[0] != 0.0) || !std::isfinite(f.a[0]))
        throw std::invalid_argument("bilinear: the denominator vanishes at z = infinity (a pole at s = -K); "
                                    "change dt or the prewarp frequency");
    const double a0 = f.a[0];
    for (auto& v : f.b) v /= a0;
    for (auto& v : f.a) v /= a0;
    f.dt = dt;
    f.validate();
    return f;
}

namespace detail {
inline void require_frequency(const char* who, const char* name, double w, double dt) {
    if (!(w > 0.0) || !std::isfinite(w) || w * dt >= std::numbers::pi)
        throw parameter_error(who, name, w, "a frequency in (0, pi/dt) rad/s, below Nyquist");
}
inline void require_damping(const char* who, const char* name, double z) {
    if (!(z >= 0.0) || !std::isfinite(z)) throw parameter_error(who, name, z, "a finite damping ratio >= 0");
}
}  // namespace detail

// Notch on a resonance at w0 rad/s: (s^2 + 2 zeta_zero w0 s + w0^2) /
// (s^2 + 2 zeta_pole w0 s + w0^2), prewarped at w0 so that the depth
// zeta_zero / zeta_pole falls exactly on w0 once sampled.
[[nodiscard]] inline discrete_transfer_function<double, 3, 3> notch(double w0, double zeta_zero, double zeta_pole, double dt) {
    detail::require_frequency("notch", "w0", w0, dt);
    detail::require_damping("notch", "zeta_zero", zeta_zero);
    detail::require_damping("notch", "zeta_pole", zeta_pole);
    if (!(zeta_pole > 0.0)) throw detail::parameter_error("notch", "zeta_pole", zeta_pole, "a damping ratio > 0 (a stable filter)");
    return bilinear<2>({1.0, 2.0 * zeta_zero * w0, w0 * w0}, {1.0, 2.0 * zeta_pole * w0, w0 * w0}, dt, w0);
}

// Second-order low-pass w^2 / (s^2 + 2 zeta w s + w^2), prewarped at w.
[[nodiscard]] inline discrete_transfer_function<double, 3, 3> low_pass(double w, double zeta, double dt) {
    detail::require_frequency("low_pass", "w", w, dt);
    detail::require_damping("low_pass", "zeta", zeta);
    if (!(zeta > 0.0)) throw detail::parameter_error("low_pass", "zeta", zeta, "a damping ratio > 0 (a stable filter)");
    return bilinear<2>({0.0, 0.0, w * w}, {1.0, 2.0 * zeta * w, w * w}, dt, w);
}

// Lead (w_zero < w_pole) or lag (w_zero > w_pole): k (s / w_zero + 1) /
// (s / w_pole + 1), prewarped at sqrt(w_zero w_pole), where a lead's phase
// peaks.
[[nodiscard]] inline discrete_transfer_function<double, 2, 2> lead_lag(double k, double w_zero, double w_pole, double dt) {
    detail::require_finite("lead_lag", "k", k, "a finite gain");
    detail::require_frequency("lead_lag", "w_zero", w_zero, dt);
    detail::require_frequency("lead_lag", "w_pole", w_pole, dt);
    return bilinear<1>({k / w_zero, k}, {1.0 / w_pole, 1.0}, dt, std::sqrt(w_zero * w_pole));
}

// A controller followed by a filter on its command: the Controller that
// series(controller, filter) builds. It is Tunable when the controller is,
// over the controller's parameters (the filter is designed, not tuned).
template <Controller C, SampledFilter F>
struct series_controller {
    static_assert(C::outputs == 1, "series(controller, filter): the filter takes one command");
    using scalar_type = scalar_t<C>;
    static constexpr int inputs = C::inputs;
    static constexpr int outputs = 1;
    C controller;
    F filter;

    struct state_type {
        typename C::state_type controller;
        typename F::state_type filter;
    };
    [[nodiscard]] state_type initial_state() const { return {controller.initial_state(), filter.initial_state()}; }

    // The controller sees the drive's range as it is (its anti-windup acts on
    // its own command, before the filter).
    [[nodiscard]] vector<scalar_type, 1> step(state_type& s, const vector<scalar_type, inputs>& r,
                                              const vector<scalar_type, inputs>& y, scalar_type dt,
                                              const limits<scalar_type, 1>& range) const {
        const auto u = controller.step(s.controller, r, y, dt, range);
        return vector<scalar_type, 1>::Constant(filter.step(s.filter, u(0)));
    }

    void validate() const {
        detail::validate_if_able(controller);
        detail::validate_if_able(filter);
    }

    template <class T>
    [[nodiscard]] auto cast() const {
        using C2 = decltype(cast_scalar<T>(controller));
        using F2 = decltype(cast_scalar<T>(filter));
        return series_controller<std::remove_cvref_t<C2>, std::remove_cvref_t<F2>>{cast_scalar<T>(controller),
                                                                                  cast_scalar<T>(filter)};
    }

    // Tunable through the controller.
    static constexpr int parameter_count = [] {
        if constexpr (requires { C::parameter_count; })
            return static_cast<int>(C::parameter_count);
        else
            return 0;
    }();
    [[nodiscard]] auto parameters() const
        requires requires(const C& c) { c.parameters(); }
    {
        return controller.parameters();
    }
    template <class T>
    [[nodiscard]] auto with_parameters(const vector<T, parameter_count>& p) const
        requires requires(const C& c) { c.with_parameters(p); }
    {
        using C2 = std::remove_cvref_t<decltype(controller.with_parameters(p))>;
        using F2 = std::remove_cvref_t<decltype(cast_scalar<T>(filter))>;
        return series_controller<C2, F2>{controller.with_parameters(p), cast_scalar<T>(filter)};
    }
};

template <Controller C, SampledFilter F>
[[nodiscard]] series_controller<C, F> series(C controller, F filter) {
    series_controller<C, F> s{std::move(controller), std::move(filter)};
    s.validate();
    return s;
}

}  // namespace sloop
