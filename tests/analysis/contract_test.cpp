// The contract, compiled and run on the paper's loop, with the
// verdicts checked against second methods (poles, eigenvalue sweeps).
#include <catch2/catch.hpp>

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/loop/closed_loop.hpp>

#include "paper_fixture.hpp"

#include <array>

namespace analysis_contract_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
// The loop's error by block-diagram algebra, apart from the library's state
// assembly: G(s) = (b1 s + n0) / (s^2 - a22 s - a21) with n0 = b2 - a22 b1,
// K(s) = T (kd s^2 + kp s + ki) / s, and for a step of size a
//   E(s) = a (s^2 - a22 s - a21) / D(s),  D(s) = s (s^2 - a22 s - a21) + K(s) s G(s) den.
// Coefficients are indexed by the power of s.
struct error_transfer {
    std::array<double, 3> num;
    std::array<double, 4> den;
};

error_transfer paper_error(const pid<double>& c, double a) {
    const auto p = sloop_test::paper_plant();
    const double a21 = p.A(1, 0), a22 = p.A(1, 1), b1 = p.B(0), n0 = p.B(1) - a22 * b1, T = sloop_test::converter;
    return {{a * -a21, a * -a22, a},
            {T * c.ki * n0, -a21 + T * (c.kp * n0 + c.ki * b1), -a22 + T * (c.kd * n0 + c.kp * b1), 1.0 + T * c.kd * b1}};
}

// integral_0^inf e^2 for a stable third-order E(s): the I_3 entry of the
// table of ISE integrals (Newton, Gould & Kaiser; Astrom, Introduction to
// Stochastic Control Theory, ch. 5).
double ise_closed_form(const error_transfer& e) {
    const auto [c0, c1, c2] = e.num;
    const auto [d0, d1, d2, d3] = e.den;
    return (c2 * c2 * d0 * d1 + (c1 * c1 - 2 * c0 * c2) * d0 * d3 + c0 * c0 * d2 * d3) /
           (2 * d0 * d3 * (d1 * d2 - d0 * d3));
}

// integral_0^T e^2 by classical RK4 on e's controllable canonical form: e is
// the impulse response of E(s), so x(0+) = (0, 0, 1) and q' = e^2.
double ise_rk4(const error_transfer& e, double horizon, int steps) {
    const double p0 = e.den[0] / e.den[3], p1 = e.den[1] / e.den[3], p2 = e.den[2] / e.den[3];
    const auto out = [&](const std::array<double, 3>& x) {
        return (e.num[0] * x[0] + e.num[1] * x[1] + e.num[2] * x[2]) / e.den[3];
    };
    using st = std::array<double, 4>;  // x1, x2, x3, q
    const auto f = [&](const st& s) {
        const double y = out({s[0], s[1], s[2]});
        return st{s[1], s[2], -p0 * s[0] - p1 * s[1] - p2 * s[2], y * y};
    };
    const auto axpy = [](const st& s, double h, const st& k) {
        return st{s[0] + h * k[0], s[1] + h * k[1], s[2] + h * k[2], s[3] + h * k[3]};
    };
    const double h = horizon / steps;
    st s{0.0, 0.0, 1.0, 0.0};
    for (int i = 0; i < steps; ++i) {
        const st k1 = f(s), k2 = f(axpy(s, h / 2, k1)), k3 = f(axpy(s, h / 2, k2)), k4 = f(axpy(s, h, k3));
        for (int j = 0; j < 4; ++j) s[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return s[3];
}
}  // namespace

TEST_CASE("the issue's contract compiles and gives consistent answers", "[contract]") {
    const auto piezo = sloop_test::paper_plant();
    const pid<double> c = sloop_test::table2_pid();
    step<double> s; s.amplitude = 1.5e-6;
    const auto loop = closed_loop(s, c, gain<double>{sloop_test::converter}, piezo);
    const double j_inf = exact_ise(loop);
    const double j_20ms = exact_ise(loop, 0.02);
    const auto rh = routh_hurwitz(characteristic_polynomial(loop));
    const bool stable = rh.stable; const int rhp = rh.rhp;
    const auto iv = stable_interval(loop, &pid<double>::kp);   // iv.lower, iv.upper
    const bool ok_100khz = sampled_stable(loop, 1e-5);
    const auto rh2 = routh_hurwitz(std::array<double, 6>{1, 2, 2, 4, 11, 10});

    // The ideal-derivative loop is stable in continuous time (all poles left).
    const auto poles = closed_loop_poles(loop);
    CHECK(poles.n == 3);
    CHECK(poles.abscissa() < 0.0);
    CHECK(stable);
    CHECK(rhp == 0);
    CHECK(rh.degree == 3);
    // Both costs against the error's transfer function, apart from the
    // library's loop assembly and Gramians: J(inf) in closed form, J(20 ms) by
    // RK4 at 1 us (h |s| <= 6e-4 for the poles -580 and -2.3 +- 49j, so the
    // quadrature keeps ~1e-12; 1e-9 leaves room for the closed form's rounding).
    const auto e = paper_error(c, s.amplitude);
    CHECK(j_inf == Approx(ise_closed_form(e)).epsilon(1e-9));
    CHECK(j_20ms == Approx(ise_rk4(e, 0.02, 20000)).epsilon(1e-9));
    CHECK(j_20ms < j_inf);  // the slow pair (-2.3 rad/s) has far from settled at 20 ms
    CHECK(iv.contains_current);
    CHECK(iv.lower < c.kp);
    CHECK(iv.upper > c.kp);
    // kd / dt with dt = 10 us is a huge sampled derivative gain: the paper's
    // ideal-derivative gains do not survive sampling at 100 kHz.
    CHECK_FALSE(ok_100khz);
    // Textbook (Ogata, Nise): s^5 + 2s^4 + 2s^3 + 4s^2 + 11s + 10 has 2 RHP roots.
    CHECK(rh2.rhp == 2);
    CHECK(rh2.on_axis == 0);
    CHECK_FALSE(rh2.stable);
    CHECK(rh2.epsilon_used);
}
}  // namespace analysis_contract_test
