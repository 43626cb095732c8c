#pragma once
// multi_start: any local policy run from several start points, keeping the
// best result -- the cheap way to a global minimum when the basins are few
// and wide enough that some start lands in the right one. The starts are x0
// and starts - 1 points of a seeded Latin hypercube over the coordinates
// with two finite bounds (x0 perturbed by a normal step on the others); all
// are first evaluated in one evaluate_all call, to order them and to leave
// out those where the objective is not finite. The result is the best run's,
// with the evaluations of the starts and of every run summed (each run
// evaluates its own start again) and restarts = the number of runs.
//
// A class template and a function template cannot share a name, so the
// policy is multi_start_policy<Policy> and multi_start(policy, n) makes one.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/optim/concepts.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/optim/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace sloop {

template <class Policy>
struct multi_start_policy {
    Policy policy;              // the local search run from each start
    int starts = 10;            // start points, x0 included
    std::uint64_t seed = 5489;  // of the start points (and of each run, where Policy has a seed: seed + run)
    // Runs from the `keep` starts with the lowest values; 0 runs from all of
    // them (those with a finite value). Running all is the default: a start's
    // own value says little about where its basin leads -- on Rastrigin the
    // start nearest the global minimum is often high on its basin's wall.
    int keep = 0;
    // Coordinates without two finite bounds: start_i = x0_i + s_i * normal,
    // s_i = spread * max(|x0_i|, spread_floor), projected into the box.
    double spread = 1.0;
    double spread_floor = 1.0;

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        return minimize(f, x0, box<N>::unbounded());
    }

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& bounds) const {
        validate();
        return run<F, N>(f, detail::checked_start("multi_start", x0, bounds), bounds);
    }

    void validate() const {
        constexpr const char* who = "multi_start";
        if (starts < 1) throw detail::parameter_error(who, "starts", starts, "a count >= 1 (x0 included)");
        if (keep < 0 || keep > starts)
            throw detail::parameter_error(who, "keep", keep, "0 (run from every start) or a count <= starts");
        if (!(spread > 0.0) || !std::isfinite(spread))
            throw detail::parameter_error(who, "spread", spread, "a finite value > 0");
        if (!(spread_floor > 0.0) || !std::isfinite(spread_floor))
            throw detail::parameter_error(who, "spread_floor", spread_floor, "a finite value > 0");
    }

    // The start points: x0, then a Latin hypercube of starts - 1 points
    // (each two-sided coordinate's range cut in starts - 1 equal strata, one
    // point in each, the strata paired across coordinates by seeded
    // permutations).
    template <int N>
    [[nodiscard]] std::vector<vector<double, N>> start_points(const vector<double, N>& x0, const box<N>& b) const {
        const auto n = static_cast<std::size_t>(starts);
        std::vector<vector<double, N>> xs(n, x0);
        if (n == 1) return xs;
        detail::seeded_random rng(seed);
        const std::size_t m = n - 1;
        std::vector<std::size_t> perm(m);
        for (int i = 0; i < N; ++i) {
            const double lo = b.lower(i), hi = b.upper(i);
            if (std::isfinite(lo) && std::isfinite(hi)) {
                std::iota(perm.begin(), perm.end(), std::size_t{0});
                for (std::size_t k = m - 1; k > 0; --k)  // Fisher-Yates
                    std::swap(perm[k], perm[static_cast<std::size_t>(rng.index(static_cast<int>(k + 1)))]);
                for (std::size_t k = 0; k < m; ++k)
                    xs[k + 1](i) = lo + (hi - lo) * (static_cast<double>(perm[k]) + rng.uniform()) / static_cast<double>(m);
            } else {
                const double s = spread * std::max(std::abs(x0(i)), spread_floor);
                for (std::size_t k = 0; k < m; ++k) xs[k + 1](i) = x0(i) + s * rng.normal();
            }
        }
        for (auto& x : xs) x = b.project(x);
        return xs;
    }

private:
    template <class F, int N>
    [[nodiscard]] optimization_result<N> run(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        const std::vector<vector<double, N>> xs = start_points<N>(x0, b);
        const auto n = xs.size();
        std::vector<double> fs(n);
        evaluate_all<N>(f, std::span<const vector<double, N>>(xs), std::span<double>(fs));

        optimization_result<N> res;
        res.evaluations = static_cast<long>(n);
        // Order the starts by value (ties by index); non-finite ones are not run.
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t{0});
        for (auto& v : fs) v = detail::rank_value(v);
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t c) { return fs[a] < fs[c] || (fs[a] == fs[c] && a < c); });
        res.x = xs[order[0]];
        res.value = fs[order[0]];
        if (!std::isfinite(res.value)) {
            res.converged = false;
            res.reason = stop_reason::non_finite_start;
            return res;
        }

        const std::size_t runs = keep > 0 ? static_cast<std::size_t>(keep) : n;
        const double start_value = res.value;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t r = 0; r < runs && r < n; ++r) {
            const std::size_t k = order[r];
            if (!std::isfinite(fs[k])) break;  // sorted: the rest are non-finite too
            Policy p = policy;
            // Each run its own stream, where the policy draws from one.
            if constexpr (requires { p.seed = seed; })
                p.seed = static_cast<std::remove_cvref_t<decltype(p.seed)>>(seed + static_cast<std::uint64_t>(r + 1));
            const auto one = p.minimize(f, xs[k], b);
            res.evaluations += static_cast<long>(one.evaluations);
            if constexpr (requires { one.gradient_evaluations; })
                res.gradient_evaluations += static_cast<long>(one.gradient_evaluations);
            if constexpr (requires { one.iterations; }) res.iterations += static_cast<long>(one.iterations);
            ++res.restarts;
            const double v = detail::rank_value(static_cast<double>(one.value));
            if (res.restarts == 1 || v < best) {
                best = v;
                res.x = one.x;
                res.value = v;
                res.converged = static_cast<bool>(one.converged);
                res.reason = static_cast<stop_reason>(one.reason);
            }
        }
        if (!(best <= start_value)) {
            // Every run ended above the best start (a policy that reports its
            // last point, not its best): the start is the answer found.
            res.x = xs[order[0]];
            res.value = start_value;
            res.converged = false;
        }
        return res;
    }
};

// multi_start(nelder_mead{}, 20): the policy run from x0 and 19 more starts.
template <class Policy>
[[nodiscard]] multi_start_policy<Policy> multi_start(Policy policy, int starts, std::uint64_t seed = 5489) {
    return multi_start_policy<Policy>{std::move(policy), starts, seed};
}

static_assert(Optimizer<multi_start_policy<nelder_mead>>, "multi_start_policy is an Optimizer policy");

}  // namespace sloop
