// Frequency response of plants, of the PID as pid::step runs it, and of the
// loop transfer, against closed forms and a simulation of pid::step; Bode
// and Nyquist tables; bad input. (MPFR references: response_mpfr_test.cpp.)
#ifndef EIGEN_RUNTIME_NO_MALLOC  // tests/frequency/extra.cmake sets it for the whole target
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <sloop/loop/small_signal.hpp>
#include <sloop/frequency/response.hpp>
#include <sloop/frequency/bode.hpp>
#include <sloop/frequency/bode_csv.hpp>
#include <sloop/reference/references.hpp>

#include "paper_fixture.hpp"
#include "frequency_loops.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace frequency_response_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using cd = std::complex<double>;

using namespace frequency_test;

TEST_CASE("plant_transfer matches the closed forms of first- and third-order lags", "[frequency]") {
    double worst = 0.0;
    for (double w : {1e-3, 0.1, 1.0, 7.0, 1e3}) {
        worst = std::max(worst, rel(plant_transfer(first_order(2.0, 3.0), w), 3.0 / (cd(0, w) + 2.0)));
        worst = std::max(worst, rel(plant_transfer(triple_lag(), w), 1.0 / std::pow(cd(0, w) + 1.0, 3)));
    }
    INFO("worst relative error " << worst);
    CHECK(worst < 1e-14);
}

TEST_CASE("controller_transfer: continuous closed form, ideal and filtered derivative", "[frequency]") {
    const pid<double> c = make(2.0, 3.0, 0.5, 0.01);
    for (double w : {0.1, 1.0, 100.0}) {
        const cd s(0, w);
        CHECK(rel(controller_transfer(c, w), 2.0 + 3.0 / s + 0.5 * s / (0.01 * s + 1.0)) < 1e-15);
        CHECK(rel(controller_transfer(make(2, 3, 0.5, 0), w), 2.0 + 3.0 / s + 0.5 * s) < 1e-15);
    }
}

// The derived z-transfer against pid::step itself: drive it with e_k =
// cos(theta k) and sin(theta k); after the derivative filter's transient,
// the first differences u_k - u_{k-1} equal Re/Im of C(z)(1 - 1/z) z^k (the
// integrator's start-up offset is a constant and drops out of differences).
TEST_CASE("the sampled PID transfer is what pid::step computes", "[frequency]") {
    double worst = 0.0;
    for (const auto& c : {sloop_test::table2_pi(2.4951e-3, 0.0), make(2, 8, 5e-3, 1e-4), make(1.5, 40.0, 0.0, 0.0),
                          make(0.0, 0.0, 1e-3, 3e-5)}) {
        for (double dt : {1e-5, 1e-4}) {
            for (double frac : {0.003, 0.1, 0.5, 0.97, 1.0}) {
                const double w = frac * std::numbers::pi / dt;
                const cd z = std::polar(1.0, w * dt);
                const cd cz = controller_transfer(c, w, dt);
                pid<double> run = c;
                run.windup = anti_windup::none;
                auto sc = run.initial_state(), ss = run.initial_state();
                const limits<double, 1> open{};
                const int n = 4000;
                double pc = 0.0, ps = 0.0, scale = 0.0;
                for (int k = 0; k < n; ++k) {
                    const double th = w * dt * k;
                    const double uc = run.step(sc, vector<double, 1>::Constant(std::cos(th)), vector<double, 1>::Zero(), dt, open)(0);
                    const double us = run.step(ss, vector<double, 1>::Constant(std::sin(th)), vector<double, 1>::Zero(), dt, open)(0);
                    scale = std::max(scale, std::abs(cz));
                    if (k > n / 2) {
                        const cd want = cz * (1.0 - 1.0 / z) * std::pow(z, k);
                        worst = std::max(worst, std::abs((uc - pc) - want.real()) / scale);
                        worst = std::max(worst, std::abs((us - ps) - want.imag()) / scale);
                    }
                    pc = uc;
                    ps = us;
                }
            }
        }
    }
    INFO("worst difference / |C| " << worst);
    CHECK(worst < 1e-9);
}

TEST_CASE("loop_transfer is C * drive * P, continuous and sampled, and converges as dt shrinks", "[frequency]") {
    const auto plant = first_order(2.0, 3.0);
    const pid<double> c = make(1.5, 4.0, 0.2, 0.01);
    const auto loop = closed_loop(step<double>{1.0}, c, series(gain<double>{2.0}, gain<double>{0.5}), plant);
    for (double w : {0.05, 1.0, 20.0}) {
        const cd s(0, w);
        CHECK(rel(loop_transfer(loop, w), (1.5 + 4.0 / s + 0.2 * s / (0.01 * s + 1.0)) * 3.0 / (s + 2.0)) < 1e-15);
        const double dt = 1e-3;
        CHECK(rel(loop_transfer(loop, w, dt), controller_transfer(c, w, dt) * plant_transfer(plant, w, dt)) < 1e-14);
        const frequency_response f(loop, dt);
        CHECK(f(w) == loop_transfer(loop, w, dt));
        CHECK(std::abs(f.sensitivity(w) - 1.0 / (1.0 + f(w))) < 1e-15);
    }
    // First order in dt: the ZOH half-sample lag and the Euler integrator.
    double prev = 1.0;
    for (double dt : {1e-3, 1e-4, 1e-5, 1e-6}) {
        const double e = rel(loop_transfer(loop, 1.0, dt), loop_transfer(loop, 1.0));
        CHECK(e < prev / 5.0);
        prev = e;
    }
    CHECK(prev < 1e-5);
}

TEST_CASE("frequency_response evaluates without heap allocation", "[frequency]") {
    auto p = state_space<double, 6, 1, 1>{};
    p.A.setIdentity();
    p.A *= -2.0;
    p.A(0, 5) = 1.0;
    p.B.setOnes();
    p.C.setOnes();
    const auto loop = closed_loop(step<double>{1.0}, make(1, 2, 0.1, 0.01), gain<double>{3.0}, p);
    const frequency_response fc(loop);
    const frequency_response fd(loop, 1e-3);
    Eigen::internal::set_is_malloc_allowed(false);
    cd acc = 0.0;
    for (double w = 0.1; w < 3000.0; w *= 1.5) acc += fc.loop_at(w) + fd.loop_at(w) + fd.sensitivity(w);
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(std::isfinite(acc.real()));
}

TEST_CASE("bode and nyquist tables, unwrapped phase, CSV", "[frequency]") {
    const auto loop = closed_loop(step<double>{1.0}, make(2.0, 0.0, 0.0, 0.0), gain<double>{1.0}, triple_lag());
    const auto b = bode(loop, 0.01, 100.0, 201);
    REQUIRE(b.w.size() == 201);
    CHECK(b.w.front() == 0.01);
    CHECK(b.w.back() == 100.0);
    for (std::size_t i = 0; i < b.w.size(); ++i) {
        const double w = b.w[i];
        CHECK(b.magnitude[i] == Approx(20.0 * std::log10(2.0 / std::pow(1.0 + w * w, 1.5))).margin(1e-12));
        // Unwrapped: -3 atan(w), down to almost -270 degrees, no jump of 360.
        CHECK(b.phase[i] == Approx(-3.0 * std::atan(w) * 180.0 / std::numbers::pi).margin(1e-10));
    }
    const auto n = nyquist(loop, 0.01, 100.0, 11);
    for (std::size_t i = 0; i < n.w.size(); ++i) {
        const cd l = 2.0 / std::pow(cd(0, n.w[i]) + 1.0, 3);
        CHECK(std::abs(cd(n.re[i], n.im[i]) - l) < 1e-14);
    }
    const auto bd = bode(loop, 1.0, std::numbers::pi / 0.1, 50, 0.1);
    CHECK(bd.w.back() == std::numbers::pi / 0.1);
    const std::string path = "/tmp/sloop_frequency_bode_test.csv";
    write_csv(path, b);
    std::ifstream in(path);
    std::string header;
    std::getline(in, header);
    CHECK(header == "w,magnitude_db,phase_deg");
    std::remove(path.c_str());
}

TEST_CASE("bad input: frequencies, sample times and nonlinear drives name the argument", "[frequency]") {
    const auto loop = closed_loop(step<double>{1.0}, make(1, 1, 0, 0), gain<double>{1.0}, first_order(1, 1));
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(loop_transfer(loop, -1.0), "loop_transfer: w = -1, expected a positive finite frequency (rad/s)");
    CHECK_THROWS_WITH(loop_transfer(loop, 0.0), Catch::Contains("loop_transfer: w = 0"));
    CHECK_THROWS_WITH(loop_transfer(loop, nan), Catch::Contains("w = nan"));
    CHECK_THROWS_WITH(loop_transfer(loop, inf), Catch::Contains("w = inf"));
    CHECK_THROWS_WITH(loop_transfer(loop, 1.0, nan), Catch::Contains("loop_transfer: dt = nan"));
    CHECK_THROWS_WITH(loop_transfer(loop, 1.0, 0.0), Catch::Contains("dt = 0"));
    CHECK_THROWS_WITH(loop_transfer(loop, 1.0, -1e-3), Catch::Contains("dt = -0.001"));
    CHECK_THROWS_WITH(loop_transfer(loop, 4000.0, 1e-3), Catch::Contains("loop_transfer: w = 4000") && Catch::Contains("Nyquist"));
    CHECK_NOTHROW(loop_transfer(loop, std::numbers::pi / 1e-3, 1e-3));
    CHECK_THROWS_WITH(controller_transfer(make(1, 1, 0, 0), -2.0), Catch::Contains("controller_transfer: w = -2"));
    CHECK_THROWS_WITH(plant_transfer(first_order(1, 1), 1.0, inf), Catch::Contains("plant_transfer: dt = inf"));
    CHECK_THROWS_WITH(frequency_response(loop)(-3.0), Catch::Contains("w = -3"));
    const auto saturating = closed_loop(step<double>{1.0}, make(1, 1, 0, 0),
                                        series(gain<double>{2.0}, saturation<double>{0.0, 180.0}), first_order(1, 1));
    // a saturating drive enters by its small-signal gain (2 here, mid-range)
    CHECK(loop_transfer(saturating, 1.0) == loop_transfer(small_signal_loop(saturating), 1.0));
    CHECK(std::abs(loop_transfer(saturating, 1.0, 1e-3) - loop_transfer(small_signal_loop(saturating), 1.0, 1e-3)) == 0.0);
    CHECK(std::abs(drive_gain(saturating.drive) - 2.0) <= 1e-9);
    CHECK_THROWS_WITH(bode(loop, 1.0, 0.5, 10), Catch::Contains("bode: w_max = 0.5"));
    CHECK_THROWS_WITH(bode(loop, 1.0, 10.0, 1), Catch::Contains("bode: n = 1"));
    CHECK_THROWS_WITH(bode(loop, 1.0, 4000.0, 10, 1e-3), Catch::Contains("w_max = 4000"));
}

}  // namespace frequency_response_test
