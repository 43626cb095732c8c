// step_info against the closed form of a second-order step response
// (overshoot exp(-zeta pi / sqrt(1 - zeta^2)), peak time pi / wd, rise and
// settling times solved on the closed form itself), against a sampled
// first-order loop whose samples are a geometric sequence, and bad input.
#include <sloop/cost/step_info.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace frequency_step_info_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

// Unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1.
double second_order(double t, double zeta, double wn) {
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}

// The root of g in [a, b] by bisection (g(a), g(b) of opposite signs).
template <class G>
double bisect(G&& g, double a, double b) {
    const bool ga = g(a) > 0.0;
    for (int i = 0; i < 200; ++i) {
        const double m = 0.5 * (a + b);
        ((g(m) > 0.0) == ga ? a : b) = m;
    }
    return 0.5 * (a + b);
}

}  // namespace

TEST_CASE("second-order step: overshoot, peak, rise and settling against the closed form", "[frequency][step_info]") {
    for (double zeta : {0.1, 0.3, 0.6}) {
        const double wn = 10.0, wd = wn * std::sqrt(1.0 - zeta * zeta);
        const double dt = 1e-4, duration = 12.0;
        std::vector<double> t, y;
        for (int k = 0; k * dt <= duration; ++k) {
            t.push_back(k * dt);
            y.push_back(second_order(k * dt, zeta, wn));
        }
        const auto si = step_info(t, y, 1.0);
        // Overshoot and peak: the samples straddle the true peak, whose value
        // they miss by O((wd dt)^2).
        const double os = 100.0 * std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta));
        CHECK(si.overshoot == Approx(os).margin(100.0 * wn * wn * dt * dt));
        CHECK(si.peak == Approx(1.0 + os / 100.0).margin(wn * wn * dt * dt));
        CHECK(si.peak_time == Approx(std::numbers::pi / wd).margin(dt));
        CHECK(si.undershoot == 0.0);
        CHECK(si.final_value == 1.0);
        // Rise: the first passages of 0.1 and 0.9, solved on the closed form.
        const auto level = [&](double v) { return [=](double x) { return second_order(x, zeta, wn) - v; }; };
        const double t10 = bisect(level(0.1), 0.0, std::numbers::pi / (2.0 * wd));
        const double t90 = bisect(level(0.9), 0.0, std::numbers::pi / wd);
        // Linear interpolation errs by O(dt^2 y'' / y').
        CHECK(si.rise_time == Approx(t90 - t10).margin(1e-6));
        // Settling: the last time |y - 1| = 0.02, found by scanning the closed
        // form on a grid 100x finer than the samples, then bisection.
        double last = 0.0;
        const double h = dt / 100.0;
        for (double x = duration; x > 0.0; x -= h)
            if (std::abs(second_order(x, zeta, wn) - 1.0) > 0.02) {
                const double sgn = second_order(x, zeta, wn) > 1.0 ? 1.0 : -1.0;
                last = bisect([&](double v) { return second_order(v, zeta, wn) - 1.0 - sgn * 0.02; }, x, x + h);
                break;
            }
        CHECK(si.settling_time == Approx(last).margin(1e-6));
        // After the rise the lowest point is the first trough, 1 - (os/100)^2 at
        // t = 2 pi / wd, unless that stays above the 90 % sample itself.
        CHECK(si.settling_min == Approx(std::min(1.0 - os * os / 1e4, 0.9)).margin(2.0 * wn * dt));
        CHECK(si.settling_max == si.peak);
        CHECK(si.steady_state_error == Approx(1.0 - y.back()).margin(1e-15));
    }
}

TEST_CASE("step_info of a simulated sampled loop: a geometric response with closed-form metrics", "[frequency][step_info]") {
    // Plant 1/s sampled at dt with P control kp: y_{k+1} = y_k + kp dt (r - y_k),
    // so y_k = r (1 - q^k), q = 1 - kp dt, exactly (ZOH of an integrator).
    state_space<double, 1, 1, 1> p;
    p.A << 0.0;
    p.B << 1.0;
    p.C << 1.0;
    pid<double> c;
    c.kp = 50.0;
    const double r = 2.0, dt = 1e-3;
    const auto loop = closed_loop(step<double>{r}, c, gain<double>{1.0}, p);
    const auto tr = simulate(loop, horizon<double>{.dt = dt, .duration = 0.5});
    const auto si = step_info(tr);
    const double q = 1.0 - c.kp * dt;
    const double yf = r * (1.0 - std::pow(q, static_cast<double>(tr.size() - 1)));
    CHECK(si.final_value == Approx(yf).epsilon(1e-14));
    CHECK(si.steady_state_error == Approx(r - yf).epsilon(1e-8));
    CHECK(si.overshoot == 0.0);
    // Crossing of fraction f of yf between samples k-1 and k, interpolated.
    const auto cross = [&](double f) {
        const double target = f * yf;
        int k = 0;
        while (r * (1.0 - std::pow(q, k)) < target) ++k;
        const double a = r * (1.0 - std::pow(q, k - 1)), b = r * (1.0 - std::pow(q, k));
        return ((k - 1) + (target - a) / (b - a)) * dt;
    };
    CHECK(si.rise_time == Approx(cross(0.9) - cross(0.1)).epsilon(1e-10));
    // Settling: |y - yf| > 0.02 yf until y passes 0.98 yf.
    CHECK(si.settling_time == Approx(cross(0.98)).epsilon(1e-10));
    // And the trace form is the span form with yfinal the last sample.
    std::vector<double> t, y;
    for (std::size_t i = 0; i < tr.size(); ++i) {
        t.push_back(tr.time[i]);
        y.push_back(tr.output[i](0));
    }
    const auto sp = step_info(t, y, y.back());
    CHECK(sp.rise_time == si.rise_time);
    CHECK(sp.settling_time == si.settling_time);
}

TEST_CASE("step_info: undershoot, responses that never rise or settle, negative steps", "[frequency][step_info]") {
    // A non-minimum-phase shape: dips to -0.3 before rising to 1.
    std::vector<double> t{0, 1, 2, 3, 4, 5, 6}, y{0, -0.3, 0.2, 0.95, 1.1, 1.0, 1.0};
    const auto a = step_info(t, y, 1.0);
    CHECK(a.undershoot == Approx(30.0));
    CHECK(a.overshoot == Approx(10.0));
    CHECK(a.peak == Approx(1.1));
    CHECK(a.peak_time == 4.0);
    // 0.1 crossed between t = 1 and 2 at 1.8; 0.9 between 2 and 3 at 2 + 0.7/0.75.
    CHECK(a.rise_time == Approx(2.0 + 0.7 / 0.75 - 1.8));
    // Last outside the 2 % band: t = 4 (1.1); enters at 4 + 0.08/0.1.
    CHECK(a.settling_time == Approx(4.8));
    // Never reaches 90 %: rise time +inf; last sample outside: settling +inf.
    const auto b = step_info(t, std::vector<double>{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, 1.0);
    CHECK(b.rise_time == std::numeric_limits<double>::infinity());
    CHECK(b.settling_time == std::numeric_limits<double>::infinity());
    CHECK(b.steady_state_error == Approx(0.4));
    // A negative step behaves as the mirror image.
    std::vector<double> neg(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) neg[i] = -y[i];
    const auto c = step_info(t, neg, -1.0);
    CHECK(c.overshoot == Approx(a.overshoot));
    CHECK(c.undershoot == Approx(a.undershoot));
    CHECK(c.rise_time == Approx(a.rise_time));
    CHECK(c.settling_time == Approx(a.settling_time));
    // Already settled from the first sample.
    CHECK(step_info(std::vector<double>{0, 1}, std::vector<double>{1.0, 1.0}, 1.0).settling_time == 0.0);
}

TEST_CASE("step_info: bad input names the argument", "[frequency][step_info]") {
    const std::vector<double> t{0, 1, 2}, y{0, 1, 1};
    CHECK_THROWS_WITH(step_info(t, std::vector<double>{0, 1}, 1.0), Catch::Contains("step_info: y.size() = 2"));
    CHECK_THROWS_WITH(step_info(t, y, 0.0), Catch::Contains("step_info: final_value = 0"));
    CHECK_THROWS_WITH(step_info(t, y, std::numeric_limits<double>::quiet_NaN()), Catch::Contains("final_value = nan"));
    CHECK_THROWS_WITH(step_info(std::vector<double>{0, 2, 1}, y, 1.0), Catch::Contains("step_info: t[2] = 1"));
    CHECK_THROWS_WITH(step_info(t, std::vector<double>{0, std::numeric_limits<double>::infinity(), 1}, 1.0),
                      Catch::Contains("step_info: y[1] = inf"));
    CHECK_THROWS_WITH(step_info(t, y, 1.0, {.settling_threshold = 0.0}), Catch::Contains("settling_threshold = 0"));
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
    pid<double> c;
    c.kp = 1.0;
    const auto pwm_loop = closed_loop(pwm<double>{.amplitude = 1.0, .frequency = 10.0, .duty = 0.5}, c, gain<double>{1.0}, p);
    CHECK_THROWS_WITH(step_info(simulate(pwm_loop, horizon<double>{.dt = 1e-3, .duration = 0.2})),
                      Catch::Contains("step_info: trace.reference at t = 0.05"));
    c.kp = -5.0;  // positive feedback through an unstable loop: diverges
    state_space<double, 1, 1, 1> q = p;
    q.A << 1e3;
    const auto bad = closed_loop(step<double>{1.0}, c, gain<double>{1.0}, q);
    const auto tr = simulate(bad, horizon<double>{.dt = 1e-2, .duration = 100.0});
    REQUIRE(tr.diverged);
    CHECK_THROWS_WITH(step_info(tr), Catch::Contains("step_info: trace diverged"));
}

}  // namespace frequency_step_info_test
