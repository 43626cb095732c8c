// The digital PID against hand-computed recursions and its continuous limit.
#include <sloop/control/pid.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace control_pid_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
using v1 = vector<double, 1>;
v1 s(double x) { return v1::Constant(x); }
const limits<double, 1> free_range{};
}  // namespace

TEST_CASE("proportional and integral parts follow forward Euler", "[pid]") {
    pid<double> c;
    c.kp = 3.0;
    c.ki = 2.0;
    auto st = c.initial_state();
    const double dt = 0.1;
    for (int k = 0; k < 10; ++k) {
        // constant error 1: u_k = kp + ki * k * dt (the integral lags one sample)
        const double u = c.step(st, s(1.0), s(0.0), dt, free_range)(0);
        CHECK(u == Approx(3.0 + 2.0 * k * dt).epsilon(1e-14));
    }
}

TEST_CASE("the filtered derivative decays geometrically, and to kd/tf e^-t/tf as dt shrinks", "[pid]") {
    pid<double> c;
    c.kd = 0.7;
    c.filter_time = 0.05;
    for (double dt : {1e-3, 1e-4, 1e-5}) {
        auto st = c.initial_state();
        const double ratio = c.filter_time / (c.filter_time + dt);
        double worst = 0;
        const int n = static_cast<int>(std::lround(0.2 / dt));
        for (int k = 0; k < n; ++k) {
            const double u = c.step(st, s(1.0), s(0.0), dt, free_range)(0);
            // backward Euler of tf d' + d = kd e' for a unit step at t = 0
            CHECK(u == Approx(c.kd / (c.filter_time + dt) * std::pow(ratio, k)).epsilon(1e-10));
            const double t = k * dt;
            worst = std::max(worst, std::abs(u - c.kd / c.filter_time * std::exp(-t / c.filter_time)));
        }
        INFO("dt = " << dt << " worst deviation from the continuous filter " << worst);
        CHECK(worst < 1.2 * (c.kd / c.filter_time) * dt / c.filter_time);  // first order in dt/tf
    }
}

TEST_CASE("tf = 0 gives the backward difference; derivative on measurement has no kick", "[pid]") {
    pid<double> c;
    c.kd = 2.0;
    auto st = c.initial_state();
    CHECK(c.step(st, s(1.0), s(0.0), 0.5, free_range)(0) == Approx(4.0));  // kd * 1 / dt
    CHECK(c.step(st, s(1.0), s(0.0), 0.5, free_range)(0) == Approx(0.0).margin(1e-15));
    c.derivative = derivative_on::measurement;
    st = c.initial_state();
    CHECK(c.step(st, s(1.0), s(0.0), 0.5, free_range)(0) == Approx(0.0).margin(1e-15));
    CHECK(c.step(st, s(1.0), s(0.25), 0.5, free_range)(0) == Approx(-1.0));  // -kd * dy / dt
}

TEST_CASE("clamping stops the integrator while the drive is saturated", "[pid][anti_windup]") {
    pid<double> c;
    c.kp = 1.0;
    c.ki = 10.0;
    c.windup = anti_windup::clamping;
    limits<double, 1> range;
    range.lower = s(-1.0);
    range.upper = s(1.0);
    auto st = c.initial_state();
    for (int k = 0; k < 100; ++k) (void)c.step(st, s(5.0), s(0.0), 0.01, range);
    // u = 5 + integral > 1 from the first sample on: the integral never moves
    CHECK(st.integral == 0.0);
    // An error of the other sign unwinds at once.
    (void)c.step(st, s(-0.5), s(0.0), 0.01, range);
    CHECK(st.integral == Approx(-0.05));
    c.windup = anti_windup::none;
    st = c.initial_state();
    for (int k = 0; k < 100; ++k) (void)c.step(st, s(5.0), s(0.0), 0.01, range);
    CHECK(st.integral == Approx(10.0 * 5.0 * 1.0));
}

TEST_CASE("back-calculation settles where ki e balances the excess over the limit", "[pid][anti_windup]") {
    pid<double> c;
    c.kp = 0.0;
    c.ki = 4.0;
    c.windup = anti_windup::back_calculation;
    c.tracking_time = 0.5;
    limits<double, 1> range;
    range.lower = s(-1.0);
    range.upper = s(1.0);
    auto st = c.initial_state();
    double u = 0;
    for (int k = 0; k < 20000; ++k) u = c.step(st, s(0.5), s(0.0), 1e-3, range)(0);
    // fixed point of I' = ki e + (hi - I) / tt: I = hi + tt ki e
    CHECK(u == Approx(1.0 + 0.5 * 4.0 * 0.5).epsilon(1e-9));
    CHECK(c.effective_tracking_time(1e-3) == 0.5);
    c.tracking_time = 0.0;
    c.kp = 2.0;
    CHECK(c.effective_tracking_time(1e-3) == Approx(0.5));  // Ti = kp / ki
    c.kd = 0.125;
    CHECK(c.effective_tracking_time(1e-3) == Approx(std::sqrt(0.5 * 0.0625)));  // sqrt(Ti Td)
}

TEST_CASE("pid runs on float and keeps its parameters through cast", "[pid]") {
    pid<double> c;
    c.kp = 1.5;
    c.ki = 2.5;
    c.kd = 0.25;
    c.filter_time = 0.125;
    const pid<float> f = c.cast<float>();
    CHECK(f.kp == 1.5f);
    CHECK(f.filter_time == 0.125f);
    auto st = f.initial_state();
    const float u = f.step(st, vector<float, 1>::Constant(1.0f), vector<float, 1>::Zero(), 0.125f, {})(0);
    CHECK(u == Approx(1.5 + 0.25 / 0.25));
}

TEST_CASE("pid validates every parameter once, with a message naming it", "[pid][errors]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const pid<double> good{.kp = 1.0, .ki = 2.0, .kd = 0.5, .filter_time = 1e-3};
    CHECK_NOTHROW(good.validate());
    CHECK_NOTHROW(pid<double>{.kp = -3.0, .ki = -1.0, .kd = -0.1}.validate());  // negative gains are legal
    // The cases: each used to give a finite cost.
    auto c = good;
    c.filter_time = -1e-6;
    CHECK_THROWS_WITH(c.validate(),
                      "pid: filter_time = -1e-06, expected a finite value >= 0 (the derivative filter time constant)");
    c = good;
    c.tracking_time = nan;
    CHECK_THROWS_WITH(c.validate(), Catch::StartsWith("pid: tracking_time = nan, expected a finite value >= 0"));
    c = good;
    c.windup = static_cast<anti_windup>(7);
    CHECK_THROWS_WITH(c.validate(),
                      "pid: windup = 7, expected anti_windup::none, clamping or back_calculation");
    c = good;
    c.derivative = static_cast<derivative_on>(-1);
    CHECK_THROWS_WITH(c.validate(), Catch::StartsWith("pid: derivative = -1, expected derivative_on::error"));
    c = good;
    c.kp = inf;
    CHECK_THROWS_WITH(c.validate(), "pid: kp = inf, expected a finite value (the proportional gain)");
    c = good;
    c.ki = -inf;
    CHECK_THROWS_WITH(c.validate(), Catch::StartsWith("pid: ki = -inf"));
    c = good;
    c.kd = nan;
    CHECK_THROWS_WITH(c.validate(), Catch::StartsWith("pid: kd = nan"));
    c = good;
    c.filter_time = inf;
    CHECK_THROWS_AS(c.validate(), std::invalid_argument);
    c = good;
    c.tracking_time = -0.5;
    CHECK_THROWS_AS(c.validate(), std::invalid_argument);
    // On another scalar the checks read the value.
    auto f = good.cast<float>();
    f.filter_time = -1.0f;
    CHECK_THROWS_WITH(f.validate(), Catch::StartsWith("pid: filter_time = -1,"));
}

TEST_CASE("back-calculation picks a positive tracking time for gains of mixed sign", "[pid][anti_windup]") {
    // kp > 0, ki > 0, kd < 0: Ti Td = kd / ki < 0, whose square root was NaN
    // and made the integrator (and the cost) NaN. The magnitudes are used.
    pid<double> c{.kp = 2.0, .ki = 4.0, .kd = -0.125};
    CHECK(c.effective_tracking_time(1e-3) == Approx(std::sqrt(0.125 / 4.0)));
    c.kd = 0.0;
    c.kp = -2.0;  // Ti = kp / ki < 0
    CHECK(c.effective_tracking_time(1e-3) == Approx(0.5));
    c.windup = anti_windup::back_calculation;
    limits<double, 1> range;
    range.lower = s(-1.0);
    range.upper = s(1.0);
    auto st = c.initial_state();
    double u = 0.0;
    for (int k = 0; k < 100; ++k) u = c.step(st, s(2.0), s(0.0), 1e-3, range)(0);
    CHECK(std::isfinite(u));
    CHECK(std::isfinite(st.integral));
}
}  // namespace control_pid_test
