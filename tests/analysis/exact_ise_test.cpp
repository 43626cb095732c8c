// exact_ise against closed forms of first- and second-order loops, the
// modal path against the Van Loan fallback, and against the sampled kernel
// ise() as dt shrinks.
#include <catch2/catch.hpp>

#include <sloop/cost/exact_ise.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>

#include "paper_loop.hpp"

#include <cmath>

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
    for (const auto& c : {make_pid(10.3147, 6.0e3, 2.4951, 0.0), make_pid(10.3147, 6.0e3, 0, 0)}) {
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
        WARN("dt " << dt << ": sampled " << sampled << " exact " << exact << " rel " << err);
        CHECK(err < prev_err);  // first order in dt: each quartering of dt cuts the error
        prev_err = err;
    }
    CHECK(prev_err < 1e-2);
}
