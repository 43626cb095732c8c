// Observer-based state feedback with integral action, designed as LQG
// (issue 12, item 2), on a lightly damped stage (1 kHz, damping 0.01)
// sampled at 100 kHz. Checked by the separation principle (the loop's
// eigenvalues are those of the regulator and of the observer), by the loop
// written out by hand, and by zero steady-state error on a step.
#include <sloop/blocks/state_space.hpp>
#include <sloop/control/state_feedback.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/simulate.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/discretize.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace control_state_feedback_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

constexpr double dt = 1e-5;

// x = [position um; velocity um/s], 1 um/V static gain.
state_space<double, 2, 1, 1> resonant_stage() {
    const double w = 2.0 * std::numbers::pi * 1000.0, z = 0.01;
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -w * w, -2 * z * w;
    p.B << 0, w * w;
    p.C << 1, 0;
    return p;
}

state_feedback<double, 2> design(const discrete_state_space<double, 2, 1, 1>& m) {
    const matrix<double, 2, 2> Q = vector<double, 2>(1.0, 1e-8).asDiagonal();
    const matrix<double, 2, 2> W = vector<double, 2>(1e-6, 1.0).asDiagonal();
    return lqg_tracking<2>(m, Q, 1e8, 1e-2, W, 1e-4);
}

}  // namespace

TEST_CASE("LQG with integral action: the loop's eigenvalues are the regulator's and the observer's", "[control][lqg]") {
    const auto m = zoh(resonant_stage(), dt);
    const auto c = design(m);
    // The closed loop [x; z; xh] written out from the block's equations.
    matrix<double, 5, 5> F = matrix<double, 5, 5>::Zero();
    const matrix<double, 1, 2> K = c.K;
    // u = -K xh + ki z
    F.block<2, 2>(0, 0) = m.A;
    F.block<2, 1>(0, 2) = m.B * c.ki;
    F.block<2, 2>(0, 3) = -m.B * K;
    F.block<1, 2>(2, 0) = -dt * m.C;
    F(2, 2) = 1.0;
    F.block<2, 2>(3, 0) = c.L * m.C;
    F.block<2, 1>(3, 2) = m.B * c.ki;
    F.block<2, 2>(3, 3) = m.A - m.B * K - c.L * m.C;
    // Separation: the regulator of the augmented model and the observer.
    matrix<double, 3, 3> Ar = matrix<double, 3, 3>::Zero();
    Ar.block<2, 2>(0, 0) = m.A - m.B * K;
    Ar.block<2, 1>(0, 2) = m.B * c.ki;
    Ar.block<1, 2>(2, 0) = -dt * m.C;
    Ar(2, 2) = 1.0;
    const matrix<double, 2, 2> Ao = m.A - c.L * m.C;
    // det(zI - F) = det(zI - Ar) det(zI - Ao) at points off the spectrum (the
    // eigenvalues themselves cluster near z = 1 and are ill-conditioned;
    // the determinants are not).
    using cm5 = Eigen::Matrix<std::complex<double>, 5, 5>;
    using cm3 = Eigen::Matrix<std::complex<double>, 3, 3>;
    using cm2 = Eigen::Matrix<std::complex<double>, 2, 2>;
    for (const std::complex<double> zp : {std::complex<double>(1.5, 0.0), std::complex<double>(0.3, 0.9),
                                          std::complex<double>(-0.7, -0.2), std::complex<double>(1.01, 0.05)}) {
        const std::complex<double> lhs = (zp * cm5::Identity() - F.cast<std::complex<double>>()).determinant();
        const std::complex<double> rhs = (zp * cm3::Identity() - Ar.cast<std::complex<double>>()).determinant() *
                                         (zp * cm2::Identity() - Ao.cast<std::complex<double>>()).determinant();
        CHECK(std::abs(lhs - rhs) <= 1e-10 * std::abs(rhs));
    }
    const Eigen::EigenSolver<matrix<double, 5, 5>> loop_ev(F, false);
    CHECK(loop_ev.eigenvalues().cwiseAbs().maxCoeff() < 1.0);
}

TEST_CASE("LQG tracks a step with no steady-state error, as the hand-written loop does", "[control][lqg][loop]") {
    const auto p = resonant_stage();
    const auto m = zoh(p, dt);
    const auto c = design(m);
    const auto loop = closed_loop(step<double>{}, c, p);  // the true plant, advanced by its own ZOH
    const horizon<double> h{.dt = dt, .duration = 0.05};
    const auto tr = simulate(loop, h);
    REQUIRE_FALSE(tr.diverged);
    CHECK(std::abs(tr.output.back()(0) - 1.0) < 1e-6);
    // By hand: plant, integrator and observer, sample by sample.
    vector<double, 2> x = vector<double, 2>::Zero(), xh = vector<double, 2>::Zero();
    double z = 0.0, sum = 0.0;
    for (long k = 0; k < h.steps(); ++k) {
        const double y = (m.C * x)(0);
        const double e = 1.0 - y;
        sum += e * e;
        const double u = -(c.K * xh)(0) + c.ki * z;
        z += dt * e;
        xh = m.A * xh + m.B * u + c.L * (y - (m.C * xh)(0));
        x = m.A * x + m.B * u;
    }
    CHECK(ise(loop, h) == Approx(sum * dt).epsilon(1e-10));
    // The same controller around the identified-model route (a discrete plant).
    CHECK(ise(closed_loop(step<double>{}, c, m), h) == Approx(sum * dt).epsilon(1e-10));
}

TEST_CASE("state_feedback refuses bad parameters", "[control][lqg][errors]") {
    auto c = design(zoh(resonant_stage(), dt));
    c.ki = std::nan("");
    CHECK_THROWS_WITH(closed_loop(step<double>{}, c, resonant_stage()), Catch::Contains("state_feedback: ki = nan"));
    auto m = zoh(resonant_stage(), dt);
    m.D << 0.5;
    CHECK_THROWS_WITH(design(m), Catch::Contains("lqg_tracking: the model has feedthrough"));
}

}  // namespace control_state_feedback_test
