// Scenario B: evaluations per second of the tuning objective (the sampled
// ISE kernel, on double and on dual numbers), and the time to tune it with
// each policy. benchmarks/peers/run_peers.py compares with Octave and SciPy.
#include "scenario_b.hpp"

#include <sloop/core/dual.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/tune/tune.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

using namespace sloop;
using namespace sloop_bench;

static void objective_double(benchmark::State& state) {
    const auto loop = scenario_b_loop().with_controller(scenario_b_pid(18.7, 1.3e4, 0.0));
    for (auto _ : state) {
        auto l = loop;
        benchmark::DoNotOptimize(l);
        benchmark::DoNotOptimize(ise(l, scenario_b_horizon));
    }
    state.counters["evaluations/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations() * scenario_b_horizon.steps()),
                                                   benchmark::Counter::kIsRate);
}
BENCHMARK(objective_double);

static void objective_dual_gradient(benchmark::State& state) {
    using d3 = dual<double, 3>;
    const auto base = scenario_b_loop();
    const auto loop = base.with_controller(scenario_b_pid<d3>(d3::variable(18.7, 0), d3::variable(1.3e4, 1), d3::variable(1e-5, 2)));
    for (auto _ : state) {
        auto l = loop;
        benchmark::DoNotOptimize(l);
        benchmark::DoNotOptimize(ise(l, scenario_b_horizon));
    }
    state.counters["evaluations/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(objective_dual_gradient);

// Counters of every tuning row; benchmarks/peers/run_peers.py reads them
// (the gains, so that the peers can evaluate their cost at sloop's optimum).
static void report(benchmark::State& state, long evaluations, double cost, double start_cost,
                   const Eigen::Vector3d& gains) {
    state.counters["evaluations"] = static_cast<double>(evaluations);
    state.counters["ise"] = cost;
    // +inf when the start fails the stability constraint: JSON has no inf, so -1
    state.counters["start_ise"] = std::isfinite(start_cost) ? start_cost : -1.0;
    state.counters["kp"] = gains(0);
    state.counters["ki"] = gains(1);
    state.counters["kd"] = gains(2);
}

template <class Run>
static void time_tuning(benchmark::State& state, const Run& run) {
    decltype(run()) t{};
    for (auto _ : state) {
        const auto r = run();
        benchmark::DoNotOptimize(r.cost);  // the const overload: GCC's "+m,r" form garbled a member here
        t = r;
    }
    report(state, t.evaluations, t.cost, t.start_cost, Eigen::Vector3d(t.controller.kp, t.controller.ki, t.controller.kd));
}

template <class Policy>
static void tune_with(benchmark::State& state, Policy policy) {
    const auto loop = scenario_b_loop();
    time_tuning(state, [&] { return tune(loop, scenario_b_horizon, policy, scenario_b_lower, scenario_b_upper); });
}

// The same tuning without the sampled-stability constraint (the cost alone,
// +inf only when it diverges): the exact problem the peers solve, from the
// same start. With the constraint, the start (2, 8, 5) is rejected and sloop
// starts from gains shrunk towards zero instead. The second start, (1, 1e3,
// 1e-4), is stable: there the cost is smooth and the peers' ISE agrees with
// sloop's to ~1e-12, so the Nelder-Mead runs can be compared step for step.
template <class Policy>
static void tune_unconstrained_with(benchmark::State& state, Policy policy, double kp = 2, double ki = 8,
                                    double kd = 5) {
    const auto loop = scenario_b_loop().with_controller(scenario_b_pid(kp, ki, kd));
    const auto cost = value_only([](const auto& l) { return ise(l, scenario_b_horizon); });
    time_tuning(state, [&] { return tune(loop, cost, policy, scenario_b_lower, scenario_b_upper); });
}

BENCHMARK_CAPTURE(tune_with, nelder_mead, nelder_mead{})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_with, nelder_mead_adaptive, nelder_mead{.adaptive = true})->Unit(benchmark::kMillisecond);
// fminsearch's rules, as the peers run them: its initial simplex (5 % of x0,
// 0.00025 for zeros), one simplex (no restart), TolX 1e-6, TolFun 1e-8.
BENCHMARK_CAPTURE(tune_with, nelder_mead_fminsearch_rules,
                  nelder_mead{.tol_x = 1e-6, .tol_f = 1e-8, .max_restarts = 0, .steps_from_box = false})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_with, bfgs, bfgs{})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_with, bfgs_loose, bfgs{.tol_g = 1e-4, .max_iterations = 30})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_unconstrained_with, nelder_mead_fminsearch_rules,
                  nelder_mead{.tol_x = 1e-6, .tol_f = 1e-8, .max_restarts = 0, .steps_from_box = false})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tune_unconstrained_with, nelder_mead_fminsearch_rules_stable_start,
                  nelder_mead{.tol_x = 1e-6, .tol_f = 1e-8, .max_restarts = 0, .steps_from_box = false}, 1.0, 1e3, 1e-4)
    ->Unit(benchmark::kMillisecond);

// The peers' formulation exactly, with sloop's kernel and optimizer: no box
// for the policy (fminsearch has none), the gains clamped into the bounds
// inside the objective, z = gain / upper, J / J_start. tune() instead
// projects the simplex onto the box, where vertices on a bound flatten it.
static void clamped_objective_nelder_mead(benchmark::State& state, double kp, double ki, double kd) {
    const auto loop = scenario_b_loop();
    const Eigen::Vector3d upper = scenario_b_upper;
    const auto gains_of = [&](const Eigen::Vector3d& z) -> Eigen::Vector3d {
        return z.cwiseMax(0.0).cwiseMin(1.0).cwiseProduct(upper);
    };
    const auto cost_at = [&](const Eigen::Vector3d& g) {
        return ise(loop.with_controller(scenario_b_pid(g(0), g(1), g(2))), scenario_b_horizon);
    };
    const Eigen::Vector3d z0 = Eigen::Vector3d(kp, ki, kd).cwiseQuotient(upper).cwiseMax(0.0).cwiseMin(1.0);
    const nelder_mead policy{.tol_x = 1e-6, .tol_f = 1e-8, .max_restarts = 0, .steps_from_box = false};
    optimization_result<3> r;
    double j0 = 0.0;
    for (auto _ : state) {
        j0 = cost_at(gains_of(z0));
        const auto objective = [&](const Eigen::Vector3d& z) { return cost_at(gains_of(z)) / j0; };
        r = policy.minimize(objective, Eigen::Vector3d(z0));
        benchmark::DoNotOptimize(r.value);
    }
    report(state, r.evaluations + 1, r.value * j0, j0, gains_of(r.x));  // + 1: the start's J0
}
BENCHMARK_CAPTURE(clamped_objective_nelder_mead, fminsearch_rules, 2.0, 8.0, 5.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(clamped_objective_nelder_mead, fminsearch_rules_stable_start, 1.0, 1e3, 1e-4)
    ->Unit(benchmark::kMillisecond);
