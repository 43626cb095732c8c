// The sampled-data ISE kernel on the paper's loop (PI at 1 MHz, converter,
// 0..180 V drive, 100 Hz PWM, 20 ms) beside two baselines measured in the
// same run: a hand-written scalar loop doing the same arithmetic, and the
// same loop on dynamic-size Eigen types. Then the kernel's cost against
// plant order. Compare time_per_step between rows of one run. The rows of
// the paper's loop also report the ISE itself (counter J, m^2 s), which
// benchmarks/peers/run_peers.py compares with Octave's and SciPy's.

#include <sloop/sloop.hpp>

#include "../../tests/support/hand_written_loop.hpp"
#include "../support/paper_fixture.hpp"

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include <cmath>

namespace {

constexpr double T = sloop_bench::converter, v_lo = sloop_bench::drive_lower, v_hi = sloop_bench::drive_upper;
constexpr double kp = sloop_bench::table2_kp, ki = sloop_bench::table2_ki, kd = 0.0, tf = 1e-5;
constexpr double dt = 1e-6, duration = 0.02;
constexpr double amp = 1.5e-6, freq = 100.0, duty = 0.5;

using sloop_bench::paper_plant;

auto paper_loop() {
    sloop::pid<double> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.filter_time = tf;
    const sloop::pwm<double> r{.amplitude = amp, .frequency = freq, .duty = duty};
    return sloop::closed_loop(r, c, sloop_bench::paper_drive(), paper_plant());
}

void set_counters(benchmark::State& state, long long steps) {
    state.SetItemsProcessed(state.iterations() * steps);
    // seconds per controller sample (printed with an SI prefix: 9.9n = 9.9 ns)
    state.counters["time_per_step"] = benchmark::Counter(
        static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_sloop_ise(benchmark::State& state) {
    const auto loop = paper_loop();
    const sloop::horizon<double> h{.dt = dt, .duration = duration};
    for (auto _ : state) {
        double j = sloop::ise(loop, h);
        benchmark::DoNotOptimize(j);
    }
    set_counters(state, h.steps());
    state.counters["J"] = sloop::ise(loop, h);
}
BENCHMARK(BM_sloop_ise);

// The same recursion by hand (tests/support/hand_written_loop.hpp, also the
// tests' answer for ise()): ZOH matrices as scalars, the PID of
// control/pid.hpp, the PWM, the divergence check. Discretization is inside
// the timed call, as it is for ise().
double hand_written_ise() { return sloop_test::hand_written_ise({kp, ki, kd, tf, dt, duration, amp, freq, duty}); }

void BM_hand_written_ise(benchmark::State& state) {
    for (auto _ : state) {
        double j = hand_written_ise();
        benchmark::DoNotOptimize(j);
    }
    set_counters(state, std::llround(duration / dt));
    state.counters["J"] = hand_written_ise();
}
BENCHMARK(BM_hand_written_ise);

// What the loop looks like on dynamic-size Eigen types, written as a user
// would without fixed sizes.
double dynamic_eigen_ise() {
    const auto d = sloop::zoh(paper_plant(), dt);
    const Eigen::MatrixXd A = d.A, B = d.B, C = d.C;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(1);
    const double u_lo = v_lo / T, u_hi = v_hi / T;
    const long long n = std::llround(duration / dt);
    double integral = 0, filtered = 0, previous = 0, sum = 0;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * dt;
        const double periods = t * freq;
        const double r = periods - std::floor(periods) < duty ? amp : 0.0;
        const Eigen::VectorXd y = C * x;
        const double e = r - y(0);
        if (!std::isfinite(e)) return INFINITY;
        const double dterm = (tf * filtered + kd * (e - previous)) / (tf + dt);
        const double u = kp * e + integral + dterm;
        const double push = ki * e;
        if (!((u > u_hi && push > 0) || (u < u_lo && push < 0))) integral += ki * dt * e;
        filtered = dterm;
        previous = e;
        v(0) = std::clamp(T * u, v_lo, v_hi);
        sum += e * e;
        x = A * x + B * v;
    }
    return std::isfinite(sum) ? sum * dt : INFINITY;
}

void BM_dynamic_eigen_ise(benchmark::State& state) {
    for (auto _ : state) {
        double j = dynamic_eigen_ise();
        benchmark::DoNotOptimize(j);
    }
    set_counters(state, std::llround(duration / dt));
    state.counters["J"] = dynamic_eigen_ise();
}
BENCHMARK(BM_dynamic_eigen_ise);

// A chain of N/2 lightly damped second-order sections: order N, stable.
template <int N>
sloop::state_space<double, N, 1, 1> chain() {
    sloop::state_space<double, N, 1, 1> p;
    for (int i = 0; i < N / 2; ++i) {
        const double w = 2e3 * (i + 1);
        p.A(2 * i, 2 * i + 1) = 1.0;
        p.A(2 * i + 1, 2 * i) = -w * w;
        p.A(2 * i + 1, 2 * i + 1) = -0.2 * w;
        if (i > 0) p.A(2 * i + 1, 2 * i - 2) = w * w;  // driven by the previous section
    }
    p.B(1, 0) = 4e6;
    p.C(0, N - 2) = 1.0;
    return p;
}

template <int N>
void BM_sloop_ise_order(benchmark::State& state) {
    sloop::pid<double> c;
    c.kp = 0.5;
    c.ki = 50.0;
    const auto loop = sloop::closed_loop(sloop::pwm<double>{.amplitude = 1.0, .frequency = 100.0}, c, chain<N>());
    const sloop::horizon<double> h{.dt = 1e-5, .duration = 0.2};
    for (auto _ : state) {
        double j = sloop::ise(loop, h);
        benchmark::DoNotOptimize(j);
    }
    set_counters(state, h.steps());
}
BENCHMARK(BM_sloop_ise_order<2>)->Name("BM_sloop_ise_order/2");
BENCHMARK(BM_sloop_ise_order<4>)->Name("BM_sloop_ise_order/4");
BENCHMARK(BM_sloop_ise_order<8>)->Name("BM_sloop_ise_order/8");
BENCHMARK(BM_sloop_ise_order<16>)->Name("BM_sloop_ise_order/16");

}  // namespace
