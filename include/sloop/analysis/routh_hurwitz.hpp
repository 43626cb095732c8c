#pragma once
// The Routh-Hurwitz test of a real polynomial: root counts in the right
// half-plane and on the imaginary axis without computing a root. The counts
// are exact for the coefficients as given: the table runs in double with a
// running bound on each entry's rounding error, and whenever a first-column
// entry is not clear of its bound (a zero first entry, a row of zeros, or
// just cancellation) the counts come from exact integer arithmetic instead
// (Sturm sequences of p(jw), analysis/exact_polynomial.hpp).

#include <sloop/analysis/exact_polynomial.hpp>
#include <sloop/analysis/polynomial.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sloop {

template <int N>
struct routh_result {
    static constexpr int columns = N / 2 + 1;
    // table[i] is the row of s^(degree - i); rows past `degree` are zero. It
    // is the textbook table in double, for display: in the special cases
    // (zero first entry: epsilon; zero row: derivative of the auxiliary
    // polynomial) its entries carry rounding and a display epsilon, and the
    // counts below do not come from it but from exact arithmetic.
    std::array<std::array<double, columns>, N + 1> table{};
    int degree = 0;    // after roots at s = 0 are divided out
    int rhp = 0;       // roots with positive real part, with multiplicity
    int on_axis = 0;   // roots on the imaginary axis (s = 0 included), with multiplicity
    bool stable = false;
    bool epsilon_used = false;    // the exact table has a zero first entry in a non-zero row
    bool auxiliary_used = false;  // the exact table has a row of zeros (roots symmetric about 0)
};

namespace detail {

// The table in double with a bound on each entry's rounding error, from
// coefficients c (highest first, degree n >= 1, c[0] > 0, scaled so that no
// entry is near overflow). True when every first-column entry is clear of
// its bound: the exact table then has the same first-column signs, no zero
// entry, and Routh's theorem gives the counts from its sign changes.
template <int N>
bool certified_routh_table(const std::array<double, N + 1>& c, int n,
                           std::array<std::array<double, N / 2 + 1>, N + 1>& t) {
    constexpr int cols = N / 2 + 1;
    constexpr double u = std::numeric_limits<double>::epsilon() / 2;
    // each rounding below is at most u |result| plus, in the subnormal
    // range, an absolute 2^-1075: DBL_MIN covers that with room
    constexpr double tiny = std::numeric_limits<double>::min();
    // the bound's own arithmetic rounds too: a dozen operations per entry
    constexpr double inflate = 1.0 + 64.0 * u;
    std::array<std::array<double, cols>, N + 1> e{};
    t = {};
    for (int k = 0; k <= n; ++k) t[static_cast<std::size_t>(k % 2)][static_cast<std::size_t>(k / 2)] = c[static_cast<std::size_t>(k)];
    for (int i = 2; i <= n; ++i) {
        const auto& a = t[static_cast<std::size_t>(i - 2)];
        const auto& b = t[static_cast<std::size_t>(i - 1)];
        const auto& ea = e[static_cast<std::size_t>(i - 2)];
        const auto& eb = e[static_cast<std::size_t>(i - 1)];
        const double b0 = std::abs(b[0]);
        if (!(b0 > eb[0])) return false;  // a pivot whose sign is not known (NaN included)
        const double q = a[0] / b[0];
        // |q - A0/B0| <= u|q| + (|a0 - A0| + |A0/B0| |b0 - B0|) / |b0|, |A0/B0| <= (|a0| + ea0) / (|b0| - eb0)
        const double eq =
            inflate * ((1.0 + 2 * u) * u * std::abs(q) + tiny / b0 +
                       (ea[0] + eb[0] * (std::abs(a[0]) + ea[0]) / (b0 - eb[0])) / b0);
        auto& row = t[static_cast<std::size_t>(i)];
        auto& er = e[static_cast<std::size_t>(i)];
        for (int k = 0; k + 1 < cols; ++k) {
            const auto k1 = static_cast<std::size_t>(k + 1);
            // a' - (A0/B0) b': two roundings, u |q b'| and u |v| (no fma: it is
            // a slow library call on targets without the instruction)
            const double qb = q * b[k1];
            const double v = a[k1] - qb;
            const double ev = inflate * ((1.0 + 2 * u) * u * (std::abs(v) + std::abs(qb)) + 2 * tiny + ea[k1] +
                                         std::abs(q) * eb[k1] + eq * (std::abs(b[k1]) + eb[k1]));
            if (!std::isfinite(v) || !std::isfinite(ev)) return false;
            row[static_cast<std::size_t>(k)] = v;
            er[static_cast<std::size_t>(k)] = ev;
        }
    }
    const auto& last = t[static_cast<std::size_t>(n)];
    return std::abs(last[0]) > e[static_cast<std::size_t>(n)][0];
}

// The textbook table for display once the exact counts are known: rows of
// zeros exactly where the exact analysis found them (the row under each
// auxiliary polynomial of degree d in `aux`), replaced by the derivative of
// the auxiliary polynomial; a first entry lost in rounding replaced by a
// small positive epsilon.
template <int N>
void display_routh_table(const std::array<double, N + 1>& c, int n, const std::vector<int>& aux,
                         std::array<std::array<double, N / 2 + 1>, N + 1>& t) {
    constexpr int cols = N / 2 + 1;
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double scale = 0.0;
    for (int k = 0; k <= n; ++k) scale = std::max(scale, std::abs(c[static_cast<std::size_t>(k)]));
    t = {};
    for (int k = 0; k <= n; ++k) t[static_cast<std::size_t>(k % 2)][static_cast<std::size_t>(k / 2)] = c[static_cast<std::size_t>(k)];
    for (int i = 1; i <= n; ++i) {
        auto& row = t[static_cast<std::size_t>(i)];
        const auto& prev = t[static_cast<std::size_t>(i - 1)];
        if (i >= 2) {
            const auto& a = t[static_cast<std::size_t>(i - 2)];
            for (int k = 0; k + 1 < cols; ++k) {
                const double x = prev[0] * a[static_cast<std::size_t>(k + 1)];
                const double y = a[0] * prev[static_cast<std::size_t>(k + 1)];
                double v = (x - y) / prev[0];
                if (std::abs(v) <= 64.0 * eps * (std::abs(x) + std::abs(y)) / std::abs(prev[0])) v = 0.0;
                row[static_cast<std::size_t>(k)] = v;
            }
        }
        const int m = n - (i - 1);  // degree of the row above
        if (std::find(aux.begin(), aux.end(), m) != aux.end()) {
            for (int k = 0; k < cols; ++k) row[static_cast<std::size_t>(k)] = prev[static_cast<std::size_t>(k)] * double(m - 2 * k);
        } else if (row[0] == 0.0 || !std::isfinite(row[0])) {
            row[0] = 1e-8 * std::max(scale, std::numeric_limits<double>::min());
        }
    }
}

}  // namespace detail

// Throws std::invalid_argument for a degree outside 0..N or a non-finite
// coefficient, std::domain_error for the zero polynomial.
template <int N>
[[nodiscard]] routh_result<N> routh_hurwitz(polynomial<N> p) {
    detail::check_polynomial(p, "routh_hurwitz");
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
    res.on_axis = zeros;
    if (n == 0) {
        res.table[0][0] = p.c[0];
        res.stable = zeros == 0;
        return res;
    }
    // Scale by a power of two (exact) so that the largest coefficient is
    // near 1: the table's entries are homogeneous in the coefficients, so
    // 1e200 (s + 1)^3 neither overflows nor changes a sign.
    double big = 0.0;
    for (int k = 0; k <= n; ++k) big = std::max(big, std::abs(p.c[static_cast<std::size_t>(k)]));
    int shift = 0;
    (void)std::frexp(big, &shift);
    std::array<double, N + 1> c{};
    bool exact_scaling = true;
    for (int k = 0; k <= n; ++k) {
        const double v = p.c[static_cast<std::size_t>(k)];
        c[static_cast<std::size_t>(k)] = std::ldexp(v, -shift);
        // a coefficient pushed below the normal range would lose bits
        if (v != 0.0 && std::abs(c[static_cast<std::size_t>(k)]) < std::numeric_limits<double>::min()) exact_scaling = false;
    }
    auto& t = res.table;
    bool certified = exact_scaling && detail::certified_routh_table<N>(c, n, t);
    if (certified) {
        for (int i = 0; i < n; ++i)
            if ((t[static_cast<std::size_t>(i)][0] > 0.0) != (t[static_cast<std::size_t>(i + 1)][0] > 0.0)) ++res.rhp;
    } else {
        const detail::exact::half_plane_counts ex = detail::exact::exact_half_plane_counts(p.c.data(), n);
        res.rhp = ex.rhp;
        res.on_axis += ex.on_axis;
        res.epsilon_used = ex.degree_gap;
        res.auxiliary_used = !ex.auxiliary_degrees.empty();
        detail::display_routh_table<N>(c, n, ex.auxiliary_degrees, t);
    }
    for (auto& row : t)
        for (auto& v : row) v = std::ldexp(v, shift);
    res.stable = res.rhp == 0 && res.on_axis == 0;
    return res;
}

template <std::size_t M>
[[nodiscard]] auto routh_hurwitz(const std::array<double, M>& coeffs) {
    return routh_hurwitz(make_polynomial(coeffs));
}

}  // namespace sloop
