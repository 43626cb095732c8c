// exact_ise against closed forms of first- and second-order loops (steps and
// PWM), the modal path against the Van Loan fallback, against the sampled
// kernel ise() as dt shrinks, and its checks of the reference.
#include <catch2/catch.hpp>

#include <sloop/cost/exact_ise.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>

#include "float_edge_pwm.hpp"
#include "paper_fixture.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace analysis_exact_ise_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using sloop_test::make_pid;

namespace {

state_space<double, 1, 1, 1> integrator_plant() {
    state_space<double, 1, 1, 1> p;
    p.A << 0;
    p.B << 1;
    p.C << 1;
    return p;
}

state_space<double, 1, 1, 1> lag_plant(double a) {  // 1 / (s + a)
    state_space<double, 1, 1, 1> p;
    p.A << -a;
    p.B << 1;
    p.C << 1;
    return p;
}

state_space<double, 2, 1, 1> motor_plant(double a) {  // 1 / (s (s + a))
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, 0, -a;
    p.B << 0, 1;
    p.C << 1, 0;
    return p;
}

// ISE of the unit step response of E(s) = (b1 s + b0) / (s^2 + a1 s + a0).
double second_order_ise(double b1, double b0, double a1, double a0) { return (b1 * b1 * a0 + b0 * b0) / (2 * a0 * a1); }

// b / (s + a) under P control kp, tracking a pwm (amplitude 1, offset 0) over
// [0, T), in closed form piece by piece: with l = a + b kp the error relaxes
// from e0 to e_inf = a r / l as e_inf + g exp(-l t), g = e0 - e_inf, and
//   int_0^h e^2 = e_inf^2 h + 2 e_inf g (1 - exp(-l h)) / l + g^2 (1 - exp(-2 l h)) / (2 l).
// The edges (k + duty) / f come from the period index k, in long double.
long double first_order_pwm_ise(double a, double b, double kp, double f, double duty, double T) {
    const long double l = static_cast<long double>(a) + static_cast<long double>(b) * kp;
    long double y = 0.0L, sum = 0.0L, t = 0.0L;
    auto piece = [&](long double r, long double until) {
        const long double h = std::min(until, static_cast<long double>(T)) - t;
        if (h <= 0.0L) return;
        const long double einf = a * r / l, g = (r - y) - einf;
        const long double e1 = -std::expm1(-l * h), e2 = -std::expm1(-2.0L * l * h);
        sum += einf * einf * h + 2.0L * einf * g * e1 / l + g * g * e2 / (2.0L * l);
        y = r - (einf + g * std::exp(-l * h));
        t += h;
    };
    for (long long k = 0; t < static_cast<long double>(T); ++k) {
        piece(1.0L, (static_cast<long double>(k) + duty) / f);
        piece(0.0L, static_cast<long double>(k + 1) / f);
    }
    return sum;
}

using sloop_test::float_edge_pwm;

}  // namespace

TEST_CASE("exact_ise: first-order loops in closed form", "[exact_ise]") {
    step<double> s;
    s.amplitude = 2.0;
    // 1/s with P: E = A / (s + kp), ISE = A^2 / (2 kp), finite: (1 - exp(-2 kp T)) A^2 / (2 kp)
    const auto p = closed_loop(s, make_pid(3.0, 0, 0), integrator_plant());
    CHECK(exact_ise(p) == Approx(4.0 / 6.0).epsilon(1e-13));
    CHECK(exact_ise(p, 0.2) == Approx(4.0 * (1 - std::exp(-1.2)) / 6.0).epsilon(1e-13));
    // 1/s with an ideal PD: e(0+) = A / (1 + kd) by the state jump, ISE = A^2 / (2 kp (1 + kd))
    const auto pd = closed_loop(s, make_pid(3.0, 0, 0.5), integrator_plant());
    CHECK(exact_ise(pd) == Approx(4.0 / (2 * 3.0 * 1.5)).epsilon(1e-13));
    // the same with the derivative on the measurement: no jump, E = A (1 + kd) / ((1 + kd) s + kp)
    auto pdm = pd;
    pdm.controller.derivative = derivative_on::measurement;
    CHECK(exact_ise(pdm) == Approx(4.0 * 1.5 / (2 * 3.0)).epsilon(1e-13));
    // no integrator on a lag: steady error, infinite ISE
    CHECK(std::isinf(exact_ise(closed_loop(s, make_pid(3.0, 0, 0), lag_plant(1.0)))));
}

TEST_CASE("exact_ise: second-order loops in closed form", "[exact_ise]") {
    step<double> s;
    const double a = 3.0, k = 5.0, kp = 2.0, ki = 7.0;
    // 1/(s(s+a)) with P: E = (s + a) / (s^2 + a s + k)
    CHECK(exact_ise(closed_loop(s, make_pid(k, 0, 0), motor_plant(a))) ==
          Approx(second_order_ise(1, a, a, k)).epsilon(1e-12));
    // 1/(s+a) with PI: E = (s + a) / (s^2 + (a + kp) s + ki)
    CHECK(exact_ise(closed_loop(s, make_pid(kp, ki, 0), lag_plant(a))) ==
          Approx(second_order_ise(1, a, a + kp, ki)).epsilon(1e-12));
    // repeated pole (k = a^2/4): the modal form is defective, the Van Loan path answers
    const double kc = a * a / 4;
    CHECK(exact_ise(closed_loop(s, make_pid(kc, 0, 0), motor_plant(a))) ==
          Approx(second_order_ise(1, a, a, kc)).epsilon(1e-9));
    // unstable: +inf
    CHECK(std::isinf(exact_ise(closed_loop(s, make_pid(-1.0, 0, 0), motor_plant(a)))));
}

TEST_CASE("exact_ise: modal sums and the Van Loan doubling agree on PWM", "[exact_ise]") {
    pwm<double> r;
    r.amplitude = 1.5e-6;
    r.frequency = 100;
    r.duty_sequence = {0.5, 0.2, 0.8, 0.35};
    exact_ise_options vl;
    vl.max_modal_condition = 0.0;  // forces the fallback
    // The unbalanced doubling keeps about 1e-6 here; on the stiffest loops
    // (filtered derivative, poles to -9e9) it drifts to 1e-4, which is why
    // the modal form is the primary method (docs/analysis.md).
    for (const auto& c : {sloop_test::table2_pid(), sloop_test::table2_pi()}) {
        const auto loop = closed_loop(r, c, gain<double>{sloop_test::converter}, sloop_test::paper_plant());
        const double m = exact_ise(loop, 0.02);
        const double v = exact_ise(loop, 0.02, vl);
        CHECK(m == Approx(v).epsilon(2e-6));
    }
}

TEST_CASE("exact_ise and the sampled kernel ise() converge as dt shrinks", "[exact_ise][sampled]") {
    pwm<double> r;
    r.amplitude = 1.5e-6;
    r.frequency = 100;
    // filtered derivative with a slow enough filter that every dt below is stable when sampled
    const auto loop = closed_loop(r, make_pid(2, 8, 1e-3, 1e-4), gain<double>{sloop_test::converter}, sloop_test::paper_plant());
    const double T = 0.02;
    const double exact = exact_ise(loop, T);
    double prev_err = INFINITY;
    for (double dt : {1e-6, 2.5e-7, 6.25e-8}) {
        const double sampled = ise(loop, horizon<double>{dt, T});
        const double err = std::abs(sampled - exact) / exact;
        INFO("dt " << dt << ": sampled " << sampled << " exact " << exact << " rel " << err);
        CHECK(err < prev_err);  // first order in dt: each quartering of dt cuts the error
        prev_err = err;
    }
    CHECK(prev_err < 1e-2);
}

TEST_CASE("exact_ise: PWM pieces are classified by index (issue 14, item 1)", "[exact_ise][pwm]") {
    // The case: 1/(s+1), P with kp = 1, 3 Hz at duty 0.1 over 5 s.
    // Reading the level back at each edge gave 1.2984852412.
    const auto one_lag = lag_plant(1.0);
    const pwm<double> r{.amplitude = 1.0, .frequency = 3.0, .duty = 0.1};
    const auto loop = closed_loop(r, make_pid(1.0, 0, 0), one_lag);
    const double want = static_cast<double>(first_order_pwm_ise(1.0, 1.0, 1.0, 3.0, 0.1, 5.0));
    CHECK(want == Approx(0.4646693747855477).epsilon(1e-14));  // the independent value
    CHECK(exact_ise(loop, 5.0) == Approx(want).epsilon(1e-12));
    exact_ise_options vl;
    vl.max_modal_condition = 0.0;  // the Van Loan method shares the walk
    CHECK(exact_ise(loop, 5.0, vl) == Approx(want).epsilon(1e-9));
    // A user type offering value and next_change only goes through the
    // generic walker, which must not misread its edges either.
    const auto user = closed_loop(float_edge_pwm{}, make_pid(1.0, 0, 0), one_lag);
    CHECK(exact_ise(user, 5.0) == Approx(want).epsilon(1e-12));

    // A seeded sweep over frequency, duty (decimal, so k + duty rounds) and
    // loop speed, each against the closed form. Before: most were off by > 1e-6.
    std::mt19937_64 rng(314);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    int checked = 0;
    for (int c = 0; c < 60; ++c) {
        const double f = std::pow(10.0, -0.5 + 2.5 * u01(rng));  // 0.3 .. 100 Hz
        const double duty = std::round(1.0 + 98.0 * u01(rng)) / 100.0;
        const double a = std::pow(10.0, -1.0 + 2.0 * u01(rng)), kp = 0.2 + 5.0 * u01(rng);
        const double T = (3.0 + 20.0 * u01(rng)) / f;
        const pwm<double> rc{.amplitude = 1.0, .frequency = f, .duty = duty};
        const double w = static_cast<double>(first_order_pwm_ise(a, 1.0, kp, f, duty, T));
        INFO("f " << f << " duty " << duty << " a " << a << " kp " << kp << " T " << T);
        // 1e-11: the closed form runs in long double, the modal path keeps ~1e-14 here
        CHECK(exact_ise(closed_loop(rc, make_pid(kp, 0, 0), lag_plant(a)), T) == Approx(w).epsilon(1e-11));
        ++checked;
    }
    CHECK(checked == 60);
}

TEST_CASE("exact_ise: a pwm that never changes level is a step, also over an infinite horizon", "[exact_ise][pwm]") {
    // duty 1 throughout is one segment [0, +inf): the walk must see that
    // rather than step through empty low pieces until max_segments.
    step<double> s;
    s.amplitude = 2.0;
    const auto pi_lag = make_pid(2.0, 7.0, 0);
    const double want = exact_ise(closed_loop(s, pi_lag, lag_plant(3.0)));
    CHECK(want == Approx(second_order_ise(2, 2 * 3.0, 3.0 + 2.0, 7.0)).epsilon(1e-12));
    pwm<double> high{.amplitude = 2.0, .frequency = 50.0, .duty = 1.0};
    CHECK(exact_ise(closed_loop(high, pi_lag, lag_plant(3.0))) == Approx(want).epsilon(1e-12));
    high.duty_sequence = {1.0, 1.0};
    CHECK(exact_ise(closed_loop(high, pi_lag, lag_plant(3.0))) == Approx(want).epsilon(1e-12));
    // duty 0: the signal is 0 from t = 0 on, no cost at all
    const pwm<double> low{.amplitude = 2.0, .frequency = 50.0, .duty = 0.0};
    CHECK(exact_ise(closed_loop(low, pi_lag, lag_plant(3.0))) == 0.0);
}

TEST_CASE("exact_ise and the sampled ise() agree on PWM as dt shrinks (no rail)", "[exact_ise][sampled][pwm]") {
    // The loop: the sampled kernel reads the reference at t = k dt,
    // the exact walk at the edges; with value(t) consistent with the edges
    // both see the same signal, and the sampled cost converges to the exact
    // one at first order in dt (the ZOH's half-sample lag). Before the fix
    // the two disagreed by a factor of 2.8 at every dt.
    const pwm<double> r{.amplitude = 1.0, .frequency = 3.0, .duty = 0.1};
    const auto loop = closed_loop(r, make_pid(1.0, 0, 0), lag_plant(1.0));
    const double T = 5.0;
    const double exact = exact_ise(loop, T);
    double prev = INFINITY;
    for (double dt : {1e-3, 2.5e-4, 6.25e-5}) {
        const double err = std::abs(ise(loop, horizon<double>{dt, T}) - exact) / exact;
        INFO("pwm 3 Hz duty 0.1, dt " << dt << ": relative difference " << err);
        CHECK(err < 4.0 * dt);  // first order: 0.98 dt measured
        CHECK(err < prev);
        prev = err;
    }
}

TEST_CASE("exact_ise checks the reference and the horizon (issue 17)", "[exact_ise][validate]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto base = closed_loop(pwm<double>{}, make_pid(1.0, 0, 0), lag_plant(1.0));
    // Loops edited after they were built, so that exact_ise's own check is the one that runs.
    auto bad_f = base;
    bad_f.reference.frequency = nan;  // was an ISE of 0
    CHECK_THROWS_WITH(exact_ise(bad_f, 1.0), Catch::Contains("pwm: frequency = nan"));
    auto neg_f = base;
    neg_f.reference.frequency = -100.0;  // used to run
    CHECK_THROWS_AS(exact_ise(neg_f, 1.0), std::invalid_argument);
    auto bad_d = base;
    bad_d.reference.duty = nan;  // was an ISE of 0
    CHECK_THROWS_WITH(exact_ise(bad_d, 1.0), Catch::Contains("pwm: duty = nan"));
    auto big_d = base;
    big_d.reference.duty = 2.0;  // used to run
    CHECK_THROWS_WITH(exact_ise(big_d, 1.0), Catch::Contains("expected a value in [0, 1]"));
    auto seq = base;
    seq.reference.duty_sequence = {0.2, 0.7};
    seq.reference.frequency = nan;  // reached a cast of NaN to long long (undefined behaviour)
    CHECK_THROWS_AS(exact_ise(seq, 1.0), std::invalid_argument);
    auto st = closed_loop(step<double>{}, make_pid(1.0, 1.0, 0), lag_plant(1.0));
    st.reference.time = nan;  // was an ISE of 0
    CHECK_THROWS_WITH(exact_ise(st), Catch::Contains("step: time = nan"));
    CHECK_THROWS_WITH(exact_ise(base, nan), Catch::Contains("exact_ise: horizon = nan"));
    CHECK_THROWS_AS(exact_ise(base, -1.0), std::invalid_argument);
    exact_ise_options few;
    few.max_segments = 10;
    CHECK_THROWS_WITH(exact_ise(base, 100.0, few), Catch::Contains("max_segments = 10"));
}
}  // namespace analysis_exact_ise_test
