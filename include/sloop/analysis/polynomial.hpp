#pragma once
// Fixed-capacity real polynomials, highest degree first: what the loop's
// characteristic polynomial, Routh-Hurwitz and the Jury test exchange.

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace sloop {

// c[0] s^degree + c[1] s^(degree-1) + ... + c[degree]; entries past degree are 0.
template <int N>
struct polynomial {
    static_assert(N >= 0, "polynomial: the capacity N (maximum degree) must be >= 0");
    static constexpr int capacity = N;
    std::array<double, N + 1> c{};
    int degree = 0;

    [[nodiscard]] double operator[](int k) const { return c[static_cast<std::size_t>(k)]; }

    template <class T>
    [[nodiscard]] T operator()(T s) const {
        T v = T(0);
        for (int k = 0; k <= degree; ++k) v = v * s + T(c[static_cast<std::size_t>(k)]);
        return v;
    }

    // Drops exactly-zero leading coefficients (a loop whose top coefficient
    // cancels has fewer poles).
    void trim() {
        // A hand-built degree outside 0..N would index past c: a real check.
        if (degree < 0 || degree > N)
            throw std::invalid_argument("polynomial::trim: degree = " + std::to_string(degree) +
                                        ", expected 0 <= degree <= " + std::to_string(N) + " (the capacity)");
        int lead = 0;
        while (lead < degree && c[static_cast<std::size_t>(lead)] == 0.0) ++lead;
        if (lead == 0) return;
        for (int k = 0; k + lead <= degree; ++k) c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k + lead)];
        for (int k = degree - lead + 1; k <= degree; ++k) c[static_cast<std::size_t>(k)] = 0.0;
        degree -= lead;
    }
};

namespace detail {

// "who: name = value, expected ..." (the library's message form, docs/errors.md).
[[nodiscard]] inline std::invalid_argument analysis_argument_error(const std::string& who, const std::string& name,
                                                                   double value, const std::string& expected) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    return std::invalid_argument(who + ": " + name + " = " + buf + ", expected " + expected);
}

// What every consumer of a hand-built polynomial checks first: a degree
// within 0..capacity (else c is read out of bounds) and finite coefficients
// (NaN compares false with everything, so a table of NaN would pass as
// "no sign change").
template <int N>
void check_polynomial(const polynomial<N>& p, const char* who) {
    if (p.degree < 0 || p.degree > N)
        throw analysis_argument_error(who, "degree", p.degree,
                                      "0 <= degree <= " + std::to_string(N) + " (the polynomial's capacity)");
    for (int k = 0; k <= p.degree; ++k)
        if (!std::isfinite(p.c[static_cast<std::size_t>(k)]))
            throw analysis_argument_error(who, "c[" + std::to_string(k) + "]", p.c[static_cast<std::size_t>(k)],
                                          "a finite coefficient");
}

}  // namespace detail

// A coefficient array (highest first) as a polynomial; leading zeros are dropped.
template <std::size_t M>
[[nodiscard]] polynomial<static_cast<int>(M) - 1> make_polynomial(const std::array<double, M>& coeffs) {
    static_assert(M >= 1, "make_polynomial: at least one coefficient is needed");
    polynomial<static_cast<int>(M) - 1> p;
    p.c = coeffs;
    p.degree = static_cast<int>(M) - 1;
    detail::check_polynomial(p, "make_polynomial");
    p.trim();
    return p;
}

// a * b, both highest degree first; the result capacity N must hold the product.
template <int N, int A, int B>
[[nodiscard]] polynomial<N> poly_multiply(const polynomial<A>& a, const polynomial<B>& b) {
    static_assert(A + B <= N, "poly_multiply: the product does not fit the result's capacity");
    if (a.degree < 0 || a.degree > A || b.degree < 0 || b.degree > B)
        throw std::invalid_argument("poly_multiply: a factor's degree is outside 0..its capacity");
    polynomial<N> r;
    r.degree = a.degree + b.degree;
    for (int i = 0; i <= a.degree; ++i)
        for (int j = 0; j <= b.degree; ++j) r.c[static_cast<std::size_t>(i + j)] += a[i] * b[j];
    return r;
}

// a + b, aligned at the constant term.
template <int N>
[[nodiscard]] polynomial<N> poly_add(const polynomial<N>& a, const polynomial<N>& b) {
    if (a.degree < 0 || a.degree > N || b.degree < 0 || b.degree > N)
        throw std::invalid_argument("poly_add: a term's degree is outside 0..its capacity");
    polynomial<N> r;
    r.degree = a.degree > b.degree ? a.degree : b.degree;
    for (int k = 0; k <= a.degree; ++k) r.c[static_cast<std::size_t>(r.degree - a.degree + k)] += a[k];
    for (int k = 0; k <= b.degree; ++k) r.c[static_cast<std::size_t>(r.degree - b.degree + k)] += b[k];
    return r;
}

}  // namespace sloop
