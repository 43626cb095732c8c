#pragma once
// Integral costs of the sampled loop: ISE (the paper's eq. 8,
// J = integral (X - X*)^2 dt), IAE and ITAE, each the rectangle sum over the
// controller samples. A loop that diverges costs +inf, never NaN.

#include <sloop/loop/run.hpp>

#include <cmath>
#include <limits>

namespace sloop {

namespace detail {
template <ClosedLoop L, class Weight>
typename L::scalar_type integral_cost(const L& loop, const horizon<double>& h, Weight w, run_options opt) {
    using K = typename L::scalar_type;
    K sum = K(0);
    const bool finite = run(
        loop, h, [&](const sample_t<L>& s) { sum += w(s); }, opt);
    const K inf = K(std::numeric_limits<double>::infinity());
    if (!finite) return inf;
    // Lane by lane on lanes<T, N>: a lane that diverged has a sum of inf or NaN.
    return select(finite_mask(sum), K(sum * K(h.dt)), inf);
}
}  // namespace detail

template <ClosedLoop L>
[[nodiscard]] typename L::scalar_type ise(const L& loop, const horizon<double>& h, run_options opt = {}) {
    return detail::integral_cost(
        loop, h, [](const sample_t<L>& s) { return s.e.squaredNorm(); }, opt);
}

template <ClosedLoop L>
[[nodiscard]] typename L::scalar_type iae(const L& loop, const horizon<double>& h, run_options opt = {}) {
    return detail::integral_cost(
        loop, h, [](const sample_t<L>& s) { return s.e.cwiseAbs().sum(); }, opt);
}

template <ClosedLoop L>
[[nodiscard]] typename L::scalar_type itae(const L& loop, const horizon<double>& h, run_options opt = {}) {
    return detail::integral_cost(
        loop, h, [](const sample_t<L>& s) { return s.t * s.e.cwiseAbs().sum(); }, opt);
}

}  // namespace sloop
