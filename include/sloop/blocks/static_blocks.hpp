#pragma once
// Static (memoryless) single-channel blocks: gain, saturation, identity, and
// series() to chain them. They form the drive chain between controller and
// plant, e.g. the paper's volts-per-metre converter followed by the 0..180 V
// amplifier limit.

#include <sloop/core/concepts.hpp>

#include <algorithm>
#include <charconv>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace sloop {

// The one shape of a bad-parameter error (docs/errors.md): the block, the
// parameter, its value and what was expected, e.g.
// "pid: filter_time = -1e-06, expected a finite value >= 0 (the derivative filter time constant)".
// Blocks check their parameters once, where a loop or a cost is built, never
// per sample; the message is only assembled on the throwing path.
namespace detail {

[[nodiscard]] inline std::string format_number(double v) {
    // Shortest round-trip form, independent of the locale.
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

[[nodiscard]] inline std::invalid_argument parameter_error(std::string_view block, std::string_view name, double value,
                                                           std::string_view expected) {
    std::string m;
    m.append(block).append(": ").append(name).append(" = ").append(format_number(value));
    m.append(", expected ").append(expected);
    return std::invalid_argument(m);
}

// Each check looks at every lane of a lanes<T, N> parameter (N candidates
// at once) and names the first bad value; a plain scalar has one lane.
template <class S>
void require_finite(std::string_view block, std::string_view name, const S& v, std::string_view expected) {
    for (int i = 0; i < lane_count_v<S>; ++i) {
        const double x = lane_value(v, i);
        if (!std::isfinite(x)) throw parameter_error(block, name, x, expected);
    }
}

// A sample time: finite and > 0 (s). The one check of every function and
// block that takes a dt (horizon, discretization, sampled models, data).
template <class S>
void require_sample_time(std::string_view who, std::string_view name, const S& dt) {
    if (!(value_of(dt) > 0.0) || !is_finite(dt)) throw parameter_error(who, name, value_of(dt), "a finite sample time > 0 (s)");
}

// A finite value >= 0 (a time constant, a threshold).
template <class S>
void require_finite_non_negative(std::string_view block, std::string_view name, const S& v,
                                 std::string_view expected) {
    for (int i = 0; i < lane_count_v<S>; ++i) {
        const double x = lane_value(v, i);
        if (!(x >= 0.0) || !std::isfinite(x)) throw parameter_error(block, name, x, expected);
    }
}

// Every entry of a matrix parameter finite; the message names the entry.
template <class Derived>
void require_finite_entries(std::string_view block, std::string_view name, const Eigen::MatrixBase<Derived>& m,
                            std::string_view expected) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
        for (Eigen::Index i = 0; i < m.rows(); ++i)
            for (int lane = 0; lane < lane_count_v<typename Derived::Scalar>; ++lane) {
                const double x = lane_value(m(i, j), lane);
                if (std::isfinite(x)) continue;
                std::string entry(name);
                if (m.cols() == 1)
                    entry.append("(").append(std::to_string(i)).append(")");
                else
                    entry.append("(").append(std::to_string(i)).append(", ").append(std::to_string(j)).append(")");
                throw parameter_error(block, entry, x, expected);
            }
}

// Calls b.validate() when the block has one: a user's own block without it still works.
template <class B>
void validate_if_able(const B& b) {
    if constexpr (requires { b.validate(); }) b.validate();
}

}  // namespace detail

template <class S>
struct gain {
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    static constexpr bool lane_safe = true;
    S factor = S(1);

    [[nodiscard]] vector<S, 1> operator()(const vector<S, 1>& u) const { return u * factor; }
    [[nodiscard]] limits<S, 1> input_limits() const { return {}; }
    [[nodiscard]] sloop::matrix<S, 1, 1> linear_map() const { return sloop::matrix<S, 1, 1>::Constant(factor); }
    // An infinite gain is an error, not a cost: behind a saturation it would
    // make a bang-bang drive with a finite, meaningless cost.
    void validate() const { detail::require_finite("gain", "factor", factor, "a finite value"); }
    template <class T>
    [[nodiscard]] gain<T> cast() const { return {T(factor)}; }
};

template <class S>
struct saturation {
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    static constexpr bool lane_safe = true;
    S lower = -std::numeric_limits<S>::infinity();
    S upper = std::numeric_limits<S>::infinity();

    // Per-sample path: a plain clamp (input_limits() checks the limits once per run).
    [[nodiscard]] vector<S, 1> operator()(const vector<S, 1>& u) const {
        const S x = u(0);
        return vector<S, 1>::Constant(clamp_to(x, lower, upper));
    }
    [[nodiscard]] limits<S, 1> input_limits() const {
        validate();
        return {vector<S, 1>::Constant(lower), vector<S, 1>::Constant(upper)};
    }
    // Infinite limits are allowed (no limit on that side); a limit that
    // would clamp every command to an infinity is not.
    void validate() const {
        const double lo = value_of(lower), hi = value_of(upper);
        if (!(lo < std::numeric_limits<double>::infinity()))
            throw detail::parameter_error("saturation", "lower", lo, "a number below +inf (the lower limit; -inf for none)");
        if (!(hi > -std::numeric_limits<double>::infinity()))
            throw detail::parameter_error("saturation", "upper", hi, "a number above -inf (the upper limit; +inf for none)");
        if (!(lo <= hi))
            throw detail::parameter_error("saturation", "lower", lo,
                                          "a lower limit <= upper = " + detail::format_number(hi));
    }
    template <class T>
    [[nodiscard]] saturation<T> cast() const { return {T(lower), T(upper)}; }
};

// The drive of a loop without one: passes the command through.
template <class S, int N = 1>
struct identity {
    using scalar_type = S;
    static constexpr int inputs = N;
    static constexpr int outputs = N;
    static constexpr bool lane_safe = true;
    [[nodiscard]] vector<S, N> operator()(const vector<S, N>& u) const { return u; }
    [[nodiscard]] limits<S, N> input_limits() const { return {}; }
    [[nodiscard]] sloop::matrix<S, N, N> linear_map() const { return sloop::matrix<S, N, N>::Identity(); }
    template <class T>
    [[nodiscard]] identity<T, N> cast() const { return {}; }
};

// first, then second. The input limits of the chain are the second block's
// limits pulled back through the first, which is exact when the first block
// is a gain (the common converter-then-amplifier case).
template <StaticBlock First, StaticBlock Second>
struct series_block {
    static_assert(First::outputs == Second::inputs,
                  "series(a, b): the outputs of a must match the inputs of b");
    static_assert(std::is_same_v<scalar_t<First>, scalar_t<Second>>,
                  "series(a, b): both blocks must use the same scalar type");
    using scalar_type = scalar_t<First>;
    static constexpr int inputs = First::inputs;
    static constexpr int outputs = Second::outputs;
    static constexpr bool lane_safe = lane_safe_v<First> && lane_safe_v<Second>;
    First first;
    Second second;

    [[nodiscard]] output_t<Second> operator()(const input_t<First>& u) const { return second(first(u)); }

    void validate() const {
        detail::validate_if_able(first);
        detail::validate_if_able(second);
    }

    [[nodiscard]] limits<scalar_type, inputs> input_limits() const {
        auto inner = first.input_limits();
        if constexpr (LinearStaticBlock<First> && inputs == 1 && outputs == 1) {
            const auto k = first.linear_map()(0, 0);
            const auto outer = second.input_limits();
            if (value_of(k) != 0.0) {
                auto lo = outer.lower(0) / k;
                auto hi = outer.upper(0) / k;
                if (value_of(k) < 0.0) std::swap(lo, hi);
                if (value_of(lo) > value_of(inner.lower(0))) inner.lower(0) = lo;
                if (value_of(hi) < value_of(inner.upper(0))) inner.upper(0) = hi;
            }
        }
        return inner;
    }

    [[nodiscard]] sloop::matrix<scalar_type, outputs, inputs> linear_map() const
        requires(LinearStaticBlock<First> && LinearStaticBlock<Second>)
    {
        return second.linear_map() * first.linear_map();
    }

    template <class T>
    [[nodiscard]] auto cast() const {
        using F = decltype(first.template cast<T>());
        using G = decltype(second.template cast<T>());
        return series_block<F, G>{first.template cast<T>(), second.template cast<T>()};
    }
};

template <StaticBlock First, StaticBlock Second>
[[nodiscard]] series_block<First, Second> series(First a, Second b) {
    return {std::move(a), std::move(b)};
}

template <StaticBlock First, StaticBlock Second, StaticBlock... Rest>
[[nodiscard]] auto series(First a, Second b, Rest... rest) {
    return series(series(std::move(a), std::move(b)), std::move(rest)...);
}

}  // namespace sloop
