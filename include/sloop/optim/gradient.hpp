#pragma once
// Value and gradient of an objective: exactly, by running it on dual numbers
// (or by its own gradient()), or -- only when asked -- by central differences.

#include <sloop/optim/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sloop {

enum class gradient_source {
    automatic,           // dual numbers through the objective, or its gradient()
    finite_differences,  // central differences, for objectives that are not generic
};

// f(x), with the exact gradient written into g.
template <int N, class F>
    requires DifferentiableObjective<F, N>
double value_and_gradient(const F& f, const vector<double, N>& x, vector<double, N>& g) {
    if constexpr (AutoDifferentiableObjective<F, N>) {
        const dual<double, N> r = f(seed(x));
        g = gradient_of(r);
        return r.value();
    } else {
        g = f.gradient(x);
        return static_cast<double>(f(x));
    }
}

// Central differences with a step balancing truncation (h^2) and rounding
// (eps/h) error: h = cbrt(eps) * max(1, |x_i|). Costs 2N evaluations.
template <int N, class F>
    requires Objective<F, N>
vector<double, N> central_difference_gradient(const F& f, const vector<double, N>& x) {
    const double base = std::cbrt(std::numeric_limits<double>::epsilon());
    vector<double, N> g;
    for (int i = 0; i < N; ++i) {
        const double h = base * std::max(1.0, std::abs(x(i)));
        vector<double, N> xp = x, xm = x;
        xp(i) += h;
        xm(i) -= h;
        g(i) = (static_cast<double>(f(xp)) - static_cast<double>(f(xm))) / (xp(i) - xm(i));
    }
    return g;
}

}  // namespace sloop
