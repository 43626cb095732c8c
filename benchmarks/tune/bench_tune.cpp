// Scenario B: evaluations per second of the tuning objective (the sampled
// ISE kernel, on double and on dual numbers), and the time to tune it with
// each policy. benchmarks/peers/run_tuning_peers.sh compares with Octave and SciPy.
#include "scenario_b.hpp"

#include <sloop/core/dual.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/tune/tune.hpp>

#include <benchmark/benchmark.h>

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

template <class Policy>
static void tune_with(benchmark::State& state, Policy policy) {
    const auto loop = scenario_b_loop();
    long evaluations = 0;
    double cost = 0.0;
    for (auto _ : state) {
        const auto t = tune(loop, scenario_b_horizon, policy, scenario_b_lower, scenario_b_upper);
        benchmark::DoNotOptimize(t.cost);
        evaluations = t.evaluations;
        cost = t.cost;
    }
    state.counters["evaluations"] = static_cast<double>(evaluations);
    state.counters["ise"] = cost;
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
