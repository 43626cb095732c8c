#pragma once
// Bode and Nyquist tables of a linear loop's L = C * drive * P on n
// log-spaced frequencies, continuous or sampled at dt. Writing them as CSV
// is frequency/bode_csv.hpp, so that this header needs no file I/O.

#include <sloop/frequency/response.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace sloop {

struct bode_table {
    std::vector<double> w;          // rad/s, log-spaced from w_min to w_max
    std::vector<double> magnitude;  // dB, 20 log10 |L|
    std::vector<double> phase;      // degrees, unwrapped from the first point (which is in (-180, 180])
};

struct nyquist_table {
    std::vector<double> w;   // rad/s
    std::vector<double> re;  // Re L
    std::vector<double> im;  // Im L
};

namespace detail {

inline void check_band(std::string_view who, double w_min, double w_max, int n, double top) {
    if (!(w_min > 0.0) || !std::isfinite(w_min))
        throw parameter_error(who, "w_min", w_min, "a positive finite frequency (rad/s)");
    if (!(w_max >= w_min) || !(w_max <= top) || !std::isfinite(w_max))
        throw parameter_error(who, "w_max", w_max,
                              "a finite frequency >= w_min = " + format_number(w_min) +
                                  (std::isfinite(top) ? " and <= pi/dt = " + format_number(top) : std::string()) + " (rad/s)");
    if (n < 2) throw parameter_error(who, "n", n, "at least 2 frequencies");
}

inline std::vector<double> log_frequencies(double w_min, double w_max, int n) {
    std::vector<double> w(static_cast<std::size_t>(n));
    const double a = std::log(w_min), b = std::log(w_max);
    for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = std::exp(a + (b - a) * i / (n - 1));
    w.front() = w_min;  // the ends exactly as asked (w_max may be pi/dt)
    w.back() = w_max;
    return w;
}

template <int N>
bode_table bode_of(const frequency_response<N>& f, double w_min, double w_max, int n) {
    bode_table t;
    t.w = log_frequencies(w_min, w_max, n);
    t.magnitude.reserve(t.w.size());
    t.phase.reserve(t.w.size());
    const double deg = 180.0 / std::numbers::pi;
    complex_double prev{};
    double phase = 0.0;
    for (std::size_t i = 0; i < t.w.size(); ++i) {
        const complex_double l = f.loop_at(t.w[i]);
        t.magnitude.push_back(20.0 * std::log10(std::abs(l)));
        // Unwrapped by the step from the previous point: right as long as the
        // phase moves less than 180 degrees between neighbours.
        phase = i == 0 ? std::arg(l) : phase + std::arg(l / prev);
        t.phase.push_back(phase * deg);
        prev = l;
    }
    return t;
}

template <int N>
nyquist_table nyquist_of(const frequency_response<N>& f, double w_min, double w_max, int n) {
    nyquist_table t;
    t.w = log_frequencies(w_min, w_max, n);
    t.re.reserve(t.w.size());
    t.im.reserve(t.w.size());
    for (const double w : t.w) {
        const complex_double l = f.loop_at(w);
        t.re.push_back(l.real());
        t.im.push_back(l.imag());
    }
    return t;
}

// One table of the loop's response over a log band, continuous (sampled =
// false) or as sampled at dt, filled by fill(f, w_min, w_max, n).
template <class L, class Fill>
[[nodiscard]] auto frequency_table(const char* who, const L& loop, double w_min, double w_max, int n, bool sampled,
                                   double dt, Fill fill) {
    if (sampled) require_sample_time(who, "dt", dt);
    const frequency_response<L::plant_type::states> f(loop, sampled ? dt : 0.0, who);
    check_band(who, w_min, w_max, n, f.max_frequency());
    return fill(f, w_min, w_max, n);
}

inline constexpr auto fill_bode = [](const auto& f, double a, double b, int n) { return bode_of(f, a, b, n); };
inline constexpr auto fill_nyquist = [](const auto& f, double a, double b, int n) { return nyquist_of(f, a, b, n); };

}  // namespace detail

template <FrequencyLoop L>
[[nodiscard]] bode_table bode(const L& loop, double w_min, double w_max, int n) {
    return detail::frequency_table("bode", loop, w_min, w_max, n, false, 0.0, detail::fill_bode);
}

template <FrequencyLoop L>
[[nodiscard]] bode_table bode(const L& loop, double w_min, double w_max, int n, double dt) {
    return detail::frequency_table("bode", loop, w_min, w_max, n, true, dt, detail::fill_bode);
}

template <FrequencyLoop L>
[[nodiscard]] nyquist_table nyquist(const L& loop, double w_min, double w_max, int n) {
    return detail::frequency_table("nyquist", loop, w_min, w_max, n, false, 0.0, detail::fill_nyquist);
}

template <FrequencyLoop L>
[[nodiscard]] nyquist_table nyquist(const L& loop, double w_min, double w_max, int n, double dt) {
    return detail::frequency_table("nyquist", loop, w_min, w_max, n, true, dt, detail::fill_nyquist);
}

}  // namespace sloop
