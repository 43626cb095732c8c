#pragma once
// Fixed-capacity real polynomials, highest degree first: what the loop's
// characteristic polynomial, Routh-Hurwitz and the Jury test exchange.

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <stdexcept>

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
        int lead = 0;
        while (lead < degree && c[static_cast<std::size_t>(lead)] == 0.0) ++lead;
        if (lead == 0) return;
        for (int k = 0; k + lead <= degree; ++k) c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k + lead)];
        for (int k = degree - lead + 1; k <= degree; ++k) c[static_cast<std::size_t>(k)] = 0.0;
        degree -= lead;
    }
};

// A coefficient array (highest first) as a polynomial; leading zeros are dropped.
template <std::size_t M>
[[nodiscard]] polynomial<static_cast<int>(M) - 1> make_polynomial(const std::array<double, M>& coeffs) {
    static_assert(M >= 1, "make_polynomial: at least one coefficient is needed");
    polynomial<static_cast<int>(M) - 1> p;
    p.c = coeffs;
    p.degree = static_cast<int>(M) - 1;
    for (double v : coeffs)
        if (!std::isfinite(v)) throw std::invalid_argument("polynomial: a coefficient is not finite");
    p.trim();
    return p;
}

// a * b, both highest degree first; the result capacity N must hold the product.
template <int N, int A, int B>
[[nodiscard]] polynomial<N> poly_multiply(const polynomial<A>& a, const polynomial<B>& b) {
    static_assert(A + B <= N, "poly_multiply: the product does not fit the result's capacity");
    polynomial<N> r;
    r.degree = a.degree + b.degree;
    for (int i = 0; i <= a.degree; ++i)
        for (int j = 0; j <= b.degree; ++j) r.c[static_cast<std::size_t>(i + j)] += a[i] * b[j];
    return r;
}

// a + b, aligned at the constant term.
template <int N>
[[nodiscard]] polynomial<N> poly_add(const polynomial<N>& a, const polynomial<N>& b) {
    polynomial<N> r;
    r.degree = a.degree > b.degree ? a.degree : b.degree;
    for (int k = 0; k <= a.degree; ++k) r.c[static_cast<std::size_t>(r.degree - a.degree + k)] += a[k];
    for (int k = 0; k <= b.degree; ++k) r.c[static_cast<std::size_t>(r.degree - b.degree + k)] += b[k];
    return r;
}

}  // namespace sloop
