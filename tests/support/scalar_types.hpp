#pragma once
// What the scalar-generic tests share: the dual scalar they run on, how to
// seed a variable on any scalar, and the tolerance each scalar earns when
// compared with an answer computed in double or long double.

#include <sloop/core/dual.hpp>
#include <sloop/core/types.hpp>

#include <catch2/catch.hpp>

#include <type_traits>

// A test takes them all with `using namespace sloop_test::scalars;`.
namespace sloop_test::scalars {

// Two seeded partial derivatives: enough for a value and two parameters.
using dual2 = sloop::dual<double, 2>;

template <class T>
inline constexpr bool is_dual_v = !std::is_arithmetic_v<T>;

// x as a T; on a dual scalar, the i-th independent variable.
template <class T>
T seeded(double x, int i) {
    if constexpr (is_dual_v<T>)
        return T::variable(x, i);
    else
        return static_cast<T>(x);
}

// Relative tolerance against an answer in double or better: float keeps
// about 7 digits and a few dozen roundings cost one or two of them; double
// and dual (whose value part is double arithmetic) keep 15.
template <class T>
constexpr double rel_tol() {
    return std::is_same_v<T, float> ? 1e-5 : 1e-12;
}

// The answer a T result is held to: rel_tol<T>() of want, or of scale when
// want is near zero (an error that crosses zero, a derivative that vanishes).
template <class T>
Approx approx(double want, double scale = 0.0) {
    return Approx(want).epsilon(rel_tol<T>()).margin(rel_tol<T>() * scale);
}

}  // namespace sloop_test::scalars
