#pragma once
// Eigen aliases used throughout sloop, and the small value types that travel
// between blocks (signal limits, the numeric helpers every layer needs).

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace sloop {

template <class S, int N>
using vector = Eigen::Matrix<S, N, 1>;

template <class S, int R, int C>
using matrix = Eigen::Matrix<S, R, C>;

// The range over which a block's input acts linearly: the drive chain tells
// the controller where it stops responding, which is what anti-windup needs.
template <class S, int N>
struct limits {
    vector<S, N> lower = vector<S, N>::Constant(-std::numeric_limits<double>::infinity());
    vector<S, N> upper = vector<S, N>::Constant(std::numeric_limits<double>::infinity());

    [[nodiscard]] vector<S, N> clamp(const vector<S, N>& u) const {
        return u.cwiseMax(lower).cwiseMin(upper);
    }
};

// Plain value of a scalar, for the checks that decide control flow (an
// automatic-differentiation scalar exposes its value through value_of).
template <class S>
constexpr double value_of(const S& s) {
    if constexpr (std::is_arithmetic_v<S>) {
        return static_cast<double>(s);
    } else {
        return value_of(s.value());
    }
}

// The arithmetic type under a scalar: S itself, or what an automatic-
// differentiation scalar carries its value in (dual<double, N> -> double).
template <class S>
struct real_scalar {
    using type = S;
};
template <class S>
    requires(!std::is_arithmetic_v<S>) && requires(const S& s) { s.value(); }
struct real_scalar<S> {
    using type = typename real_scalar<std::remove_cvref_t<decltype(std::declval<const S&>().value())>>::type;
};
template <class S>
using real_scalar_t = typename real_scalar<S>::type;

template <class S>
bool is_finite(const S& s) {
    return std::isfinite(value_of(s));
}

template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
        for (Eigen::Index i = 0; i < m.rows(); ++i)
            if (!is_finite(m(i, j))) return false;
    return true;
}

}  // namespace sloop
