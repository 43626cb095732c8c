#pragma once
// Schur-Cohn-Jury test: are all roots of a real polynomial strictly inside
// the unit circle? The stability test of a sampled-data loop's characteristic
// polynomial in z, without computing a root.

#include <sloop/analysis/polynomial.hpp>

namespace sloop {

template <int N>
struct jury_result {
    bool stable = false;
    int degree = 0;
    // k-th reflection coefficient a0/an of the k-th reduced polynomial: all |.| < 1 iff stable
    std::array<double, N + 1> reflection{};
};

template <int N>
[[nodiscard]] jury_result<N> jury(polynomial<N> p) {
    p.trim();
    jury_result<N> r;
    r.degree = p.degree;
    std::array<double, N + 1> a = p.c;  // highest first
    int n = p.degree;
    r.stable = true;
    for (int step = 0; n > 0; ++step, --n) {
        const double lead = a[0], last = a[static_cast<std::size_t>(n)];
        if (lead == 0.0) {
            r.stable = false;
            break;
        }
        const double k = last / lead;
        r.reflection[static_cast<std::size_t>(step)] = k;
        if (!(std::abs(k) < 1.0)) {
            r.stable = false;
            break;
        }
        // (p(z) - k z^n p(1/z)) / lead, degree n-1
        std::array<double, N + 1> b{};
        for (int i = 0; i < n; ++i)
            b[static_cast<std::size_t>(i)] = a[static_cast<std::size_t>(i)] - k * a[static_cast<std::size_t>(n - i)];
        a = b;
    }
    return r;
}

template <std::size_t M>
[[nodiscard]] auto jury(const std::array<double, M>& coeffs) {
    return jury(make_polynomial(coeffs));
}

}  // namespace sloop
