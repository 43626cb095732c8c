// Discrete filters and a controller in series with one (issue 12, item 2).
// The bilinear transform is compared with scipy.signal.bilinear (values
// recorded below, printed by /usr/bin/python3 with scipy 1.10), with its
// defining identity H(z = e^{jw dt}) = H(s = j K tan(w dt / 2)), and the
// recursion with the difference equation summed over the whole history.
#include <sloop/blocks/state_space.hpp>
#include <sloop/control/filters.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/tunable.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/tune/tune.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

namespace control_filters_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using cd = std::complex<double>;

namespace {

constexpr double dt = 1e-4;
const double w0 = 2.0 * std::numbers::pi * 1000.0;

template <int Nb, int Na>
void check_coefficients(const discrete_transfer_function<double, Nb, Na>& f, const std::array<double, Nb>& b,
                        const std::array<double, Na>& a) {
    for (int i = 0; i < Nb; ++i) CHECK(f.b[static_cast<std::size_t>(i)] == Approx(b[static_cast<std::size_t>(i)]).epsilon(1e-13));
    for (int i = 0; i < Na; ++i) CHECK(f.a[static_cast<std::size_t>(i)] == Approx(a[static_cast<std::size_t>(i)]).epsilon(1e-13));
}

// H(s) from coefficients, highest power first.
template <std::size_t M>
cd eval_s(const std::array<double, M>& c, cd s) {
    cd v = 0.0;
    for (const double x : c) v = v * s + x;
    return v;
}

}  // namespace

TEST_CASE("bilinear agrees with scipy.signal.bilinear", "[control][filters]") {
    // num = [1, 2 0.05 w0, w0^2], den = [1, 2 0.5 w0, w0^2], fs = 1e4.
    const std::array<double, 3> num{1.0, 2.0 * 0.05 * w0, w0 * w0}, den{1.0, 2.0 * 0.5 * w0, w0 * w0};
    check_coefficients<3, 3>(bilinear<2>(num, den, dt), {0.79987806469072653, -1.2758616540728207, 0.75540652351088799},
                             {1.0, -1.2758616540728207, 0.55528458820161442});
    // The same prewarped at w0 (scipy: fs = w0 / (2 tan(w0 dt / 2))): notch() is that filter.
    check_coefficients<3, 3>(notch(w0, 0.05, 0.5, dt), {0.79557549197925592, -1.25051643084874, 0.75014782353020171},
                             {1.0, -1.25051643084874, 0.54572331550945763});
    // k (s/wz + 1)/(s/wp + 1), k = 2, wz = 2 pi 200, wp = 2 pi 2000, not prewarped.
    const double wz = 2.0 * std::numbers::pi * 200.0, wp = 2.0 * std::numbers::pi * 2000.0;
    check_coefficients<2, 2>(bilinear<1>({2.0 / wz, 2.0}, {1.0 / wp, 1.0}, dt), {13.054348188289323, -11.510870007909173},
                             {1.0, -0.22826090980992492});
    // wc^2 / (s^2 + 2 zeta wc s + wc^2), wc = 2 pi 500, zeta = 1/sqrt(2), not prewarped.
    const double wc = 2.0 * std::numbers::pi * 500.0, z = std::numbers::sqrt2 / 2.0;
    check_coefficients<3, 3>(bilinear<2>({0.0, 0.0, wc * wc}, {1.0, 2.0 * z * wc, wc * wc}, dt),
                             {0.019789582663819173, 0.039579165327638346, 0.019789582663819173},
                             {1.0, -1.5645039861011989, 0.64366231675647578});
}

TEST_CASE("a prewarped filter equals its continuous form at the warped frequency", "[control][filters]") {
    // Tustin maps z = e^{jw dt} to s = j K tan(w dt / 2): the identity holds
    // at every w below Nyquist, and at the prewarp frequency s = j w.
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> frac(0.01, 0.99);
    const std::array<double, 3> num{1.0, 2.0 * 0.02 * w0, w0 * w0}, den{1.0, 2.0 * 0.7 * w0, w0 * w0};
    const auto f = notch(w0, 0.02, 0.7, dt);
    const double k = w0 / std::tan(w0 * dt / 2.0);
    for (int i = 0; i < 200; ++i) {
        const double w = frac(rng) * std::numbers::pi / dt;
        const cd s(0.0, k * std::tan(w * dt / 2.0));
        const cd want = eval_s(num, s) / eval_s(den, s);
        CHECK(std::abs(f.response(w) - want) <= 1e-12 * std::max(1.0, std::abs(want)));
    }
    // The notch's depth falls exactly on w0: zeta_zero / zeta_pole.
    CHECK(std::abs(f.response(w0)) == Approx(0.02 / 0.7).epsilon(1e-12));
    CHECK(std::abs(f.response(1e-3)) == Approx(1.0).epsilon(1e-9));  // unity far below
    // Low-pass: |H| = 1/(2 zeta) at its prewarped corner; DC gain 1.
    const auto lp = low_pass(w0, 0.25, dt);
    CHECK(std::abs(lp.response(w0)) == Approx(2.0).epsilon(1e-12));
    CHECK(std::abs(lp.response(0.0)) == Approx(1.0).epsilon(1e-12));
    // Lead: the phase at sqrt(wz wp) is asin((wp - wz)/(wp + wz)) (the peak of the continuous lead).
    const double wz = 2.0 * std::numbers::pi * 100.0, wp = 2.0 * std::numbers::pi * 900.0;
    const auto lead = lead_lag(3.0, wz, wp, dt);
    CHECK(std::arg(lead.response(std::sqrt(wz * wp))) == Approx(std::asin((wp - wz) / (wp + wz))).epsilon(1e-12));
    CHECK(std::abs(lead.response(0.0)) == Approx(3.0).epsilon(1e-12));
}

TEST_CASE("the recursion is the difference equation over the whole history", "[control][filters]") {
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    // Not normalized (a0 = 2), third order with fewer numerator terms.
    discrete_transfer_function<double, 2, 4> f;
    f.b = {0.5, -0.3};
    f.a = {2.0, -1.1, 0.4, -0.05};
    f.dt = 1.0;
    f.validate();
    auto s = f.initial_state();
    std::vector<double> u, y;
    for (int k = 0; k < 300; ++k) {
        u.push_back(g(rng));
        double acc = 0.0;  // a0 y[k] = sum b_i u[k-i] - sum_{i>=1} a_i y[k-i]
        for (int i = 0; i < 2; ++i)
            if (k - i >= 0) acc += f.b[static_cast<std::size_t>(i)] * u[static_cast<std::size_t>(k - i)];
        for (int i = 1; i < 4; ++i)
            if (k - i >= 0) acc -= f.a[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(k - i)];
        y.push_back(acc / 2.0);
        CHECK(f.step(s, u.back()) == Approx(y.back()).epsilon(1e-12).margin(1e-14));
    }
    // On dual numbers the derivative of y[k] with respect to a scaling of
    // the whole input is y[k] itself (the filter is linear).
    const auto fd = f.cast<dual<double, 1>>();
    auto sd = fd.initial_state();
    for (int k = 0; k < 300; ++k) {
        const dual<double, 1> out = fd.step(sd, u[static_cast<std::size_t>(k)] * dual<double, 1>::variable(1.0, 0));
        CHECK(out.derivative(0) == Approx(y[static_cast<std::size_t>(k)]).epsilon(1e-12).margin(1e-14));
    }
}

TEST_CASE("bad filter parameters are refused with a sentence", "[control][filters][errors]") {
    CHECK_THROWS_WITH(notch(4e4, 0.05, 0.5, dt), Catch::Contains("notch: w0 = 40000") && Catch::Contains("below Nyquist"));
    CHECK_THROWS_WITH(notch(w0, 0.05, 0.0, dt), Catch::Contains("notch: zeta_pole = 0"));
    CHECK_THROWS_WITH(low_pass(w0, -1.0, dt), Catch::Contains("low_pass: zeta = -1"));
    CHECK_THROWS_WITH(lead_lag(std::nan(""), 1.0, 2.0, dt), Catch::Contains("lead_lag: k = nan"));
    CHECK_THROWS_WITH(bilinear<1>({1.0, 1.0}, {1.0, 1.0}, 0.0), Catch::Contains("bilinear: dt = 0"));
    discrete_transfer_function<double, 2, 2> f;
    f.b = {1.0, 0.0};
    f.a = {0.0, 1.0};
    CHECK_THROWS_WITH(f.validate(), Catch::Contains("a[0] = 0"));
    f.a = {1.0, std::nan("")};
    CHECK_THROWS_WITH(f.validate(), Catch::Contains("discrete_transfer_function: a[1] = nan"));
}

TEST_CASE("series(pid, notch) is a tunable controller: the loop is the hand-written recursion", "[control][filters][loop]") {
    // 1/(s + 1) sampled at dt, a P controller through a low-pass, a unit step.
    state_space<double, 1, 1, 1> p;
    p.A << -50.0;
    p.B << 50.0;
    p.C << 1.0;
    const double h_dt = 1e-3;
    const auto filt = low_pass(2.0 * std::numbers::pi * 40.0, 0.6, h_dt);
    const auto c = series(pid<double>{.kp = 2.0, .ki = 30.0}, filt);
    STATIC_REQUIRE(Controller<decltype(c)>);
    STATIC_REQUIRE(Tunable<decltype(c)>);
    const auto loop = closed_loop(step<double>{}, c, p);
    const horizon<double> h{.dt = h_dt, .duration = 1.0};
    // By hand: e, PI (forward Euler), the filter's own difference equation, ZOH plant.
    const auto d = zoh(p, h_dt);
    double x = 0.0, z = 0.0, sum = 0.0;
    double u1 = 0.0, u2 = 0.0, v1 = 0.0, v2 = 0.0;
    for (long k = 0; k < h.steps(); ++k) {
        const double e = 1.0 - x;
        sum += e * e;
        const double u = 2.0 * e + z;
        z += 30.0 * h_dt * e;
        const double v = filt.b[0] * u + filt.b[1] * u1 + filt.b[2] * u2 - filt.a[1] * v1 - filt.a[2] * v2;
        u2 = u1;
        u1 = u;
        v2 = v1;
        v1 = v;
        x = d.A(0, 0) * x + d.B(0, 0) * v;
    }
    CHECK(ise(loop, h) == Approx(sum * h_dt).epsilon(1e-12));
    // Tuned over the pid's gains (the filter is kept), by simplex and by
    // exact gradients through the filter: the same least cost.
    const vector<double, 3> lo(0.1, 0.0, 0.0), hi(10.0, 200.0, 0.0);
    const auto t_nm = tune(loop, h, nelder_mead{.tol_x = 1e-10, .tol_f = 1e-12}, lo, hi);
    const auto t_bf = tune(loop, h, bfgs{}, lo, hi);
    CHECK(t_nm.cost < t_nm.start_cost);
    CHECK(t_bf.cost == Approx(t_nm.cost).epsilon(1e-6));
    CHECK(t_nm.controller.filter.b == filt.b);
    CHECK(ise(loop.with_controller(t_nm.controller), h) == t_nm.cost);
}

}  // namespace control_filters_test
