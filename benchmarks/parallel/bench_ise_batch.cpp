// Candidates per second of the sampled ISE of the scenario-B loop (the
// paper's piezo stage, PID, converter and 0..180 V amplifier, 20 ms of PWM
// at 100 kHz): one candidate gain set at a time with the scalar ise (the
// baseline, measured in the same run), W at a time in the lanes of
// ise_batch (W = 4, 8, 16, 32 and the default), and the lanes on two
// threads. Ratios: items_per_second of a batch row over the scalar row
// (docs/parallel.md, issue 13's targets).

#include <sloop/parallel/batch.hpp>

#include "../support/paper_fixture.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

using candidate = sloop::vector<double, 3>;

std::vector<candidate> candidates(std::size_t n) {
    std::mt19937_64 g(20261224);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<candidate> c(n);
    for (auto& x : c) x = candidate(20.0 * u(g), 2e4 * u(g), 1e-3 * u(g));
    return c;
}

const auto loop = sloop_bench::scenario_b_loop();
constexpr sloop::horizon<double> h = sloop_bench::scenario_b_horizon;

void BM_ise_scalar(benchmark::State& state) {
    const auto c = candidates(static_cast<std::size_t>(state.range(0)));
    for (auto _ : state) {
        double sum = 0.0;
        for (const auto& x : c) sum += sloop::ise(loop.with_controller(loop.controller.with_parameters(x)), h);
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

template <int W>
void BM_ise_batch(benchmark::State& state) {
    const auto c = candidates(static_cast<std::size_t>(state.range(0)));
    const sloop::batch_options opt{.threads = static_cast<int>(state.range(1))};
    for (auto _ : state) {
        const auto j = sloop::ise_batch<W>(loop, std::span<const candidate>(c), h, opt);
        benchmark::DoNotOptimize(j.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(BM_ise_scalar)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<4>)->Args({64, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<8>)->Args({64, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<32>)->Args({64, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<16>)->Args({64, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<8>)->Args({1000, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<8>)->Args({1000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<sloop::default_batch_lanes>)->Name("BM_ise_batch<default_batch_lanes>")->Args({1000, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ise_batch<sloop::default_batch_lanes>)->Name("BM_ise_batch<default_batch_lanes>")->Args({1000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
