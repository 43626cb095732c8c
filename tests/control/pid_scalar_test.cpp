// pid::step on float, double and dual<double, 3> (genericity over the scalar
// is an invariant of sloop), against the recursion written out by hand in
// double: forward-Euler integral, backward-Euler derivative filter, each
// anti-windup. On dual numbers the gains are the seeds, and the partial
// derivatives are checked against closed forms (without anti-windup u is
// linear in the gains) and against central differences of the hand-written
// recursion (back-calculation against the rails, where it is not).
#include <sloop/control/pid.hpp>

#include <catch2/catch.hpp>

#include "scalar_types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace control_pid_scalar_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace sloop_test::scalars;
using dual3 = dual<double, 3>;  // d/dkp, d/dki, d/dkd

namespace {

constexpr double dt = 1e-3, lo = -1.0, hi = 2.5;
constexpr int steps = 60;
constexpr std::array<double, 3> gains{2.0, 30.0, 0.05};  // kp, ki, kd
constexpr double tf = 0.01;

double reference(int k) { return k < 20 ? 1.0 : -0.4; }
double measurement(int k) { return 0.3 * std::sin(0.7 * k); }

// The recursion of control/pid.hpp in plain double, derivative on the error.
std::vector<double> by_hand(const std::array<double, 3>& g, anti_windup w) {
    const double kp = g[0], ki = g[1], kd = g[2];
    const double tt = std::max(dt, std::sqrt(std::abs((kp / ki) * (kd / kp))));  // sqrt(Ti Td)
    double integral = 0.0, filtered = 0.0, previous = 0.0;
    std::vector<double> u;
    for (int k = 0; k < steps; ++k) {
        const double e = reference(k) - measurement(k);
        const double d = (tf * filtered + kd * (e - previous)) / (tf + dt);
        const double uk = kp * e + integral + d;
        if (w == anti_windup::none || (w == anti_windup::clamping && !((uk > hi && ki * e > 0) || (uk < lo && ki * e < 0))))
            integral += ki * dt * e;
        if (w == anti_windup::back_calculation) integral += dt * (ki * e + (std::clamp(uk, lo, hi) - uk) / tt);
        filtered = d;
        previous = e;
        u.push_back(uk);
    }
    return u;
}

template <class T>
std::vector<T> by_pid(anti_windup w) {
    pid<T> c;
    c.kp = seeded<T>(gains[0], 0);
    c.ki = seeded<T>(gains[1], 1);
    c.kd = seeded<T>(gains[2], 2);
    c.filter_time = T(tf);
    c.windup = w;
    limits<T, 1> range;
    range.lower = vector<T, 1>::Constant(T(lo));
    range.upper = vector<T, 1>::Constant(T(hi));
    auto s = c.initial_state();
    std::vector<T> u;
    for (int k = 0; k < steps; ++k)
        u.push_back(c.step(s, vector<T, 1>::Constant(T(reference(k))), vector<T, 1>::Constant(T(measurement(k))), T(dt),
                           range)(0));
    return u;
}

}  // namespace

TEMPLATE_TEST_CASE("pid::step follows the hand-written recursion on every scalar", "[pid][scalar]", float, double,
                   dual3) {
    using T = TestType;
    for (const auto w : {anti_windup::none, anti_windup::clamping, anti_windup::back_calculation}) {
        const auto want = by_hand(gains, w);
        const auto got = by_pid<T>(w);
        INFO("anti_windup " << static_cast<int>(w));
        // the derivative kick of the first sample (kd / (tf + dt) = 4.5) sets the scale
        for (int k = 0; k < steps; ++k) CHECK(value_of(got[k]) == approx<T>(want[k], 5.0));
    }
}

TEST_CASE("pid::step on dual numbers: the gains' partial derivatives in closed form", "[pid][scalar][dual]") {
    // Without anti-windup u_k = kp e_k + ki dt sum_{j<k} e_j + kd g_k, where
    // g_k = (tf g_{k-1} + e_k - e_{k-1}) / (tf + dt) is the filter of unit kd.
    const auto u = by_pid<dual3>(anti_windup::none);
    double sum = 0.0, g = 0.0, previous = 0.0;
    for (int k = 0; k < steps; ++k) {
        const double e = reference(k) - measurement(k);
        g = (tf * g + e - previous) / (tf + dt);
        INFO("k = " << k);
        CHECK(u[k].derivative(0) == Approx(e).epsilon(1e-14).margin(1e-14));
        CHECK(u[k].derivative(1) == Approx(dt * sum).epsilon(1e-12).margin(1e-15));
        CHECK(u[k].derivative(2) == Approx(g).epsilon(1e-12).margin(1e-12));
        sum += e;
        previous = e;
    }
}

TEST_CASE("pid::step on dual numbers: back-calculation against central differences", "[pid][scalar][dual]") {
    // The rails and the tracking time sqrt(Ti Td) make u nonlinear in the
    // gains. Central differences of the hand-written recursion, step 1e-6
    // relative: truncation ~1e-12, rounding ~1e-10 relative to u's scale.
    const auto u = by_pid<dual3>(anti_windup::back_calculation);
    int clipped = 0;
    for (int k = 0; k < steps; ++k) clipped += u[k].value() > hi || u[k].value() < lo;
    REQUIRE(clipped > 3);  // the rails are reached, so the nonlinear path is what is checked
    for (int i = 0; i < 3; ++i) {
        auto up = gains, down = gains;
        const double h = 1e-6 * gains[i];
        up[i] += h;
        down[i] -= h;
        const auto fu = by_hand(up, anti_windup::back_calculation), fd = by_hand(down, anti_windup::back_calculation);
        for (int k = 0; k < steps; ++k) {
            INFO("gain " << i << ", k = " << k);
            CHECK(u[k].derivative(i) == Approx((fu[k] - fd[k]) / (2 * h)).epsilon(1e-6).margin(1e-6 * 5.0 / gains[i]));
        }
    }
}
}  // namespace control_pid_scalar_test
