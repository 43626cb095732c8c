#pragma once
// Schur-Cohn-Jury test: are all roots of a real polynomial strictly inside
// the unit circle? The stability test of a sampled-data loop's characteristic
// polynomial in z, without computing a root.

#include <sloop/analysis/exact_polynomial.hpp>
#include <sloop/analysis/polynomial.hpp>

namespace sloop {

template <int N>
struct jury_result {
    bool stable = false;
    int degree = 0;
    // k-th reflection coefficient a0/an of the k-th reduced polynomial: all |.| < 1 iff stable
    std::array<double, N + 1> reflection{};
};

// Exact for the coefficients as given (integer arithmetic, see
// exact_polynomial.hpp): in double the recursion divides by 1 - k^2 and lost
// the verdict for a root 1e-7 inside the circle next to two at 0.999 and
// 0.998. Throws std::invalid_argument for a degree outside 0..N or a
// non-finite coefficient, std::domain_error for the zero polynomial (every z
// is a root).
template <int N>
[[nodiscard]] jury_result<N> jury(polynomial<N> p) {
    detail::check_polynomial(p, "jury");
    p.trim();
    if (p.degree == 0 && p.c[0] == 0.0)
        throw std::domain_error("jury: the zero polynomial has every z as a root; no stability verdict exists");
    jury_result<N> r;
    r.degree = p.degree;
    r.stable = p.degree == 0 || detail::exact::exact_schur_cohn(p.c.data(), p.degree, r.reflection.data());
    return r;
}

template <std::size_t M>
[[nodiscard]] auto jury(const std::array<double, M>& coeffs) {
    return jury(make_polynomial(coeffs));
}

}  // namespace sloop
