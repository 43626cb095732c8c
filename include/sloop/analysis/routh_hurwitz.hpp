#pragma once
// The Routh-Hurwitz table of a real polynomial: root counts in the right
// half-plane and on the imaginary axis without computing a root. Handles a
// negative leading coefficient, roots at s = 0, a zero in the first column
// (epsilon method) and a row of zeros (auxiliary polynomial derivative).

#include <sloop/analysis/polynomial.hpp>

#include <algorithm>
#include <limits>

namespace sloop {

template <int N>
struct routh_result {
    static constexpr int columns = N / 2 + 1;
    // table[i] is the row of s^(degree - i); rows past `degree` are zero.
    std::array<std::array<double, columns>, N + 1> table{};
    int degree = 0;
    int rhp = 0;       // roots with positive real part
    int on_axis = 0;   // roots on the imaginary axis (s = 0 included)
    bool stable = false;
    bool epsilon_used = false;
    bool auxiliary_used = false;
};

template <int N>
[[nodiscard]] routh_result<N> routh_hurwitz(polynomial<N> p) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    p.trim();
    routh_result<N> res;
    if (p.degree == 0 && p.c[0] == 0.0) throw std::domain_error("routh_hurwitz: the zero polynomial has no roots to count");
    if (p.c[0] < 0.0)
        for (auto& v : p.c) v = -v;
    // Roots at s = 0 are on the axis; the table runs on what remains.
    int zeros = 0;
    while (p.degree > 0 && p.c[static_cast<std::size_t>(p.degree)] == 0.0) {
        --p.degree;
        ++zeros;
    }
    const int n = p.degree;
    res.degree = n;
    auto& t = res.table;
    for (int k = 0; k <= n; ++k) t[static_cast<std::size_t>(k % 2)][static_cast<std::size_t>(k / 2)] = p[k];
    int aux_row = -1, aux_degree = 0;
    double scale = 0.0;
    for (int k = 0; k <= n; ++k) scale = std::max(scale, std::abs(p[k]));
    for (int i = 1; i <= n; ++i) {
        auto& row = t[static_cast<std::size_t>(i)];
        if (i >= 2) {
            const auto& a = t[static_cast<std::size_t>(i - 2)];
            const auto& b = t[static_cast<std::size_t>(i - 1)];
            for (int k = 0; k + 1 < routh_result<N>::columns; ++k) {
                // (b0 a_{k+1} - a0 b_{k+1}) / b0, zero when it is below its own rounding
                const double x = b[0] * a[static_cast<std::size_t>(k + 1)];
                const double y = a[0] * b[static_cast<std::size_t>(k + 1)];
                double v = (x - y) / b[0];
                if (std::abs(v) <= 64.0 * eps * (std::abs(x) + std::abs(y)) / std::abs(b[0])) v = 0.0;
                row[static_cast<std::size_t>(k)] = v;
            }
        }
        const bool all_zero = std::all_of(row.begin(), row.end(), [](double v) { return v == 0.0; });
        if (all_zero) {
            // Row of zeros: the previous row is an even/odd auxiliary polynomial
            // whose roots are symmetric about the origin; continue with its derivative.
            const auto& prev = t[static_cast<std::size_t>(i - 1)];
            const int m = n - (i - 1);
            if (aux_row < 0) {
                aux_row = i - 1;
                aux_degree = m;
            }
            res.auxiliary_used = true;
            for (int k = 0; k < routh_result<N>::columns; ++k)
                row[static_cast<std::size_t>(k)] = prev[static_cast<std::size_t>(k)] * double(m - 2 * k);
        } else if (row[0] == 0.0) {
            // A lone zero in the first column: replace it by a small positive epsilon.
            res.epsilon_used = true;
            row[0] = 1e-9 * std::max(scale, 1e-300) * eps;
        }
    }
    auto changes = [&](int from) {
        int c = 0;
        for (int i = from; i < n; ++i)
            if ((t[static_cast<std::size_t>(i)][0] > 0.0) != (t[static_cast<std::size_t>(i + 1)][0] > 0.0)) ++c;
        return c;
    };
    res.rhp = changes(0);
    res.on_axis = zeros;
    if (aux_row >= 0) res.on_axis += aux_degree - 2 * changes(aux_row);
    res.stable = res.rhp == 0 && res.on_axis == 0;
    return res;
}

template <std::size_t M>
[[nodiscard]] auto routh_hurwitz(const std::array<double, M>& coeffs) {
    return routh_hurwitz(make_polynomial(coeffs));
}

}  // namespace sloop
