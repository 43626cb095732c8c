#pragma once
// exact_ise: the integral of the squared error of a continuous-time linear
// loop for a piecewise-constant reference (step, pwm, duty-sequence pwm),
// exact up to rounding, over a finite horizon or (for a reference that
// settles) over an infinite one. The paper's eq. 8 without a time grid.

#include <sloop/cost/modal_ise.hpp>
#include <sloop/cost/van_loan.hpp>
#include <sloop/reference/references.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloop {

struct exact_ise_options {
    // Beyond this eigenvector condition number the modal sum is abandoned
    // for the Schur-free fallback (Van Loan blocks and a Kronecker Lyapunov solve).
    double max_modal_condition = 1e10;
    long long max_segments = 10'000'000;
};

namespace detail {

template <int N, class R>
double exact_ise_modal(const linear_loop_model<N>& m, const modal_loop<N>& ml, const R& ref, double horizon,
                       long long max_segments) {
    typename modal_loop<N>::cvec alpha = modal_loop<N>::cvec::Zero(ml.n);
    double t = 0.0, r_prev = 0.0;
    real_w sum = 0.0L;
    const bool infinite = std::isinf(horizon);
    for (long long k = 0;; ++k) {
        if (k >= max_segments)
            throw std::domain_error("exact_ise: the reference changes more than max_segments times");
        const double r = static_cast<double>(ref.value(t));
        if (!std::isfinite(r)) throw std::invalid_argument("exact_ise: the reference is not finite");
        alpha += ml.q * static_cast<real_w>(r - r_prev);
        r_prev = r;
        double next = static_cast<double>(ref.next_change(t));
        if (!(next > t)) throw std::domain_error("exact_ise: reference next_change(t) does not advance");
        if (next >= horizon) next = horizon;
        const double h = next - t;
        const real_w es = ml.e_ss * static_cast<real_w>(r);
        if (std::isinf(h)) {
            for (int i = 0; i < ml.n; ++i)
                if (!(ml.lambda(i).real() < 0.0L)) return std::numeric_limits<double>::infinity();
            if (es != 0.0L) return std::numeric_limits<double>::infinity();
        }
        sum += modal_segment(ml, alpha, es, static_cast<real_w>(h));
        if (!std::isfinite(sum)) return std::numeric_limits<double>::infinity();
        if (next >= horizon) break;
        for (int i = 0; i < ml.n; ++i) alpha(i) *= std::exp(ml.lambda(i) * static_cast<real_w>(h));
        t = next;
    }
    (void)infinite;
    (void)m;
    return sum < 0.0L ? 0.0 : static_cast<double>(sum);
}

template <int N, class R>
double exact_ise_model(const linear_loop_model<N>& m, const R& ref, double horizon, const exact_ise_options& opt) {
    if (!(horizon >= 0.0)) throw std::invalid_argument("exact_ise: the horizon must be non-negative");
    if (horizon == 0.0) return 0.0;
    if (const auto ml = make_modal(m, opt.max_modal_condition))
        return exact_ise_modal(m, *ml, ref, horizon, opt.max_segments);
    return exact_ise_van_loan(m, ref, horizon, opt.max_segments);
}

}  // namespace detail

// Infinite horizon: the reference must settle (a step); +inf when the loop is
// unstable or keeps a steady-state error.
template <class L>
    requires PiecewiseConstantReference<typename L::reference_type>
[[nodiscard]] double exact_ise(const L& loop, exact_ise_options opt = {}) {
    return detail::exact_ise_model(linear_closed_loop(loop), loop.reference,
                                   std::numeric_limits<double>::infinity(), opt);
}

// Over [0, horizon) seconds.
template <class L>
    requires PiecewiseConstantReference<typename L::reference_type>
[[nodiscard]] double exact_ise(const L& loop, double horizon, exact_ise_options opt = {}) {
    return detail::exact_ise_model(linear_closed_loop(loop), loop.reference, horizon, opt);
}

}  // namespace sloop
