#pragma once
// box<N>: lower and upper bounds on each coordinate (either may be infinite),
// with the two ways policies honour them: projection onto the box (simplex
// methods) and a smooth bijection from an unbounded space (gradient methods,
// as MINUIT does: sin for two-sided bounds, sqrt for one-sided ones).

#include <sloop/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sloop {

template <int N>
struct box {
    static_assert(N > 0, "box<N>: the dimension N must be positive");
    vector<double, N> lower = vector<double, N>::Constant(-std::numeric_limits<double>::infinity());
    vector<double, N> upper = vector<double, N>::Constant(std::numeric_limits<double>::infinity());

    [[nodiscard]] static box unbounded() { return {}; }

    void validate() const {
        for (int i = 0; i < N; ++i) {
            if (std::isnan(lower(i)) || std::isnan(upper(i)))
                throw std::invalid_argument("box: a bound is NaN");
            if (!(lower(i) <= upper(i)))
                throw std::invalid_argument("box: a lower bound exceeds its upper bound");
            if (lower(i) == std::numeric_limits<double>::infinity() ||
                upper(i) == -std::numeric_limits<double>::infinity())
                throw std::invalid_argument("box: a lower bound of +inf or an upper bound of -inf leaves no room");
        }
    }

    [[nodiscard]] bool is_unbounded() const {
        for (int i = 0; i < N; ++i)
            if (std::isfinite(lower(i)) || std::isfinite(upper(i))) return false;
        return true;
    }
    [[nodiscard]] bool contains(const vector<double, N>& x) const {
        return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
    }
    [[nodiscard]] vector<double, N> project(const vector<double, N>& x) const { return x.cwiseMax(lower).cwiseMin(upper); }

    // External (bounded) point from internal (unbounded) coordinates u, on
    // any scalar so that a dual u carries the chain rule through.
    template <class S>
    [[nodiscard]] vector<S, N> to_external(const vector<S, N>& u) const {
        using std::sin;
        using std::sqrt;
        vector<S, N> x;
        for (int i = 0; i < N; ++i) {
            const bool lo = std::isfinite(lower(i)), hi = std::isfinite(upper(i));
            if (lo && hi)
                x(i) = lower(i) + (upper(i) - lower(i)) * (S(1) + sin(u(i))) / 2.0;
            else if (lo)
                x(i) = lower(i) - 1.0 + sqrt(u(i) * u(i) + 1.0);
            else if (hi)
                x(i) = upper(i) + 1.0 - sqrt(u(i) * u(i) + 1.0);
            else
                x(i) = u(i);
        }
        return x;
    }

    // Internal coordinates of a point of the box. A point on a two-sided
    // bound is nudged inside by `margin` of the range: at the bound the
    // transform is flat and a gradient method would see a zero gradient.
    [[nodiscard]] vector<double, N> to_internal(const vector<double, N>& x0, double margin = 1e-3) const {
        const vector<double, N> x = project(x0);
        vector<double, N> u;
        for (int i = 0; i < N; ++i) {
            const bool lo = std::isfinite(lower(i)), hi = std::isfinite(upper(i));
            if (lo && hi) {
                if (upper(i) == lower(i)) {
                    u(i) = 0.0;
                    continue;
                }
                double s = 2.0 * (x(i) - lower(i)) / (upper(i) - lower(i)) - 1.0;
                const double edge = 1.0 - 2.0 * margin;
                s = s > edge ? edge : (s < -edge ? -edge : s);
                u(i) = std::asin(s);
            } else if (lo) {
                const double t = x(i) - lower(i) + 1.0;
                u(i) = std::sqrt(std::max(t * t - 1.0, margin));
            } else if (hi) {
                const double t = upper(i) - x(i) + 1.0;
                u(i) = std::sqrt(std::max(t * t - 1.0, margin));
            } else {
                u(i) = x(i);
            }
        }
        return u;
    }
};

namespace detail {
// The start of a bounded search: the bounds checked, x0 finite, projected
// into the box. One check for every policy; `who` names the policy.
template <int N>
[[nodiscard]] vector<double, N> checked_start(std::string_view who, const vector<double, N>& x0, const box<N>& bounds) {
    bounds.validate();
    if (!x0.allFinite())
        throw std::invalid_argument(std::string(who) + ": the start point has a non-finite coordinate");
    return bounds.project(x0);
}
}  // namespace detail

}  // namespace sloop
