#pragma once
// differential_evolution: DE/rand/1/bin (Storn & Price 1997, "Differential
// evolution -- a simple and efficient heuristic for global optimization over
// continuous spaces"), a population method for multimodal objectives. Each
// generation's trials are evaluated in one evaluate_all call, so a
// BatchObjective runs them side by side. Trials are projected into the box;
// +inf and NaN values (unstable candidates) rank below every finite value.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/optim/concepts.hpp>
#include <sloop/optim/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

namespace sloop {

struct differential_evolution {
    // population_size, max_generations, crossover_rate, differential_weight
    // and tolerance take ensmallen's DE defaults (ens::DE(100, 2000, 0.6, 0.8,
    // 1e-5)). ensmallen runs best/1/bin and stops when one generation's best
    // is within tolerance of the previous one's; this runs rand/1/bin (less
    // greedy, more robust on multimodal functions) and looks over
    // tolerance_window generations, since a population often goes a few
    // generations without a new best long before it has converged.
    int population_size = 100;       // NP; at least 4 (the target and three other members)
    long max_generations = 2000;
    double crossover_rate = 0.6;     // CR: probability that a coordinate comes from the mutant
    double differential_weight = 0.8;  // F: scale of the difference vector
    // Converged when the best value improved less than `tolerance` over the
    // last tolerance_window generations and the population's values span
    // less than `tolerance` (absolute, as ensmallen's).
    double tolerance = 1e-5;
    int tolerance_window = 10;
    long max_evaluations = 1000000;  // a generation that would exceed it is not started
    std::uint64_t seed = 5489;       // mt19937_64's default seed
    // Where a coordinate lacks a finite lower or upper bound, the initial
    // population is x0_i + s_i * normal, s_i = initial_spread * max(|x0_i|,
    // spread_floor) (projected into the box); with both bounds finite it is
    // uniform between them.
    double initial_spread = 1.0;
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
        return run<F, N>(f, detail::checked_start("differential_evolution", x0, bounds), bounds);
    }

    void validate() const {
        constexpr const char* who = "differential_evolution";
        if (population_size < 4)
            throw detail::parameter_error(who, "population_size", population_size,
                                          "at least 4 (the target and three distinct other members)");
        if (max_generations < 1)
            throw detail::parameter_error(who, "max_generations", static_cast<double>(max_generations), "a count >= 1");
        if (!(crossover_rate >= 0.0 && crossover_rate <= 1.0))
            throw detail::parameter_error(who, "crossover_rate", crossover_rate, "a probability in [0, 1]");
        if (!(differential_weight > 0.0 && differential_weight <= 2.0))
            throw detail::parameter_error(who, "differential_weight", differential_weight,
                                          "a weight in (0, 2] (Storn & Price's range)");
        detail::require_finite_non_negative(who, "tolerance", tolerance, "a finite value >= 0");
        if (tolerance_window < 1)
            throw detail::parameter_error(who, "tolerance_window", tolerance_window, "a count of generations >= 1");
        if (max_evaluations < 1)
            throw detail::parameter_error(who, "max_evaluations", static_cast<double>(max_evaluations), "a count >= 1");
        if (!(initial_spread > 0.0) || !std::isfinite(initial_spread))
            throw detail::parameter_error(who, "initial_spread", initial_spread, "a finite value > 0");
        if (!(spread_floor > 0.0) || !std::isfinite(spread_floor))
            throw detail::parameter_error(who, "spread_floor", spread_floor, "a finite value > 0");
    }

private:
    template <class F, int N>
    [[nodiscard]] optimization_result<N> run(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        const auto np = static_cast<std::size_t>(population_size);
        detail::seeded_random rng(seed);
        std::vector<vector<double, N>> pop(np), trial(np);
        std::vector<double> fpop(np), ftrial(np);
        // Best value at the end of each of the last tolerance_window + 1 generations (a ring).
        std::vector<double> history(static_cast<std::size_t>(tolerance_window) + 1);

        pop[0] = x0;  // the start is always a member: the result is never worse than it
        for (std::size_t k = 1; k < np; ++k) {
            for (int i = 0; i < N; ++i) {
                const double lo = b.lower(i), hi = b.upper(i);
                if (std::isfinite(lo) && std::isfinite(hi)) {
                    pop[k](i) = lo + rng.uniform() * (hi - lo);
                } else {
                    const double s = initial_spread * std::max(std::abs(x0(i)), spread_floor);
                    pop[k](i) = x0(i) + s * rng.normal();
                }
            }
            pop[k] = b.project(pop[k]);
        }

        optimization_result<N> res;
        evaluate_all<N>(f, std::span<const vector<double, N>>(pop), std::span<double>(fpop));
        res.evaluations = static_cast<long>(np);
        std::size_t best = 0;
        for (std::size_t k = 0; k < np; ++k) {
            fpop[k] = detail::rank_value(fpop[k]);
            if (fpop[k] < fpop[best]) best = k;
        }
        const auto finish = [&](bool converged, stop_reason why) {
            res.x = pop[best];
            res.value = fpop[best];
            res.converged = converged;
            res.reason = std::isfinite(fpop[best]) ? why : stop_reason::non_finite_start;
            if (!std::isfinite(fpop[best])) res.converged = false;
            return res;
        };
        // A population with no finite member has no direction to evolve in.
        if (!std::isfinite(fpop[best])) return finish(false, stop_reason::non_finite_start);

        const auto window = static_cast<std::size_t>(tolerance_window);
        history[0] = fpop[best];
        const int n_pop = population_size;
        while (true) {
            if (res.iterations >= max_generations) return finish(false, stop_reason::max_iterations);
            if (res.evaluations + population_size > max_evaluations) return finish(false, stop_reason::max_evaluations);

            // Mutant r1 + F (r2 - r3) from three distinct members other than
            // the target; binomial crossover keeps at least one mutant
            // coordinate (j_rand) so the trial differs from the target.
            for (int t = 0; t < n_pop; ++t) {
                int r1 = 0, r2 = 0, r3 = 0;
                do r1 = rng.index(n_pop); while (r1 == t);
                do r2 = rng.index(n_pop); while (r2 == t || r2 == r1);
                do r3 = rng.index(n_pop); while (r3 == t || r3 == r1 || r3 == r2);
                const auto& a = pop[static_cast<std::size_t>(r1)];
                const auto& p2 = pop[static_cast<std::size_t>(r2)];
                const auto& p3 = pop[static_cast<std::size_t>(r3)];
                const auto& target = pop[static_cast<std::size_t>(t)];
                const int j_rand = rng.index(N);
                vector<double, N> y = target;
                for (int j = 0; j < N; ++j)
                    if (j == j_rand || rng.uniform() < crossover_rate) y(j) = a(j) + differential_weight * (p2(j) - p3(j));
                trial[static_cast<std::size_t>(t)] = b.project(y);
            }
            evaluate_all<N>(f, std::span<const vector<double, N>>(trial), std::span<double>(ftrial));
            res.evaluations += population_size;
            ++res.iterations;

            // Selection: a trial no worse than its target replaces it (ties
            // move the population across plateaus, as in Storn & Price).
            for (std::size_t k = 0; k < np; ++k) {
                const double v = detail::rank_value(ftrial[k]);
                if (v <= fpop[k]) {
                    pop[k] = trial[k];
                    fpop[k] = v;
                    if (v < fpop[best]) best = k;
                }
            }

            const auto g = static_cast<std::size_t>(res.iterations);
            history[g % (window + 1)] = fpop[best];
            if (g >= window && history[(g - window) % (window + 1)] - fpop[best] < tolerance) {
                // A stalled best alone is not convergence: a strong x0 in a
                // scattered population stalls too. The members must agree.
                const double worst = *std::max_element(fpop.begin(), fpop.end());
                if (worst - fpop[best] < tolerance) return finish(true, stop_reason::tolerance);
            }
        }
    }
};

static_assert(Optimizer<differential_evolution>, "differential_evolution is an Optimizer policy");

}  // namespace sloop
