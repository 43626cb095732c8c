#pragma once
// Sweeps on the batched path (parallel/batch.hpp):
// - plant_batch: one loop's cost around each of many plants, W plants in
//   the lanes of one recursion (plant_lanes), the groups over threads;
// - monte_carlo: the distribution of a cost over n sampled plants (mean,
//   spread, quantiles, worst), the sampler called with the plant's index so
//   that the answer does not depend on the thread count;
// - cost_map: a cost over a grid of two controller parameters, the
//   companion of analysis/stability_map, which runs here on threads too.

#include <sloop/analysis/stability_map.hpp>
#include <sloop/parallel/batch.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/sim/stepper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sloop {

// W linear plants of the same sizes stepped as one, each lane its own
// plant: the exact ZOH of each (computed in double), packed lane by lane.
template <int W, int Nx, int Nu, int Ny>
struct plant_lanes {
    using scalar_type = lanes<double, W>;
    using state_type = vector<scalar_type, Nx>;
    static constexpr int states = Nx;
    static constexpr int inputs = Nu;
    static constexpr int outputs = Ny;
    static constexpr bool lane_safe = true;

    std::array<state_space<double, Nx, Nu, Ny>, static_cast<std::size_t>(W)> plants{};

    [[nodiscard]] state_type initial_state() const { return state_type::Zero(); }

    // The continuous model in lanes (what RK4 or an analysis would see).
    [[nodiscard]] state_type derivative(const state_type& x, const vector<scalar_type, Nu>& u) const {
        return pack(&state_space<double, Nx, Nu, Ny>::A) * x + pack(&state_space<double, Nx, Nu, Ny>::B) * u;
    }
    [[nodiscard]] vector<scalar_type, Ny> output(const state_type& x, const vector<scalar_type, Nu>& u) const {
        return pack(&state_space<double, Nx, Nu, Ny>::C) * x + pack(&state_space<double, Nx, Nu, Ny>::D) * u;
    }

    // The loop's stepper: each lane's exact zero-order hold at dt.
    [[nodiscard]] zoh_stepper<scalar_type, Nx, Nu, Ny> sampled(double dt) const {
        std::array<discrete_state_space<double, Nx, Nu, Ny>, static_cast<std::size_t>(W)> d;
        for (std::size_t i = 0; i < d.size(); ++i) d[i] = zoh(plants[i], dt);
        zoh_stepper<scalar_type, Nx, Nu, Ny> s;
        s.A = pack_from(d, &discrete_state_space<double, Nx, Nu, Ny>::A);
        s.B = pack_from(d, &discrete_state_space<double, Nx, Nu, Ny>::B);
        s.C = pack_from(d, &discrete_state_space<double, Nx, Nu, Ny>::C);
        s.D = pack_from(d, &discrete_state_space<double, Nx, Nu, Ny>::D);
        s.feedthrough = std::any_of(d.begin(), d.end(), [](const auto& m) { return !m.D.isZero(0.0); });
        return s;
    }

    void validate() const {
        for (const auto& p : plants) p.validate();
    }

private:
    template <class Array, class M>
    static auto pack_from(const Array& models, M member) {
        using Mat = std::remove_cvref_t<decltype(models[0].*member)>;
        matrix<scalar_type, Mat::RowsAtCompileTime, Mat::ColsAtCompileTime> r;
        for (int i = 0; i < Mat::RowsAtCompileTime; ++i)
            for (int j = 0; j < Mat::ColsAtCompileTime; ++j)
                for (int lane = 0; lane < W; ++lane) r(i, j).set(lane, (models[static_cast<std::size_t>(lane)].*member)(i, j));
        return r;
    }
    template <class M>
    auto pack(M member) const {
        return pack_from(plants, member);
    }
};

namespace detail {

template <class P>
concept PackablePlant = requires {
    requires std::same_as<P, state_space<double, P::states, P::inputs, P::outputs>>;
};

}  // namespace detail

// cost(loop.with_plant(plants[i])) for each plant (all of the loop's plant
// type); state_space<double> plants of a lane-safe loop run W per recursion.
template <int W = default_batch_lanes, ClosedLoop L, class Cost>
void plant_batch(const L& loop, std::span<const typename L::plant_type> plants, const Cost& cost,
                 std::span<double> costs, batch_options opt = {}) {
    using P = typename L::plant_type;
    detail::require_batch_sizes("plant_batch", plants.size(), costs.size());
    detail::require_batch_options("plant_batch", opt);
    const auto n = static_cast<long long>(plants.size());
    if (n == 0) return;
    if constexpr (detail::PackablePlant<P> && detail::loop_is_lane_safe<L> && W > 1) {
        detail::for_each_group((n + W - 1) / W, opt, [&] {
            auto lane_loop = loop.with_plant(plant_lanes<W, P::states, P::inputs, P::outputs>{});
            return [&, lane_loop = std::move(lane_loop)](long long g) mutable {
                const long long first = g * W;
                const int used = static_cast<int>(std::min<long long>(W, n - first));
                for (int lane = 0; lane < W; ++lane)  // a short last group repeats its last plant
                    lane_loop.plant.plants[static_cast<std::size_t>(lane)] =
                        plants[static_cast<std::size_t>(first + std::min(lane, used - 1))];
                const auto j = cost(std::as_const(lane_loop));
                for (int lane = 0; lane < used; ++lane)
                    costs[static_cast<std::size_t>(first + lane)] = detail::finite_or_inf(j[lane]);
            };
        });
    } else {
        detail::for_each_group(n, opt, [&] {
            auto one = loop;
            return [&, one = std::move(one)](long long i) mutable {
                one.plant = plants[static_cast<std::size_t>(i)];
                costs[static_cast<std::size_t>(i)] = detail::finite_or_inf(static_cast<double>(cost(std::as_const(one))));
            };
        });
    }
}

// The distribution of a cost over sampled plants. Costs of +inf (loops
// that diverge) count in the quantiles and the worst case, and make the
// mean and the spread +inf: a robust design must not hide them.
struct cost_distribution {
    std::vector<double> costs;  // by plant index
    double mean = 0.0;
    double stddev = 0.0;  // sample standard deviation (n - 1)
    double best = 0.0;
    double worst = 0.0;
    long long diverged = 0;  // plants whose loop diverged (cost +inf)

    // The p-quantile, 0 <= p <= 1, by linear interpolation between order
    // statistics (the definition numpy.quantile and MATLAB's quantile use
    // by default: position p (n - 1)).
    [[nodiscard]] double quantile(double p) const {
        if (!(p >= 0.0 && p <= 1.0))
            throw detail::parameter_error("cost_distribution::quantile", "p", p, "a probability in [0, 1]");
        if (costs.empty()) throw std::invalid_argument("cost_distribution::quantile: the distribution is empty");
        std::vector<double> s = costs;
        std::sort(s.begin(), s.end());
        const double pos = p * static_cast<double>(s.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(pos));
        const std::size_t hi = std::min(lo + 1, s.size() - 1);
        const double f = pos - static_cast<double>(lo);
        if (f == 0.0 || s[lo] == s[hi]) return s[lo];
        return s[lo] + f * (s[hi] - s[lo]);
    }
};

[[nodiscard]] inline cost_distribution summarize_costs(std::vector<double> costs) {
    cost_distribution d;
    d.costs = std::move(costs);
    if (d.costs.empty()) return d;
    const auto n = static_cast<double>(d.costs.size());
    double sum = 0.0;
    d.best = std::numeric_limits<double>::infinity();
    d.worst = -std::numeric_limits<double>::infinity();
    for (double c : d.costs) {
        sum += c;
        d.best = std::min(d.best, c);
        d.worst = std::max(d.worst, c);
        d.diverged += std::isinf(c) ? 1 : 0;
    }
    d.mean = sum / n;
    if (d.diverged > 0) {
        d.stddev = std::numeric_limits<double>::infinity();
    } else if (d.costs.size() > 1) {
        double ss = 0.0;
        for (double c : d.costs) ss += (c - d.mean) * (c - d.mean);
        d.stddev = std::sqrt(ss / (n - 1.0));
    }
    return d;
}

// n plants from sampler(i), i = 0 .. n - 1 (derive any randomness from i,
// e.g. a generator seeded with (seed, i), so that plant i is the same
// whatever the thread count), each closed by the loop's controller and
// drive, each costed by cost (e.g. [&](const auto& l) { return ise(l, h); }).
template <int W = default_batch_lanes, ClosedLoop L, class Sampler, class Cost>
[[nodiscard]] cost_distribution monte_carlo(const L& loop, const Sampler& sampler, long long n, const Cost& cost,
                                            batch_options opt = {}) {
    using P = typename L::plant_type;
    static_assert(std::is_convertible_v<std::invoke_result_t<const Sampler&, long long>, P>,
                  "monte_carlo: sampler(i) must return a plant of the loop's plant type");
    if (n < 0) throw detail::parameter_error("monte_carlo", "n", static_cast<double>(n), "a plant count >= 0");
    std::vector<P> plants;
    plants.reserve(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) plants.push_back(sampler(i));
    std::vector<double> costs(plants.size());
    plant_batch<W>(loop, std::span<const P>(plants), cost, std::span<double>(costs), opt);
    return summarize_costs(std::move(costs));
}

// A cost over a grid of two of the controller's parameters (indices into
// parameters(), e.g. 0 and 1 for a pid's kp and ki), the others as in the
// loop. costs[r * values1.size() + c] is the cost at (values1[c], values2[r]),
// the order of stability_map.
struct cost_map_result {
    int parameter1 = 0, parameter2 = 1;
    std::vector<double> values1, values2;
    std::vector<double> costs;
    [[nodiscard]] double at(std::size_t c, std::size_t r) const { return costs.at(r * values1.size() + c); }
};

template <int W = default_batch_lanes, ClosedLoop L, class Cost>
    requires Tunable<typename L::controller_type>
[[nodiscard]] cost_map_result cost_map(const L& loop, int parameter1, const std::vector<double>& values1,
                                       int parameter2, const std::vector<double>& values2, const Cost& cost,
                                       batch_options opt = {}) {
    using C = typename L::controller_type;
    constexpr int P = C::parameter_count;
    const auto check = [](const char* name, int k) {
        if (k < 0 || k >= P)
            throw detail::parameter_error("cost_map", name, k,
                                          "an index into the controller's parameters, 0 .. " + std::to_string(P - 1));
    };
    check("parameter1", parameter1);
    check("parameter2", parameter2);
    if (parameter1 == parameter2)
        throw detail::parameter_error("cost_map", "parameter2", parameter2,
                                      "a parameter other than parameter1 = " + std::to_string(parameter1));
    const parameters_of<C> base = loop.controller.parameters().template cast<double>();
    std::vector<parameters_of<C>> grid;
    grid.reserve(values1.size() * values2.size());
    for (double b : values2)
        for (double a : values1) {
            parameters_of<C> p = base;
            p(parameter1) = a;
            p(parameter2) = b;
            grid.push_back(p);
        }
    cost_map_result r{parameter1, parameter2, values1, values2, {}};
    r.costs = cost_batch<W>(loop, std::span<const parameters_of<C>>(grid), cost, opt);
    return r;
}

// analysis/stability_map with its rows (values2) on the threads of opt:
// the same points in the same order, whatever the thread count.
template <class L>
[[nodiscard]] std::vector<stability_point> stability_map(const L& loop, double pid<double>::*g1,
                                                         const std::vector<double>& values1, double pid<double>::*g2,
                                                         const std::vector<double>& values2, double dt,
                                                         batch_options opt) {
    detail::require_batch_options("stability_map", opt);
    (void)stability_map(loop, g1, std::vector<double>{}, g2, std::vector<double>{}, dt);  // its argument checks
    std::vector<stability_point> out(values1.size() * values2.size());
    detail::for_each_group(static_cast<long long>(values2.size()), opt, [&] {
        return [&](long long r) {
            const auto row = stability_map(loop, g1, values1, g2, std::vector<double>{values2[static_cast<std::size_t>(r)]}, dt);
            std::copy(row.begin(), row.end(), out.begin() + r * static_cast<long long>(values1.size()));
        };
    });
    return out;
}

}  // namespace sloop
