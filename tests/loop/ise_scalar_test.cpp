// The sampled ISE (cost/ise.hpp) on float, double and dual<double, 2>
// (genericity over the scalar is an invariant of sloop). A P loop around a
// first-order lag has a sampled ISE in closed form (a geometric error), which
// every scalar is held to, and on dual numbers its partial derivatives with
// respect to the controller's kp and the drive's gain are held to central
// differences of that closed form. The paper's scenario B (rails, PWM,
// filtered PID) runs in float and follows the double kernel.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"
#include "scalar_types.hpp"

#include <cmath>
#include <type_traits>

namespace loop_ise_scalar_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace sloop_test::scalars;

namespace {

constexpr double a = 2.0, b = 3.0, r = 1.5, dt = 0.01, duration = 2.0;  // 200 samples

// b / (s + a) under u = kp e through a gain g, a step r from rest, ZOH at dt:
// x[k+1] = lam x[k] + gam kp g r with phi = exp(-a dt), gam = b (1 - phi) / a,
// lam = phi - gam kp g, so e[k] = c + x* lam^k with x* = gam kp g r / (1 - lam),
// c = r - x*, and dt sum_{k<n} e[k]^2 = dt (n c^2 + 2 c x* S1 + x*^2 S2) with
// S1 = (1 - lam^n) / (1 - lam), S2 = (1 - lam^2n) / (1 - lam^2). Long double.
long double closed_form(long double kp, long double g) {
    const long double phi = std::exp(-a * static_cast<long double>(dt)), gam = b * (1 - phi) / a;
    const long double lam = phi - gam * kp * g, xs = gam * kp * g * r / (1 - lam), c = r - xs;
    const int n = static_cast<int>(std::lround(duration / dt));
    const long double s1 = (1 - std::pow(lam, n)) / (1 - lam), s2 = (1 - std::pow(lam, 2 * n)) / (1 - lam * lam);
    return dt * (n * c * c + 2 * c * xs * s1 + xs * xs * s2);
}

}  // namespace

TEMPLATE_TEST_CASE("ise of a P loop around a lag in closed form on every scalar", "[ise][scalar]", float, double,
                   dual2) {
    using T = TestType;
    // On dual: kp is the seed 0, the drive's gain the seed 1, and the plant
    // stays on double (zoh's expm runs on double and float only).
    using P = std::conditional_t<is_dual_v<T>, double, T>;
    const double kp = 4.0, g = 0.5;
    state_space<P, 1, 1, 1> lag;
    lag.A << P(-a);
    lag.B << P(b);
    lag.C << P(1);
    pid<T> c;
    c.kp = seeded<T>(kp, 0);
    const auto loop = closed_loop(step<double>{.amplitude = r}, c, gain<T>{seeded<T>(g, 1)}, lag);
    static_assert(std::is_same_v<typename decltype(loop)::scalar_type, T>);
    const T j = ise(loop, horizon<double>{.dt = dt, .duration = duration});
    CHECK(value_of(j) == approx<T>(static_cast<double>(closed_form(kp, g))));
    if constexpr (is_dual_v<T>) {
        // Step 1e-5 relative in long double: truncation ~1e-10, rounding ~1e-14.
        const long double hk = 1e-5L * kp, hg = 1e-5L * g;
        const double dkp = static_cast<double>((closed_form(kp + hk, g) - closed_form(kp - hk, g)) / (2 * hk));
        const double dg = static_cast<double>((closed_form(kp, g + hg) - closed_form(kp, g - hg)) / (2 * hg));
        CHECK(j.derivative(0) == Approx(dkp).epsilon(1e-8));
        CHECK(j.derivative(1) == Approx(dg).epsilon(1e-8));
        // Only kp g enters the loop: g dJ/dg = kp dJ/dkp.
        CHECK(g * j.derivative(1) == Approx(kp * j.derivative(0)).epsilon(1e-12));
    }
}

TEST_CASE("ise of scenario B in float follows the double kernel", "[ise][scalar][float]") {
    // Scenario B at a stable gain set (the tuned basin, kd 0): rails, PWM, the
    // stiff plant, 2000 samples. Every block is cast to float, the plant is
    // discretized in float.
    const auto loop = sloop_test::scenario_b_loop(sloop_test::scenario_b_tuned_pid());
    const auto h = sloop_test::scenario_b_horizon;
    const double want = ise(loop, h);
    const auto in_float = closed_loop(pwm<float>{.amplitude = 1.5e-6f, .frequency = 100.0f, .duty = 0.5f},
                                      loop.controller.cast<float>(), loop.drive.cast<float>(),
                                      loop.plant.cast<float>());
    const float got = ise(in_float, h);
    REQUIRE(std::isfinite(want));
    // float rounds Phi and the PWM's edges at ~6e-8 and sums 2000 squares:
    // measured 1.6e-5 relative, held to 1e-4.
    CHECK(got == Approx(want).epsilon(1e-4));
}
}  // namespace loop_ise_scalar_test
