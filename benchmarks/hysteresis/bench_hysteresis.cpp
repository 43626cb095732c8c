// Cost of hysteresis in the sampled loop: ISE of the paper's loop (PID at
// 100 kHz, converter, 0..180 V, 100 Hz PWM, 20 ms) with the linear plant,
// with a Bouc-Wen or a 10-play Prandtl-Ishlinskii element in front, and with
// inverse PI + PI; then the per-sample cost of the operators alone.
// Compare time_per_step between rows of one run.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/hammerstein_plant.hpp>
#include <sloop/hysteresis/prandtl_ishlinskii.hpp>
#include <sloop/reference/references.hpp>

#include <benchmark/benchmark.h>

#include "../support/paper_fixture.hpp"

namespace {
using namespace sloop;

using sloop_bench::paper_plant;

prandtl_ishlinskii<double, 10> pi10() {
    prandtl_ishlinskii<double, 10> pi;
    for (int i = 0; i < 10; ++i) {
        pi.thresholds(i) = 9.0 * i;
        pi.weights(i) = i == 0 ? 0.6 : 0.04;
    }
    return pi;
}

template <class P>
auto loop_with(const P& plant) {
    const pid<double> c{.kp = 2.0, .ki = 8000.0};
    return closed_loop(sloop_bench::paper_pwm(), c, sloop_bench::paper_drive(), plant);
}

constexpr horizon<double> h{.dt = 1e-5, .duration = 0.02};

void set_counters(benchmark::State& state, long long steps) {
    state.SetItemsProcessed(state.iterations() * steps);
    state.counters["time_per_step"] = benchmark::Counter(
        static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class P>
void bench_loop(benchmark::State& state, const P& plant) {
    const auto loop = loop_with(plant);
    for (auto _ : state) benchmark::DoNotOptimize(ise(loop, h));
    set_counters(state, h.steps());
}

void BM_loop_linear(benchmark::State& s) { bench_loop(s, paper_plant()); }
void BM_loop_bouc_wen(benchmark::State& s) {
    bench_loop(s, hammerstein(bouc_wen_hysteresis<double>{.d = 1.0, .alpha = 0.35, .beta = 0.02, .gamma = 0.006}, paper_plant()));
}
void BM_loop_pi10(benchmark::State& s) { bench_loop(s, hammerstein(pi10(), paper_plant())); }
void BM_loop_inverse_pi10_then_pi10(benchmark::State& s) {
    const auto pi = pi10();
    const auto inv = pi.inverse();
    bench_loop(s, hammerstein(hysteresis_cascade<decltype(inv), decltype(pi)>{inv, pi, 0.0, 180.0}, paper_plant()));
}

template <class H>
void bench_operator(benchmark::State& state, const H& op) {
    auto st = op.initial_state();
    const int n = 1000;
    for (auto _ : state) {
        double acc = 0.0;
        for (int k = 0; k < n; ++k) acc += op.update(st, 90.0 + 80.0 * ((k % 200) < 100 ? k % 100 : 100 - k % 100) / 100.0);
        benchmark::DoNotOptimize(acc);
    }
    set_counters(state, n);
}
void BM_operator_pi10(benchmark::State& s) { bench_operator(s, pi10()); }
void BM_operator_bouc_wen(benchmark::State& s) {
    bench_operator(s, bouc_wen_hysteresis<double>{.d = 1.0, .alpha = 0.35, .beta = 0.02, .gamma = 0.006});
}
}  // namespace

BENCHMARK(BM_loop_linear);
BENCHMARK(BM_loop_bouc_wen);
BENCHMARK(BM_loop_pi10);
BENCHMARK(BM_loop_inverse_pi10_then_pi10);
BENCHMARK(BM_operator_pi10);
BENCHMARK(BM_operator_bouc_wen);
