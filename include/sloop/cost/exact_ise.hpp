#pragma once
// exact_ise: the integral of the squared error of a continuous-time linear
// loop for a piecewise-constant reference (step, pwm, duty-sequence pwm),
// exact up to rounding, over a finite horizon or (for a reference that
// settles) over an infinite one. The paper's eq. 8 without a time grid.

#include <sloop/cost/modal_ise.hpp>
#include <sloop/cost/van_loan.hpp>
#include <sloop/reference/references.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sloop {

struct exact_ise_options {
    // Beyond this eigenvector condition number the modal sum is abandoned
    // for the Van Loan fallback (block exponentials; the infinite tail by doubling).
    double max_modal_condition = 1e10;
    long long max_segments = 10'000'000;
};

namespace detail {

// The one walk over the reference that both exact methods share. The
// reference's segments come by index (segments_of: each edge computed once
// from the period index, never by re-reading value(t) at an edge), so a
// piece is never integrated at the level of its neighbour.
// method.piece(dr, r, h): the reference jumps by dr to r and holds for h
// seconds (+inf for the tail of an infinite horizon); false means +inf.
template <class R, class Method>
double walk_reference(const R& ref, double horizon, long long max_segments, Method& method) {
    auto segments = segments_of(ref);
    double r_prev = 0.0;  // a loop starts at rest: the reference is 0 before t = 0
    for (long long k = 0;; ++k) {
        if (k >= max_segments)
            throw std::domain_error("exact_ise: the reference changes more than max_segments = " +
                                    std::to_string(max_segments) + " times within the horizon");
        const auto seg = segments.next();
        const double start = static_cast<double>(seg.start), end = static_cast<double>(seg.end);
        const double r = static_cast<double>(seg.value);
        if (!std::isfinite(r))
            throw std::invalid_argument("exact_ise: the reference is " + format_number(r) + " on [" +
                                        format_number(start) + ", " + format_number(end) +
                                        "), expected a finite value");
        if (!(end > start))
            throw std::domain_error("exact_ise: a reference segment [" + format_number(start) + ", " +
                                    format_number(end) + ") is empty, expected the segments to advance");
        const double stop = std::min(end, horizon);
        if (!method.piece(r - r_prev, r, stop - start)) return std::numeric_limits<double>::infinity();
        r_prev = r;
        if (stop >= horizon) return method.total();
    }
}

template <int N, class R>
double exact_ise_model(const linear_loop_model<N>& m, const R& ref, double horizon, const exact_ise_options& opt) {
    check_exact_ise_size<N>();
    validate_if_able(ref);
    if (!(horizon >= 0.0))
        throw parameter_error("exact_ise", "horizon", horizon, "a time >= 0 (s; +inf for the infinite horizon)");
    if (horizon == 0.0) return 0.0;
    if (const auto ml = make_modal(m, opt.max_modal_condition)) {
        modal_method<> method(*ml);
        return walk_reference(ref, horizon, opt.max_segments, method);
    }
    van_loan_method<> method(m);
    return walk_reference(ref, horizon, opt.max_segments, method);
}

// The closed-loop coordinates of the exact ISE: the derivative filter's
// state is its output (loop/linear_loop.hpp, linear_structure).
inline constexpr linear_structure exact_ise_structure{.filter_output_state = true};

}  // namespace detail

// Infinite horizon: the reference must settle (a step); +inf when the loop is
// unstable or keeps a steady-state error.
template <class L>
    requires PiecewiseConstantReference<typename L::reference_type>
[[nodiscard]] double exact_ise(const L& loop, exact_ise_options opt = {}) {
    return detail::exact_ise_model(linear_closed_loop(loop, detail::exact_ise_structure), loop.reference,
                                   std::numeric_limits<double>::infinity(), opt);
}

// Over [0, horizon) seconds.
template <class L>
    requires PiecewiseConstantReference<typename L::reference_type>
[[nodiscard]] double exact_ise(const L& loop, double horizon, exact_ise_options opt = {}) {
    return detail::exact_ise_model(linear_closed_loop(loop, detail::exact_ise_structure), loop.reference, horizon, opt);
}

}  // namespace sloop
