#pragma once
// A line search satisfying the strong Wolfe conditions (Nocedal & Wright,
// Numerical Optimization, 2nd ed., algorithms 3.5 and 3.6): bracket, then
// zoom with safeguarded cubic interpolation. A non-finite value along the
// line (an unstable candidate) counts as "too far" and the step is cut.

#include <algorithm>
#include <cmath>

namespace sloop {

struct wolfe_line_search_options {
    double c1 = 1e-4;  // sufficient decrease
    double c2 = 0.9;   // curvature (0.9 is the usual choice for quasi-Newton)
    double max_step = 1e10;
    int max_evaluations = 40;
};
using wolfe_options [[deprecated("use wolfe_line_search_options")]] = wolfe_line_search_options;

struct line_point {
    double step = 0.0;
    double value = 0.0;
    double slope = 0.0;  // directional derivative at step
};

struct line_search_result {
    line_point best;       // the accepted point (or the lowest seen when not satisfied)
    bool satisfied = false;  // strong Wolfe conditions hold at best
    int evaluations = 0;
};

namespace detail {
// Minimizer of the cubic through (a, fa, da) and (b, fb, db), kept inside
// the middle 80 % of [a, b] so that the bracket always shrinks.
inline double safeguarded_cubic(const line_point& a, const line_point& b) {
    const double lo = std::min(a.step, b.step), hi = std::max(a.step, b.step);
    const double margin = 0.1 * (hi - lo);
    const double d1 = a.slope + b.slope - 3.0 * (a.value - b.value) / (a.step - b.step);
    const double disc = d1 * d1 - a.slope * b.slope;
    double t = 0.5 * (lo + hi);
    if (disc >= 0.0 && std::isfinite(disc)) {
        const double d2 = std::copysign(std::sqrt(disc), b.step - a.step);
        const double den = b.slope - a.slope + 2.0 * d2;
        if (den != 0.0) {
            const double c = b.step - (b.step - a.step) * (b.slope + d2 - d1) / den;
            if (std::isfinite(c)) t = c;
        }
    }
    return std::clamp(t, lo + margin, hi - margin);
}
}  // namespace detail

// phi(step) -> line_point {step, value, slope}; phi0 is the point at step 0
// with phi0.slope < 0; first is the first trial step.
template <class Phi>
line_search_result wolfe_line_search(const Phi& phi, const line_point& phi0, double first, const wolfe_line_search_options& o = {}) {
    line_search_result r;
    r.best = phi0;
    const auto sufficient = [&](const line_point& p) { return p.value <= phi0.value + o.c1 * p.step * phi0.slope; };
    const auto curvature = [&](const line_point& p) { return std::abs(p.slope) <= -o.c2 * phi0.slope; };
    const auto keep = [&](const line_point& p) {
        if (std::isfinite(p.value) && p.value < r.best.value) r.best = p;
    };

    const auto zoom = [&](line_point lo, line_point hi) {
        while (r.evaluations < o.max_evaluations) {
            double t;
            if (std::isfinite(hi.value) && std::isfinite(hi.slope))
                t = detail::safeguarded_cubic(lo, hi);
            else
                t = 0.5 * (lo.step + hi.step);  // nothing to interpolate against an infinite value
            if (std::abs(hi.step - lo.step) <= 1e-16 * std::max(1.0, std::abs(lo.step))) break;
            const line_point p = phi(t);
            ++r.evaluations;
            keep(p);
            if (!std::isfinite(p.value) || !sufficient(p) || p.value >= lo.value) {
                hi = p;
            } else {
                if (curvature(p)) {
                    r.best = p;
                    r.satisfied = true;
                    return;
                }
                if (p.slope * (hi.step - lo.step) >= 0.0) hi = lo;
                lo = p;
            }
        }
    };

    line_point prev = phi0;
    double t = std::min(first, o.max_step);
    while (r.evaluations < o.max_evaluations) {
        const line_point p = phi(t);
        ++r.evaluations;
        keep(p);
        if (!std::isfinite(p.value) || !std::isfinite(p.slope) || !sufficient(p) ||
            (prev.step > 0.0 && p.value >= prev.value)) {
            zoom(prev, p);
            return r;
        }
        if (curvature(p)) {
            r.best = p;
            r.satisfied = true;
            return r;
        }
        if (p.slope >= 0.0) {
            zoom(p, prev);
            return r;
        }
        prev = p;
        if (t >= o.max_step) break;
        t = std::min(4.0 * t, o.max_step);
    }
    return r;
}

}  // namespace sloop
