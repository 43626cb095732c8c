#pragma once
// The concepts of the optimizer layer: what an objective offers (a value, or
// a value and a gradient) decides which policies accept it, and an Optimizer
// is any policy with minimize(f, x0) and minimize(f, x0, box) -- the shape of
// ensmallen's Optimize(f, x), checked by the compiler.

#include <sloop/core/dual.hpp>
#include <sloop/core/types.hpp>
#include <sloop/optim/bounds.hpp>
#include <sloop/optim/result.hpp>

#include <concepts>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <type_traits>

namespace sloop {

// ---- objectives ------------------------------------------------------------

// f(x) -> double at a fixed-size point.
template <class F, int N>
concept Objective = std::invocable<const F&, const vector<double, N>&> &&
                    std::convertible_to<std::invoke_result_t<const F&, const vector<double, N>&>, double>;

// Written generically over its scalar, so that running it on dual numbers
// gives the exact gradient (the kernel's blocks are all scalar-generic). The
// result must BE a dual: a function of a plain Eigen vector also "accepts"
// dual vectors through Eigen's converting constructor, and returns a double.
template <class F, int N>
concept AutoDifferentiableObjective =
    Objective<F, N> && std::invocable<const F&, const vector<dual<double, N>, N>&> &&
    std::same_as<std::remove_cvref_t<std::invoke_result_t<const F&, const vector<dual<double, N>, N>&>>,
                 dual<double, N>>;

// Supplies its own gradient beside its value.
template <class F, int N>
concept ExplicitGradientObjective = Objective<F, N> && requires(const F& f, const vector<double, N>& x) {
    { f.gradient(x) } -> std::convertible_to<vector<double, N>>;
};

template <class F, int N>
concept DifferentiableObjective = AutoDifferentiableObjective<F, N> || ExplicitGradientObjective<F, N>;

// Evaluates many points in one call (a population's generation, a simplex's
// first vertices), so that an objective which can run candidates side by
// side -- in SIMD lanes, on threads, over MPI ranks (parallel/) -- does:
// f.evaluate_batch(xs, values) writes values[i] = f(xs[i]).
template <class F, int N>
concept BatchObjective =
    Objective<F, N> && requires(const F& f, std::span<const vector<double, N>> xs, std::span<double> values) {
        f.evaluate_batch(xs, values);
    };

// What a policy calls for a batch of points: the objective's own
// evaluate_batch where it has one, one call per point otherwise.
template <int N, class F>
    requires Objective<F, N>
void evaluate_all(const F& f, std::span<const vector<double, N>> xs, std::span<double> values) {
    if (xs.size() != values.size())
        throw std::invalid_argument("evaluate_all: values must have one entry per point of xs");
    if constexpr (BatchObjective<F, N>) {
        f.evaluate_batch(xs, values);
    } else {
        for (std::size_t i = 0; i < xs.size(); ++i) values[i] = static_cast<double>(f(xs[i]));
    }
}

// ---- results and policies ----------------------------------------------------

template <class R, int N>
concept OptimizationResult = requires(const R& r) {
    { r.x } -> std::convertible_to<vector<double, N>>;
    { r.value } -> std::convertible_to<double>;
    { r.evaluations } -> std::convertible_to<long>;
    { r.converged } -> std::convertible_to<bool>;
    { r.reason } -> std::convertible_to<stop_reason>;
};

namespace detail {
// The objective an Optimizer is checked against when none is named.
struct probe_objective {
    template <class V>
    auto operator()(const V& x) const {
        return x.squaredNorm();
    }
};
}  // namespace detail

template <class O, class F, int N>
concept UnboundedOptimizerFor = requires(const O& o, const F& f, const vector<double, N>& x0) {
    { o.minimize(f, x0) } -> OptimizationResult<N>;
};

template <class O, class F, int N>
concept BoundedOptimizerFor = requires(const O& o, const F& f, const vector<double, N>& x0, const box<N>& b) {
    { o.minimize(f, x0, b) } -> OptimizationResult<N>;
};

// A policy that minimizes f from x0, with and without box bounds.
template <class O, class F = detail::probe_objective, int N = 2>
concept Optimizer = Objective<F, N> && UnboundedOptimizerFor<O, F, N> && BoundedOptimizerFor<O, F, N>;

}  // namespace sloop
