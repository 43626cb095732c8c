#pragma once
// The coefficients of prod (s - r_i), highest first, multiplied out in
// complex double: the polynomial a test builds from roots it chose, so that
// the truth (where the roots are) is known by construction.

#include <complex>
#include <cstddef>
#include <vector>

namespace sloop_test {

inline std::vector<std::complex<double>> coefficients_of_roots(const std::vector<std::complex<double>>& roots) {
    std::vector<std::complex<double>> c{1.0};
    for (const auto r : roots) {
        std::vector<std::complex<double>> d(c.size() + 1, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            d[i] += c[i];
            d[i + 1] -= r * c[i];
        }
        c = d;
    }
    return c;
}

}  // namespace sloop_test
