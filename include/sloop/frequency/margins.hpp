#pragma once
// Stability margins (gain, phase, delay, every crossover), sensitivity peaks
// Ms and Mt, and the closed-loop bandwidth of a linear loop, continuous or
// sampled at dt: an adaptive log grid that cannot step over a crossover,
// then Brent's root finder (crossovers) or golden section (peaks) refined to
// full precision on the bracket the grid found (core/scalar_search.hpp).

#include <sloop/core/scalar_search.hpp>
#include <sloop/frequency/response.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

namespace sloop {

// One crossover and the margin measured there.
struct crossover_point {
    double frequency = 0.0;  // rad/s
    double margin = 0.0;     // ratio (gain), degrees (phase) or seconds (delay)
};

// MATLAB's margin convention for "the" margin when there are several: the
// gain margin nearest to 0 dB and the phase margin nearest to 0 degrees; the
// delay margin is the smallest over the gain crossovers. A margin with no
// crossover to measure it at is +inf with its frequency +inf and its flag
// false (never a NaN).
struct stability_margins {
    double gain_margin = std::numeric_limits<double>::infinity();      // ratio, 1/|L(j w_pc)|
    double phase_crossover = std::numeric_limits<double>::infinity();  // rad/s, where the gain margin is measured
    bool has_gain_margin = false;
    double phase_margin = std::numeric_limits<double>::infinity();    // degrees, 180 + arg L(j w_gc) in (-180, 180]
    double gain_crossover = std::numeric_limits<double>::infinity();  // rad/s, where the phase margin is measured
    bool has_phase_margin = false;
    double delay_margin = std::numeric_limits<double>::infinity();     // seconds
    double delay_crossover = std::numeric_limits<double>::infinity();  // rad/s, the gain crossover that sets it
    bool has_delay_margin = false;
    std::vector<crossover_point> gain_margins;   // at every phase crossover, by increasing frequency
    std::vector<crossover_point> phase_margins;  // at every gain crossover, by increasing frequency
    std::vector<crossover_point> delay_margins;  // at every gain crossover, by increasing frequency
};

struct sensitivity_peak_values {
    double ms = 1.0;            // max |S(j w)|, S = 1/(1 + L)
    double ms_frequency = 0.0;  // rad/s
    double mt = 0.0;            // max |T(j w)|, T = L/(1 + L)
    double mt_frequency = 0.0;  // rad/s
};

namespace detail {

struct frequency_sample {
    double lw;  // ln w
    complex_double l;
};

// Between two neighbouring samples the loop must change little: phase by
// less than 0.05 rad (3 degrees), |L| and |1 + L| by less than 5 %. A
// crossing of 0 dB or -180 degrees is then bracketed by one sign change
// (two crossings inside one interval would need the phase or gain to turn
// back by more than that), and a peak of |S| or |T| is inside the three
// samples around the grid maximum. Lightly damped poles make the phase drop
// by pi over a width of about 2 zeta w_n: the bisection goes as deep as it
// takes (up to 2^-40 of the base step), which the base density of 64 points
// per decade alone could not resolve.
// e^lw, kept inside the band; the grid's last point log(pi/dt) maps back to
// pi/dt exactly (exp(log(x)) may round an ulp either side of x).
template <int N>
double frequency_of(const frequency_response<N>& f, double lw) {
    if (f.sampled() && lw >= std::log(f.max_frequency())) return f.max_frequency();
    return std::min(std::exp(lw), f.max_frequency());
}

inline bool needs_refinement(const complex_double& a, const complex_double& b) {
    // A loop that is zero (all gains 0) or not finite at a sample has nothing
    // to resolve there: refining it would only split down to the depth limit.
    const double ma = std::abs(a), mb = std::abs(b);
    if (!(ma > 0.0 && mb > 0.0 && std::isfinite(ma) && std::isfinite(mb))) return false;
    const double dphase = std::abs(std::arg(b / a));
    const double dmag = std::abs(std::log(std::abs(b) / std::abs(a)));
    const double dsens = std::abs(std::log(std::abs(1.0 + b) / std::abs(1.0 + a)));
    return !(dphase < 0.05 && dmag < 0.05 && dsens < 0.05);
}

template <int N>
void refine_interval(const frequency_response<N>& f, const frequency_sample& a, const frequency_sample& b, int depth,
                     std::vector<frequency_sample>& out) {
    if (depth > 0 && needs_refinement(a.l, b.l)) {
        const double lm = 0.5 * (a.lw + b.lw);
        const frequency_sample m{lm, f.loop_at(frequency_of(f, lm))};
        refine_interval(f, a, m, depth - 1, out);
        refine_interval(f, m, b, depth - 1, out);
        return;
    }
    out.push_back(b);
}

// d ln|L| / d ln w and the phase change over one decade at the end of the band:
// the loop is asymptotic there when both stay put over two decades.
inline bool asymptotic(const complex_double& l0, const complex_double& l1, const complex_double& l2) {
    const double s1 = std::log(std::abs(l1) / std::abs(l0));
    const double s2 = std::log(std::abs(l2) / std::abs(l1));
    return std::abs(std::arg(l1 / l0)) < 1e-4 && std::abs(std::arg(l2 / l1)) < 1e-4 && std::abs(s1 - s2) < 1e-4;
}

// A frequency scale of every feature of the loop: the controller's corners
// and a bound on the plant's poles; the band then widens by decades until
// the loop is a pure power of w at both ends (plant zeros and slow poles
// below this scale are found that way).
template <int N>
double feature_scale(const frequency_response<N>& f) {
    const pid<double>& c = f.controller();
    double s = 0.0;
    if (c.filter_time > 0.0) s = std::max(s, 1.0 / c.filter_time);
    if (c.kp != 0.0 && c.ki != 0.0) s = std::max(s, std::abs(c.ki / c.kp));
    if (c.kd != 0.0 && c.kp != 0.0) s = std::max(s, std::abs(c.kp / c.kd));
    if (c.kd != 0.0 && c.ki != 0.0) s = std::max(s, std::sqrt(std::abs(c.ki / c.kd)));
    return s;
}

// The adaptive grid over the band of the loop: (0, inf) continuous,
// (0, pi/dt] sampled.
template <int N>
std::vector<frequency_sample> loop_grid(const frequency_response<N>& f, double plant_scale) {
    const double ln10 = std::log(10.0);
    double scale = std::max(feature_scale(f), plant_scale);
    if (!(scale > 0.0) || !std::isfinite(scale)) scale = 1.0;
    const double top = f.max_frequency();
    double lo = std::log(scale) - 3.0 * ln10;
    double hi = f.sampled() ? std::log(top) : std::log(scale) + 3.0 * ln10;
    if (lo > hi - 3.0 * ln10) lo = hi - 6.0 * ln10;
    const auto at = [&](double lw) { return f.loop_at(frequency_of(f, lw)); };
    // Widen until asymptotic (at most 40 more decades each way), then far
    // enough for a gain crossover of the asymptote to fall inside.
    for (int k = 0; k < 40 && !asymptotic(at(lo), at(lo - ln10), at(lo - 2.0 * ln10)); ++k) lo -= ln10;
    {
        const complex_double l0 = at(lo), l1 = at(lo - ln10);
        const double slope = std::log(std::abs(l1) / std::abs(l0)) / -ln10;  // d ln|L| / d ln w
        if (slope != 0.0) {
            const double lx = lo - std::log(std::abs(l0)) / slope;
            if (lx < lo) lo = std::max(lx - 2.0 * ln10, lo - 300.0 * ln10);
        }
        lo -= 2.0 * ln10;
    }
    if (!f.sampled()) {
        for (int k = 0; k < 40 && !asymptotic(at(hi), at(hi + ln10), at(hi + 2.0 * ln10)); ++k) hi += ln10;
        const complex_double l0 = at(hi), l1 = at(hi + ln10);
        const double slope = std::log(std::abs(l1) / std::abs(l0)) / ln10;
        if (slope != 0.0) {
            const double lx = hi - std::log(std::abs(l0)) / slope;
            if (lx > hi) hi = std::min(lx + 2.0 * ln10, hi + 300.0 * ln10);
        }
        hi += 2.0 * ln10;
    }
    // Inside what exp() and the solve can represent.
    lo = std::max(lo, std::log(1e-300));
    hi = std::min(hi, std::log(1e300));
    const int per_decade = 64;
    const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / ln10 * per_decade)) + 1);
    std::vector<frequency_sample> grid;
    grid.reserve(static_cast<std::size_t>(n) * 2);
    frequency_sample prev{lo, at(lo)};
    grid.push_back(prev);
    for (int i = 1; i < n; ++i) {
        // The last point is the top of the band exactly (pi/dt when sampled).
        const double lw = i + 1 == n ? hi : lo + (hi - lo) * i / (n - 1);
        const frequency_sample s{lw, i + 1 == n && f.sampled() ? f.loop_at(top) : at(lw)};
        refine_interval(f, prev, s, 40, grid);
        prev = s;
    }
    return grid;
}

// The spectral-radius-free bound on the plant's poles: the largest row sum
// of A (any induced norm bounds every eigenvalue), or of the ZOH A - I over dt.
template <FrequencyLoop L>
double plant_scale(const L& loop) {
    return loop.plant.A.cwiseAbs().rowwise().sum().maxCoeff();
}

template <int N>
stability_margins margins_of(const frequency_response<N>& f, double scale) {
    const auto grid = loop_grid(f, scale);
    const auto at = [&](double lw) { return f.loop_at(frequency_of(f, lw)); };
    stability_margins m;
    const double deg = 180.0 / std::numbers::pi;
    for (std::size_t i = 0; i + 1 < grid.size(); ++i) {
        const frequency_sample& a = grid[i];
        const frequency_sample& b = grid[i + 1];
        // Gain crossover: ln|L| changes sign (a zero exactly on a sample counts once).
        const double ga = std::log(std::abs(a.l)), gb = std::log(std::abs(b.l));
        if ((ga < 0.0 && gb >= 0.0) || (ga > 0.0 && gb <= 0.0) || (i == 0 && ga == 0.0)) {
            const double lw = brent_root([&](double x) { return std::log(std::abs(at(x))); }, a.lw, b.lw, ga, gb);
            const double w = frequency_of(f, lw);
            double pm = 180.0 + std::arg(at(lw)) * deg;  // in (0, 360]
            if (pm > 180.0) pm -= 360.0;
            m.phase_margins.push_back({w, pm});
            // A delay only adds lag: it takes pm mod 360 degrees of it to reach -180.
            const double lag = pm < 0.0 ? pm + 360.0 : pm;
            m.delay_margins.push_back({w, lag / deg / w});
        }
        // Phase crossover: Im L changes sign with Re L < 0 (the grid keeps the
        // phase step small, so Re L < 0 at both ends near -180 degrees).
        if (a.l.real() < 0.0 && b.l.real() < 0.0) {
            const double ha = a.l.imag() / std::abs(a.l);
            // At pi/dt, z = -1 and L is real: a phase of -180 there is a
            // crossover (MATLAB reports it too), not a rounding-dependent sign.
            const bool nyquist_end = f.sampled() && i + 2 == grid.size();
            const double hb = nyquist_end ? 0.0 : b.l.imag() / std::abs(b.l);
            if ((ha < 0.0 && hb >= 0.0) || (ha > 0.0 && hb <= 0.0) || (i == 0 && ha == 0.0)) {
                const double lw = brent_root(
                    [&](double x) {
                        const complex_double l = at(x);
                        return l.imag() / std::abs(l);
                    },
                    a.lw, b.lw, ha, hb);
                m.gain_margins.push_back({frequency_of(f, lw), 1.0 / std::abs(at(lw))});
            }
        }
    }
    for (const auto& g : m.gain_margins)
        if (!m.has_gain_margin || std::abs(std::log(g.margin)) < std::abs(std::log(m.gain_margin))) {
            m.gain_margin = g.margin;
            m.phase_crossover = g.frequency;
            m.has_gain_margin = true;
        }
    for (const auto& p : m.phase_margins)
        if (!m.has_phase_margin || std::abs(p.margin) < std::abs(m.phase_margin)) {
            m.phase_margin = p.margin;
            m.gain_crossover = p.frequency;
            m.has_phase_margin = true;
        }
    for (const auto& d : m.delay_margins)
        if (!m.has_delay_margin || d.margin < m.delay_margin) {
            m.delay_margin = d.margin;
            m.delay_crossover = d.frequency;
            m.has_delay_margin = true;
        }
    return m;
}

template <int N>
sensitivity_peak_values peaks_of(const frequency_response<N>& f, double scale) {
    const auto grid = loop_grid(f, scale);
    const auto s_mag = [&](double lw) { return 1.0 / std::abs(1.0 + f.loop_at(frequency_of(f, lw))); };
    const auto t_mag = [&](double lw) {
        const complex_double l = f.loop_at(frequency_of(f, lw));
        return std::abs(l / (1.0 + l));
    };
    const auto peak = [&](auto&& mag, double& value, double& frequency) {
        std::size_t k = 0;
        double best = -1.0;
        for (std::size_t i = 0; i < grid.size(); ++i) {
            const double v = mag(grid[i].lw);
            if (v > best) {
                best = v;
                k = i;
            }
        }
        double lw = grid[k].lw;
        if (k > 0 && k + 1 < grid.size()) {
            const double x = golden_max(mag, grid[k - 1].lw, grid[k + 1].lw);
            if (mag(x) > best) lw = x;
        }
        value = mag(lw);
        frequency = frequency_of(f, lw);
    };
    sensitivity_peak_values p;
    peak(s_mag, p.ms, p.ms_frequency);
    peak(t_mag, p.mt, p.mt_frequency);
    return p;
}

template <int N>
double bandwidth_of(const frequency_response<N>& f, double scale) {
    const auto grid = loop_grid(f, scale);
    const double dc = f.dc_complementary_gain();
    if (!(dc > 0.0)) return std::numeric_limits<double>::infinity();
    const double level = dc * std::pow(10.0, -3.0 / 20.0);  // -3 dB, as MATLAB's bandwidth
    const auto g = [&](double lw) {
        const complex_double l = f.loop_at(frequency_of(f, lw));
        return std::abs(l / (1.0 + l)) - level;
    };
    double prev = g(grid.front().lw);
    for (std::size_t i = 1; i < grid.size(); ++i) {
        const double cur = g(grid[i].lw);
        if (prev >= 0.0 && cur < 0.0) return frequency_of(f, brent_root(g, grid[i - 1].lw, grid[i].lw, prev, cur));
        prev = cur;
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace detail

// ---- continuous -------------------------------------------------------------

template <FrequencyLoop L>
[[nodiscard]] stability_margins margins(const L& loop) {
    const frequency_response<L::plant_type::states> f(loop, 0.0, "margins");
    return detail::margins_of(f, detail::plant_scale(loop));
}

template <FrequencyLoop L>
[[nodiscard]] sensitivity_peak_values sensitivity_peaks(const L& loop) {
    const frequency_response<L::plant_type::states> f(loop, 0.0, "sensitivity_peaks");
    return detail::peaks_of(f, detail::plant_scale(loop));
}

// The first frequency where |T| falls 3 dB below its DC value; +inf when it never does.
template <FrequencyLoop L>
[[nodiscard]] double bandwidth(const L& loop) {
    const frequency_response<L::plant_type::states> f(loop, 0.0, "bandwidth");
    return detail::bandwidth_of(f, detail::plant_scale(loop));
}

// ---- sampled at dt: the band is (0, pi/dt] ---------------------------------

template <FrequencyLoop L>
[[nodiscard]] stability_margins margins(const L& loop, double dt) {
    detail::require_sample_time("margins", "dt", dt);
    const frequency_response<L::plant_type::states> f(loop, dt, "margins");
    return detail::margins_of(f, detail::plant_scale(loop));
}

template <FrequencyLoop L>
[[nodiscard]] sensitivity_peak_values sensitivity_peaks(const L& loop, double dt) {
    detail::require_sample_time("sensitivity_peaks", "dt", dt);
    const frequency_response<L::plant_type::states> f(loop, dt, "sensitivity_peaks");
    return detail::peaks_of(f, detail::plant_scale(loop));
}

template <FrequencyLoop L>
[[nodiscard]] double bandwidth(const L& loop, double dt) {
    detail::require_sample_time("bandwidth", "dt", dt);
    const frequency_response<L::plant_type::states> f(loop, dt, "bandwidth");
    return detail::bandwidth_of(f, detail::plant_scale(loop));
}

}  // namespace sloop
