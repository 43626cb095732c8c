// margins() of the paper's loop (continuous PI, and the tuned scenario B
// sampled at 100 kHz) and of a 6-state loop (three resonant sections in
// series under PI), with the margins as counters, so that
// benchmarks/peers/run_peers.py can set them beside Octave's margin on the
// same loops in one run (issue 11: 100x faster, agreeing to 1e-8).

#include <benchmark/benchmark.h>

#include <sloop/frequency/margins.hpp>
#include <sloop/reference/references.hpp>

#include <limits>

#include "../support/paper_fixture.hpp"

namespace {

using namespace sloop;

using sloop_bench::paper_plant;

// w^2 / (s^2 + 2 zeta w s + w^2) three times, w = 1e3, 5e3, 2e4 rad/s and
// zeta = 0.05, 0.02, 0.1: x = [x1 x1' x2 x2' x3 x3'], each section driven by
// the previous one's output (the same matrices as octave_peers.m).
state_space<double, 6, 1, 1> resonant_plant() {
    const double w[3] = {1e3, 5e3, 2e4}, z[3] = {0.05, 0.02, 0.1};
    state_space<double, 6, 1, 1> p;
    p.A.setZero();
    p.B.setZero();
    p.C.setZero();
    for (int i = 0; i < 3; ++i) {
        p.A(2 * i, 2 * i + 1) = 1.0;
        p.A(2 * i + 1, 2 * i) = -w[i] * w[i];
        p.A(2 * i + 1, 2 * i + 1) = -2.0 * z[i] * w[i];
        if (i > 0) p.A(2 * i + 1, 2 * i - 2) = w[i] * w[i];  // driven by section i-1's x
    }
    p.B(1) = w[0] * w[0];
    p.C(4) = 1.0;
    return p;
}

pid<double> pi(double kp, double ki, double tf = 0.0) {
    pid<double> c;
    c.kp = kp;
    c.ki = ki;
    c.filter_time = tf;
    return c;
}

template <class L>
void run(benchmark::State& state, const L& loop, double dt) {
    stability_margins m;
    for (auto _ : state) {
        m = dt > 0.0 ? margins(loop, dt) : margins(loop);
        benchmark::DoNotOptimize(m.gain_margin);
    }
    state.counters["gm"] = m.gain_margin;
    state.counters["pm"] = m.phase_margin;
    state.counters["wpc"] = m.phase_crossover;
    state.counters["wgc"] = m.gain_crossover;
    // Octave's margin takes 180 + arg L in (0, 360] at every gain crossover
    // and returns the smallest, so a margin of -5 degrees reads as 355 there;
    // the same choice made on sloop's list, for the comparison
    double pm360 = 180.0, w360 = std::numeric_limits<double>::quiet_NaN();
    for (const auto& c : m.phase_margins) {
        const double v = c.margin <= 0.0 ? c.margin + 360.0 : c.margin;
        if (v < pm360) pm360 = v, w360 = c.frequency;
    }
    state.counters["pm_octave"] = pm360;
    state.counters["wgc_octave"] = w360;
}

void BM_margins_paper_pi(benchmark::State& state) {
    run(state, closed_loop(step<double>{1e-6}, pi(sloop_bench::table2_kp, sloop_bench::table2_ki), gain<double>{sloop_bench::converter}, paper_plant()), 0.0);
}
void BM_margins_paper_tuned_100khz(benchmark::State& state) {
    run(state, closed_loop(step<double>{1e-6}, pi(sloop_bench::scenario_b_tuned_kp, sloop_bench::scenario_b_tuned_ki, 5e-5), gain<double>{sloop_bench::converter}, paper_plant()), 1e-5);
}
void BM_margins_resonant6(benchmark::State& state) {
    run(state, closed_loop(step<double>{1.0}, pi(0.3, 150.0), gain<double>{1.0}, resonant_plant()), 0.0);
}

}  // namespace

BENCHMARK(BM_margins_paper_pi);
BENCHMARK(BM_margins_paper_tuned_100khz);
BENCHMARK(BM_margins_resonant6);
