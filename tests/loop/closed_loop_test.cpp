// The sampled loop against continuous-time answers: as dt shrinks it
// converges, at first order, to closed forms of slow linear loops.
#include <sloop/sloop.hpp>

#include <catch2/catch.hpp>

#include "hand_written_loop.hpp"
#include "paper_fixture.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace loop_closed_loop_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
state_space<double, 1, 1, 1> first_order(double a, double b) {
    state_space<double, 1, 1, 1> p;
    p.A << -a;
    p.B << b;
    p.C << 1.0;
    return p;
}
}  // namespace

TEST_CASE("PI on an integrator: sampled ISE converges to 1/(2 kp) at first order", "[loop][convergence]") {
    // E(s)/R(s) = s^2 / (s^2 + kp s + ki) for a unit step gives E(s) = s / (s^2 + kp s + ki),
    // whose ISE is (b1^2 a0 + b0^2) / (2 a0 a1) = 1 / (2 kp), whatever ki.
    const auto plant = first_order(0.0, 1.0);
    pid<double> c;
    c.kp = 2.0;
    c.ki = 1.0;
    const auto loop = closed_loop(step<double>{}, c, plant);
    const double exact = 1.0 / (2.0 * c.kp);
    std::vector<double> errors;
    for (double dt : {1e-2, 1e-3, 1e-4}) {
        const double j = ise(loop, horizon<double>{.dt = dt, .duration = 40.0});  // e^-40 tail: negligible
        errors.push_back(std::abs(j - exact));
    }
    INFO("errors " << errors[0] << " " << errors[1] << " " << errors[2]);
    CHECK(errors[2] < 1e-4 * exact * 10);
    // First order: each tenfold smaller dt gives a tenfold smaller error.
    CHECK(errors[0] / errors[1] == Approx(10.0).epsilon(0.15));
    CHECK(errors[1] / errors[2] == Approx(10.0).epsilon(0.15));
}

TEST_CASE("P on a first-order lag: sampled output converges to the closed form", "[loop][convergence]") {
    const double a = 2.0, b = 3.0, kp = 4.0;
    pid<double> c;
    c.kp = kp;
    const auto loop = closed_loop(step<double>{.amplitude = 1.5}, c, first_order(a, b));
    // y(t) = 1.5 K (1 - exp(-(a + b kp) t)), K = b kp / (a + b kp)
    const double pole = a + b * kp;
    const double K = b * kp / pole;
    std::vector<double> errors;
    for (double dt : {1e-3, 1e-4, 1e-5}) {
        const auto tr = simulate(loop, horizon<double>{.dt = dt, .duration = 0.5});
        double worst = 0;
        for (std::size_t k = 0; k < tr.size(); ++k) {
            const double t = tr.time[k];
            worst = std::max(worst, std::abs(tr.output[k](0) - 1.5 * K * (1 - std::exp(-pole * t))));
        }
        errors.push_back(worst);
    }
    INFO("max errors " << errors[0] << " " << errors[1] << " " << errors[2]);
    CHECK(errors[0] / errors[1] == Approx(10.0).epsilon(0.15));
    CHECK(errors[1] / errors[2] == Approx(10.0).epsilon(0.15));
    CHECK(errors[2] < 1e-4);
}

TEST_CASE("the trace holds every signal at every sample", "[loop][trace]") {
    pid<double> c;
    c.kp = 1.0;
    const auto drive = series(gain<double>{2.0}, saturation<double>{-0.5, 0.5});
    const auto loop = closed_loop(step<double>{}, c, drive, first_order(1.0, 1.0));
    const auto tr = simulate(loop, horizon<double>{.dt = 0.01, .duration = 1.0});
    REQUIRE(tr.size() == 100);
    CHECK_FALSE(tr.diverged);
    for (std::size_t k = 0; k < tr.size(); ++k) {
        CHECK(tr.time[k] == Approx(0.01 * static_cast<double>(k)));
        CHECK(tr.reference[k](0) == 1.0);
        CHECK(tr.error[k](0) == tr.reference[k](0) - tr.output[k](0));
        CHECK(tr.command[k](0) == tr.error[k](0));  // kp = 1
        CHECK(tr.drive[k](0) == std::clamp(2.0 * tr.command[k](0), -0.5, 0.5));
    }
    // Started at rest and saturated: y(t) = 0.5 (1 - e^-t) while 2 e > 0.5.
    CHECK(tr.output[10](0) == Approx(0.5 * (1 - std::exp(-0.1))).epsilon(1e-12));
}

TEST_CASE("a diverging loop costs +inf and its trace stops at the last finite sample", "[loop][errors]") {
    pid<double> c;
    c.kp = 0.0;
    const auto unstable = first_order(-1e3, 1.0);  // pole at +1000 rad/s
    const auto loop = closed_loop(step<double>{}, c, unstable);
    pid<double> pushing;
    pushing.kp = -5.0;  // positive feedback
    const auto bad = closed_loop(step<double>{}, pushing, unstable);
    const horizon<double> h{.dt = 1e-3, .duration = 2.0};
    const double j = ise(bad, h);
    CHECK(j == std::numeric_limits<double>::infinity());  // +inf, never -inf or NaN
    CHECK(std::isinf(iae(bad, h)));
    CHECK(std::isinf(itae(bad, h)));
    const auto tr = simulate(bad, h);
    CHECK(tr.diverged);
    CHECK(tr.size() < 2000);
    for (const auto& y : tr.output) CHECK(std::isfinite(y(0)));
    CHECK(ise(loop, horizon<double>{.dt = 1e-3, .duration = 0.01}) == Approx(0.01));  // open loop, e = 1
}

TEST_CASE("IAE and ITAE of a known error signal", "[cost]") {
    // Zero gain and a zero plant input: e = 1 throughout, so
    // IAE = T and ITAE = sum k dt^2 = dt^2 n (n - 1) / 2.
    pid<double> c;
    const auto loop = closed_loop(step<double>{}, c, first_order(1.0, 1.0));
    const horizon<double> h{.dt = 0.01, .duration = 1.0};
    CHECK(iae(loop, h) == Approx(1.0).epsilon(1e-12));
    CHECK(itae(loop, h) == Approx(0.01 * 0.01 * 100 * 99 / 2.0).epsilon(1e-12));
    CHECK(ise(loop, h) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("horizon rejects bad grids", "[horizon][errors]") {
    CHECK_THROWS_WITH((horizon<double>{.dt = 0.0, .duration = 1.0}.steps()), Catch::Contains("dt"));
    CHECK_THROWS_WITH((horizon<double>{.dt = 1e-3, .duration = -1.0}.steps()), Catch::Contains("duration"));
    CHECK_THROWS_AS((horizon<double>{.dt = 1e-3, .duration = std::nan("")}.steps()), std::invalid_argument);
    CHECK((horizon<double>{.dt = 1e-6, .duration = 0.02}.steps()) == 20000);
}

TEST_CASE("the contract of the core runs on the paper's loop", "[loop][contract]") {
    pid<double> c;
    c.kp = 10.3147;
    c.ki = 6.0e3;
    c.kd = 0.0;
    c.filter_time = 1e-5;
    const auto loop = closed_loop(sloop_test::paper_pwm(), c, sloop_test::paper_drive(), sloop_test::paper_plant());
    const horizon<double> h{.dt = 1e-6, .duration = 0.02};
    const double j = ise(loop, h);
    const auto tr = simulate(loop, h);
    REQUIRE(tr.size() == 20000);
    // An independent answer: the same loop written out in scalars
    // (tests/support/hand_written_loop.hpp shares only zoh with the kernel).
    CHECK(j == Approx(sloop_test::hand_written_ise({c.kp, c.ki, c.kd, c.filter_time, h.dt, h.duration, 1.5e-6,
                                                     100.0, 0.5}))
                   .epsilon(1e-9));
    for (const auto& v : tr.drive) {
        CHECK(v(0) >= 0.0);
        CHECK(v(0) <= 180.0);
    }
}
}  // namespace loop_closed_loop_test
