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

// ---- branches that run lane by lane -------------------------------------
// A kernel that should also run on lanes<T, N> (core/lanes.hpp: N loops in
// one recursion) writes each branch on a signal as select(cond, a, b) and
// each early exit as any_lane / all_lanes of a condition. On a plain or dual
// scalar the condition is a bool and these are ?: and the bool itself, so
// the arithmetic is exactly that of the branch they replace; lanes.hpp gives
// the lane-wise versions (found by argument-dependent lookup).
template <class S>
[[nodiscard]] constexpr S select(bool cond, const S& a, const S& b) {
    return cond ? a : b;
}
// x held in [lower, upper] (NaN stays NaN). Written as the nested branch on
// a plain scalar: the compiler keeps it a predicted branch, whereas two
// selects put both compares on the loop's dependency chain (a 40 % slower
// ISE kernel, benchmarks/cost/bench_ise.cpp).
template <class S>
[[nodiscard]] constexpr S clamp_to(const S& x, const S& lower, const S& upper) {
    return x < lower ? lower : (x > upper ? upper : x);
}

// acc += inc where cond holds. On a plain scalar this is the branch itself,
// which keeps cond off the recursion's dependency chain (a predicted
// branch costs nothing there, a select would wait for cond).
template <class S>
constexpr void add_where(bool cond, S& acc, const S& inc) {
    if (cond) acc += inc;
}
[[nodiscard]] constexpr bool any_lane(bool cond) { return cond; }
[[nodiscard]] constexpr bool all_lanes(bool cond) { return cond; }

// How many independent values a scalar carries: 1, or N for lanes<T, N>.
template <class S>
inline constexpr int lane_count_v = [] {
    if constexpr (requires { S::lane_count; })
        return static_cast<int>(S::lane_count);
    else
        return 1;
}();

// A block whose every branch on a signal is a select says so with
// static constexpr bool lane_safe = true; such blocks run on lanes<T, N>
// (parallel/batch.hpp). Any other block is run one loop at a time.
template <class B>
inline constexpr bool lane_safe_v = [] {
    if constexpr (requires { B::lane_safe; })
        return static_cast<bool>(B::lane_safe);
    else
        return false;
}();

template <class S>
bool is_finite(const S& s);

// Finite, as the condition of a select (per lane on lanes).
template <class S>
[[nodiscard]] bool finite_mask(const S& s) {
    return is_finite(s);
}
// Lane i's value as a double (a plain scalar has one lane), for error sentences.
template <class S>
[[nodiscard]] double lane_value(const S& s, int) {
    return value_of(s);
}

template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
        for (Eigen::Index i = 0; i < m.rows(); ++i)
            if (!is_finite(m(i, j))) return false;
    return true;
}

}  // namespace sloop
