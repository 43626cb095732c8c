#pragma once
// The scaled space tune searches in: PID gains span four decades (the
// paper's kp ~ 10, ki ~ 6e3, kd ~ 2.5), so each gain is mapped to an O(1)
// coordinate -- affine onto [0, 1], or log10 when its bounds are positive
// and wide -- and the policy never sees the user's units.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/types.hpp>
#include <sloop/optim/bounds.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace sloop {

enum class gain_scaling {
    automatic,    // log10 where 0 < lower and upper >= 100 lower, affine elsewhere
    affine,       // (g - lower) / (upper - lower)
    logarithmic,  // log10(g); needs lower > 0
};

template <int N>
struct gain_map {
    vector<double, N> lower;
    vector<double, N> upper;
    Eigen::Matrix<bool, N, 1> logarithmic;

    gain_map(const vector<double, N>& lo, const vector<double, N>& hi, gain_scaling s) : lower(lo), upper(hi) {
        for (int i = 0; i < N; ++i) {
            // Appended, not "[" + std::string&&: g++ 12 warns falsely on that (-Wrestrict).
            const std::string at = std::string("[").append(std::to_string(i)).append("]");
            if (!std::isfinite(lo(i))) throw detail::parameter_error("tune", "lower" + at, lo(i), "a finite gain bound");
            if (!std::isfinite(hi(i))) throw detail::parameter_error("tune", "upper" + at, hi(i), "a finite gain bound");
            if (!(lo(i) <= hi(i)))
                throw detail::parameter_error("tune", "lower" + at, lo(i),
                                              "a bound <= upper" + at + " = " + detail::format_number(hi(i)));
            if (s == gain_scaling::logarithmic && !(lo(i) > 0.0))
                throw detail::parameter_error("tune", "lower" + at, lo(i),
                                              "a bound > 0 (logarithmic gain scaling takes log10 of it)");
            logarithmic(i) = s == gain_scaling::logarithmic ||
                             (s == gain_scaling::automatic && lo(i) > 0.0 && hi(i) >= 100.0 * lo(i));
        }
    }

    // Bounds of the scaled coordinates.
    [[nodiscard]] box<N> scaled_box() const {
        box<N> b;
        for (int i = 0; i < N; ++i) {
            b.lower(i) = logarithmic(i) ? std::log10(lower(i)) : 0.0;
            b.upper(i) = logarithmic(i) ? std::log10(upper(i)) : (upper(i) > lower(i) ? 1.0 : 0.0);
        }
        return b;
    }

    [[nodiscard]] vector<double, N> to_scaled(const vector<double, N>& g0) const {
        const vector<double, N> g = g0.cwiseMax(lower).cwiseMin(upper);
        vector<double, N> z;
        for (int i = 0; i < N; ++i) {
            if (logarithmic(i))
                z(i) = std::log10(g(i));
            else
                z(i) = upper(i) > lower(i) ? (g(i) - lower(i)) / (upper(i) - lower(i)) : 0.0;
        }
        return z;
    }

    // Generic over the scalar: a dual z carries d(gain)/dz to the kernel.
    template <class S>
    [[nodiscard]] vector<S, N> to_gains(const vector<S, N>& z) const {
        using std::exp;
        vector<S, N> g;
        for (int i = 0; i < N; ++i) {
            if (logarithmic(i))
                g(i) = exp(z(i) * std::numbers::ln10);
            else
                g(i) = lower(i) + z(i) * (upper(i) - lower(i));
        }
        // Rounding may step a hair outside (0.1 + 1 * 19.9 > 20); the
        // returned gains must lie inside the user's bounds exactly.
        if constexpr (std::is_same_v<S, double>) g = g.cwiseMax(lower).cwiseMin(upper);
        return g;
    }
};

}  // namespace sloop
