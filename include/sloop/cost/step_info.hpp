#pragma once
// Step-response metrics as MATLAB's stepinfo defines them (rise time 10-90 %,
// settling time to 2 %, overshoot and undershoot in %, peak and its time),
// of samples (t, y) with a final value, or of a trace from simulate(loop, h)
// of a loop driven by a step. Crossing times are interpolated linearly
// between samples.

#include <sloop/loop/simulate.hpp>
#include <sloop/blocks/static_blocks.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloop {

// The initial value is 0 (a loop starts at rest); `final_value` is yfinal.
// A level the response never reaches within the samples gives +inf (rise
// time, settling time), never a NaN.
struct step_response_info {
    double rise_time = std::numeric_limits<double>::infinity();      // s, from 10 % to 90 % of final_value
    double settling_time = std::numeric_limits<double>::infinity();  // s, from t = 0 until |y - yfinal| stays <= 2 % |yfinal|
    double settling_min = 0.0;  // min y once the response has risen (from the 90 % crossing on)
    double settling_max = 0.0;  // max y once the response has risen
    double overshoot = 0.0;     // %, 100 max(0, max (y - yfinal) / yfinal)
    double undershoot = 0.0;    // %, 100 max(0, max -y / yfinal): the response going the wrong way first
    double peak = 0.0;          // max |y|
    double peak_time = 0.0;     // s, first sample where |y| = peak
    double steady_state_error = 0.0;  // target - y at the last sample (see step_info below)
    double final_value = 0.0;
};

struct step_info_options {
    double settling_threshold = 0.02;  // fraction of |yfinal|
    double rise_low = 0.1;             // fractions of yfinal
    double rise_high = 0.9;
};

namespace detail {

inline void check_step_options(const step_info_options& o) {
    if (!(o.settling_threshold > 0.0 && o.settling_threshold < 1.0))
        throw parameter_error("step_info", "settling_threshold", o.settling_threshold, "a fraction in (0, 1)");
    if (!(o.rise_low >= 0.0 && o.rise_low < o.rise_high))
        throw parameter_error("step_info", "rise_low", o.rise_low,
                              "a fraction in [0, rise_high = " + format_number(o.rise_high) + ")");
    if (!(o.rise_high <= 1.0))
        throw parameter_error("step_info", "rise_high", o.rise_high, "a fraction in (rise_low, 1]");
}

// The time where s crosses level between samples i - 1 and i (s(i-1) on one
// side, s(i) on the other or on it).
inline double crossing_time(std::span<const double> t, std::span<const double> s, std::size_t i, double level) {
    if (i == 0) return t[0];
    const double a = s[i - 1], b = s[i];
    if (b == a) return t[i];
    return t[i - 1] + (t[i] - t[i - 1]) * (level - a) / (b - a);
}

}  // namespace detail

// Metrics of the samples y(t) of a step response that settles to
// final_value; steady_state_error is final_value - y.back() (how far the last
// sample still is from it).
[[nodiscard]] inline step_response_info step_info(std::span<const double> t, std::span<const double> y,
                                                  double final_value, const step_info_options& opt = {}) {
    detail::check_step_options(opt);
    if (t.size() != y.size())
        throw detail::parameter_error("step_info", "y.size()", static_cast<double>(y.size()),
                                      "as many samples as t (" + std::to_string(t.size()) + ")");
    if (t.size() < 2) throw detail::parameter_error("step_info", "t.size()", static_cast<double>(t.size()), "at least 2 samples");
    if (!std::isfinite(final_value) || final_value == 0.0)
        throw detail::parameter_error("step_info", "final_value", final_value,
                                      "a finite value other than the initial value 0");
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
            throw detail::parameter_error("step_info", "t[" + std::to_string(i) + "]", t[i],
                                          "finite times increasing strictly");
        if (!std::isfinite(y[i]))
            throw detail::parameter_error("step_info", "y[" + std::to_string(i) + "]", y[i], "a finite sample");
    }
    const std::size_t n = y.size();
    const double a = final_value;
    step_response_info r;
    r.final_value = a;
    r.steady_state_error = a - y[n - 1];
    // Normalized response: 0 at rest, 1 at the final value, whatever the sign of a.
    std::vector<double> s(n);
    for (std::size_t i = 0; i < n; ++i) s[i] = y[i] / a;

    double over = 0.0, under = 0.0;
    r.peak = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
        over = std::max(over, s[i] - 1.0);
        under = std::max(under, -s[i]);
        if (std::abs(y[i]) > r.peak) {
            r.peak = std::abs(y[i]);
            r.peak_time = t[i];
        }
    }
    r.overshoot = 100.0 * over;
    r.undershoot = 100.0 * under;

    std::size_t i_low = n;
    for (std::size_t i = 0; i < n; ++i)
        if (s[i] >= opt.rise_low) {
            i_low = i;
            break;
        }
    std::size_t i_high = n;
    for (std::size_t i = i_low; i < n; ++i)
        if (s[i] >= opt.rise_high) {
            i_high = i;
            break;
        }
    if (i_high < n) {
        r.rise_time = detail::crossing_time(t, s, i_high, opt.rise_high) - detail::crossing_time(t, s, i_low, opt.rise_low);
        r.settling_min = y[i_high];
        r.settling_max = y[i_high];
        for (std::size_t i = i_high; i < n; ++i) {
            r.settling_min = std::min(r.settling_min, y[i]);
            r.settling_max = std::max(r.settling_max, y[i]);
        }
    }

    // The last sample outside the band, then where the deviation enters it.
    const double band = opt.settling_threshold;
    std::size_t last_out = n;
    for (std::size_t i = n; i-- > 0;)
        if (std::abs(s[i] - 1.0) > band) {
            last_out = i;
            break;
        }
    if (last_out == n) {
        r.settling_time = t[0];
    } else if (last_out + 1 < n) {
        const double e0 = s[last_out] - 1.0, e1 = s[last_out + 1] - 1.0;
        const double edge = e0 > 0.0 ? band : -band;
        r.settling_time = t[last_out] + (t[last_out + 1] - t[last_out]) * (e0 - edge) / (e0 - e1);
    }
    return r;
}

// Metrics of the output of a loop driven by a step reference (a reference
// constant over the whole trace, non-zero). final_value is the last output
// sample, as stepinfo(y, t) takes it; steady_state_error is r - y at the last
// sample, the error left against the step.
template <class K, int Nc, int Nu>
[[nodiscard]] step_response_info step_info(const trace<K, 1, Nc, Nu>& tr, const step_info_options& opt = {}) {
    if (tr.diverged)
        throw std::invalid_argument("step_info: trace diverged (the loop is unstable), expected a finite step response");
    const std::size_t n = tr.size();
    if (n < 2) throw detail::parameter_error("step_info", "trace.size()", static_cast<double>(n), "at least 2 samples");
    std::vector<double> t(n), y(n);
    const double r0 = value_of(tr.reference[0](0));
    for (std::size_t i = 0; i < n; ++i) {
        t[i] = value_of(tr.time[i]);
        y[i] = value_of(tr.output[i](0));
        if (value_of(tr.reference[i](0)) != r0)
            throw detail::parameter_error("step_info", "trace.reference at t = " + detail::format_number(t[i]),
                                          value_of(tr.reference[i](0)),
                                          "the step value " + detail::format_number(r0) + " (a constant reference)");
    }
    step_response_info r = step_info(t, y, y[n - 1], opt);
    r.steady_state_error = r0 - y[n - 1];
    return r;
}

}  // namespace sloop
