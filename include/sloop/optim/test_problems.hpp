#pragma once
// Test problems with known minima (the classic set of More, Garbow & Hillstrom
// 1981 and of ensmallen's tests), written generically over the scalar so that
// every policy, value-only or gradient-based, runs on the same functions.

#include <sloop/optim/bounds.hpp>

namespace sloop::test_problems {

// Chained Rosenbrock, sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2; minimum 0 at
// (1, ..., 1). From zero in 5-D it avoids the local minimum near x_0 = -1.
template <int N>
struct rosenbrock {
    static_assert(N >= 2, "rosenbrock<N>: needs at least two variables");
    static constexpr int dimension = N;
    template <class V>
    auto operator()(const V& x) const {
        using S = typename V::Scalar;
        S sum = S(0);
        for (int i = 0; i + 1 < N; ++i) {
            const S a = x[i + 1] - x[i] * x[i];
            const S b = 1.0 - x[i];
            sum += 100.0 * a * a + b * b;
        }
        return sum;
    }
    [[nodiscard]] static vector<double, N> start() {
        if constexpr (N == 2) return {-1.2, 1.0};
        else return vector<double, N>::Zero();
    }
    [[nodiscard]] static vector<double, N> minimum() { return vector<double, N>::Ones(); }
    static constexpr double minimum_value = 0.0;
};

// Booth: (x + 2y - 7)^2 + (2x + y - 5)^2, minimum 0 at (1, 3).
struct booth {
    static constexpr int dimension = 2;
    template <class V>
    auto operator()(const V& x) const {
        const auto a = x[0] + 2.0 * x[1] - 7.0;
        const auto b = 2.0 * x[0] + x[1] - 5.0;
        return a * a + b * b;
    }
    [[nodiscard]] static vector<double, 2> start() { return {0.0, 0.0}; }
    [[nodiscard]] static vector<double, 2> minimum() { return {1.0, 3.0}; }
    static constexpr double minimum_value = 0.0;
};

// Beale: sum_i (c_i - x + x y^i)^2 with c = (1.5, 2.25, 2.625), minimum 0 at (3, 0.5).
struct beale {
    static constexpr int dimension = 2;
    template <class V>
    auto operator()(const V& x) const {
        const auto a = 1.5 - x[0] + x[0] * x[1];
        const auto b = 2.25 - x[0] + x[0] * x[1] * x[1];
        const auto c = 2.625 - x[0] + x[0] * x[1] * x[1] * x[1];
        return a * a + b * b + c * c;
    }
    [[nodiscard]] static vector<double, 2> start() { return {1.0, 1.0}; }
    [[nodiscard]] static vector<double, 2> minimum() { return {3.0, 0.5}; }
    static constexpr double minimum_value = 0.0;
};

// (x - 2)^2 + (y - 0.5)^2 on [-1, 1]^2: the unconstrained minimum (2, 0.5)
// lies outside, the bounded one is on the bound x = 1, at (1, 0.5), value 1.
struct bounded_quadratic {
    static constexpr int dimension = 2;
    template <class V>
    auto operator()(const V& x) const {
        const auto a = x[0] - 2.0;
        const auto b = x[1] - 0.5;
        return a * a + b * b;
    }
    [[nodiscard]] static vector<double, 2> start() { return {-0.5, -0.5}; }
    [[nodiscard]] static vector<double, 2> minimum() { return {1.0, 0.5}; }
    [[nodiscard]] static box<2> bounds() { return {vector<double, 2>(-1.0, -1.0), vector<double, 2>(1.0, 1.0)}; }
    static constexpr double minimum_value = 1.0;
};

}  // namespace sloop::test_problems
