#pragma once
// Static (memoryless) single-channel blocks: gain, saturation, identity, and
// series() to chain them. They form the drive chain between controller and
// plant, e.g. the paper's volts-per-metre converter followed by the 0..180 V
// amplifier limit.

#include <sloop/core/concepts.hpp>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace sloop {

template <class S>
struct gain {
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    S factor = S(1);

    [[nodiscard]] vector<S, 1> operator()(const vector<S, 1>& u) const { return u * factor; }
    [[nodiscard]] limits<S, 1> input_limits() const { return {}; }
    [[nodiscard]] sloop::matrix<S, 1, 1> linear_map() const { return sloop::matrix<S, 1, 1>::Constant(factor); }
    template <class T>
    [[nodiscard]] gain<T> cast() const { return {T(factor)}; }
};

template <class S>
struct saturation {
    using scalar_type = S;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    S lower = -std::numeric_limits<S>::infinity();
    S upper = std::numeric_limits<S>::infinity();

    // Per-sample path: a plain clamp (input_limits() checks the limits once per run).
    [[nodiscard]] vector<S, 1> operator()(const vector<S, 1>& u) const {
        const S x = u(0);
        return vector<S, 1>::Constant(value_of(x) < value_of(lower) ? lower : (value_of(x) > value_of(upper) ? upper : x));
    }
    [[nodiscard]] limits<S, 1> input_limits() const {
        if (!(value_of(lower) <= value_of(upper)))
            throw std::invalid_argument("saturation: lower limit must not exceed upper limit");
        return {vector<S, 1>::Constant(lower), vector<S, 1>::Constant(upper)};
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
    First first;
    Second second;

    [[nodiscard]] output_t<Second> operator()(const input_t<First>& u) const { return second(first(u)); }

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
