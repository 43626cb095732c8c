// ARX least squares against the generating difference equation, and the
// residual tests against cases whose answer is known (right model: white and
// independent; wrong order or wrong gain: detected).

#include <catch2/catch.hpp>

#include "known_system.hpp"

#include <sloop/ident/arx.hpp>
#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/validation.hpp>

namespace ident_arx_validation_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace ident_test;

namespace {
// y[k] = 1.5 y[k-1] - 0.7 y[k-2] + u[k-1] + 0.5 u[k-2] + e[k]
Eigen::VectorXd arx_data(const Eigen::VectorXd& u, const Eigen::VectorXd& e) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(u.size());
    for (Eigen::Index k = 2; k < u.size(); ++k) y(k) = 1.5 * y(k - 1) - 0.7 * y(k - 2) + u(k - 1) + 0.5 * u(k - 2) + e(k);
    return y;
}
}  // namespace

TEST_CASE("ARX recovers the difference equation", "[ident][arx]") {
    const Eigen::VectorXd u = white(5000, 1, 51);
    const auto exact = arx<2, 2, 1>(u, arx_data(u, Eigen::VectorXd::Zero(5000)));
    CHECK(exact.a(0) == Approx(-1.5).margin(1e-10));
    CHECK(exact.a(1) == Approx(0.7).margin(1e-10));
    CHECK(exact.b(0) == Approx(1.0).margin(1e-10));
    CHECK(exact.b(1) == Approx(0.5).margin(1e-10));
    // equation noise is white, so least squares is consistent: sigma 0.1 over
    // 5000 samples gives standard errors ~2e-3; tolerance 0.02
    const Eigen::VectorXd e = white(5000, 1, 52, 0.1);
    const auto noisy = arx<2, 2, 1>(u, arx_data(u, e));
    CHECK(noisy.a(0) == Approx(-1.5).margin(0.02));
    CHECK(noisy.a(1) == Approx(0.7).margin(0.02));
    CHECK(noisy.b(0) == Approx(1.0).margin(0.02));
    CHECK(noisy.b(1) == Approx(0.5).margin(0.02));
    CHECK(noisy.noise_variance == Approx(0.01).epsilon(0.1));
}

TEST_CASE("ARX near the ends of the double range: the same model, or a named error", "[ident][arx]") {
    // y scaled by s and u by r: a is unchanged and b scales by s / r, exactly
    // the unscaled fit's (the fuzzer found data near 1.8e308 returning NaN)
    const Eigen::VectorXd u = white(800, 1, 54);
    const Eigen::VectorXd y = arx_data(u, white(800, 1, 55, 0.05));
    const auto base = arx<2, 2, 1>(u, y);
    // (the equation error's variance, in y's units squared, must stay in range: y up to ~1e150)
    for (const auto& [s, r] : {std::pair{1e150, 1.0}, std::pair{1e-300, 1e-300}, std::pair{1e100, 1e-200}}) {
        const Eigen::VectorXd ys = y * s, us = u * r;
        const auto m = arx<2, 2, 1>(us, ys);
        INFO("y scaled by " << s << ", u by " << r);
        CHECK((m.a - base.a).cwiseAbs().maxCoeff() <= 1e-12);
        CHECK(((m.b * (r / s)) - base.b).cwiseAbs().maxCoeff() <= 1e-12);
    }
    // b, or the variance, beyond the double range: an error that names arx, not inf or NaN
    CHECK_THROWS_WITH((arx<2, 2, 1>(Eigen::VectorXd(u * 1e-300), Eigen::VectorXd(y * 1e100))),
                      Catch::Contains("arx: the least-squares solution or its equation error is not finite"));
    CHECK_THROWS_WITH((arx<2, 2, 1>(u, Eigen::VectorXd(y * 1e300))),
                      Catch::Contains("arx: the least-squares solution or its equation error is not finite"));
}

TEST_CASE("ARX state-space form reproduces the difference equation", "[ident][arx]") {
    arx_model<2, 3, 0> m;  // Nk = 0: a direct feedthrough b1
    m.a << -1.2, 0.5;
    m.b << 0.3, 1.0, -0.4;
    const auto ss = m.state_space();
    static_assert(decltype(ss)::states == 2);
    const Eigen::VectorXd u = white(200, 1, 53);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(200);
    for (Eigen::Index k = 0; k < 200; ++k) {
        y(k) = 0.3 * u(k) + (k >= 1 ? 1.2 * y(k - 1) + 1.0 * u(k - 1) : 0.0) + (k >= 2 ? -0.5 * y(k - 2) - 0.4 * u(k - 2) : 0.0);
    }
    CHECK((simulate_output(ss, ss.initial_state(), u) - y).cwiseAbs().maxCoeff() < 1e-10);
    CHECK_THROWS_AS((arx<2, 2, 1>(Eigen::VectorXd::Ones(100), Eigen::VectorXd::Ones(100))), std::domain_error);
}

TEST_CASE("residual tests accept the right model and reject wrong ones", "[ident][validation]") {
    const auto truth = siso4();
    const Eigen::Index n = 4000;
    const Eigen::VectorXd u = white(n, 1, 61);
    const Eigen::VectorXd y = Eigen::VectorXd(simulate_output(truth, truth.initial_state(), u)) + white(n, 1, 62, 0.05);
    // the true model leaves exactly the white noise, independent of u
    const auto right = analyze_residuals(truth, truth.initial_state(), u, y);
    CHECK(right.auto_bound == Approx(2.5758 / std::sqrt(4000.0)).epsilon(1e-4));
    CHECK(right.autocorrelation(0, 0) == Approx(1.0));
    CHECK(right.white);
    CHECK(right.independent);
    // a first-order model of the wrong dynamics leaves coloured,
    // input-dependent residuals (built by hand: an order-1 subspace fit of
    // this record can come out unstable, which fit_input_matrices rightly refuses)
    discrete_state_space<double, 1, 1, 1> low;
    low.A << 0.5;
    low.B << 1.0;
    low.C << 1.0;
    const auto wrong = analyze_residuals(low, vector<double, 1>::Zero().eval(), u, y);
    CHECK_FALSE(wrong.white);
    CHECK_FALSE(wrong.independent);
    // a gain error of 10% correlates the residual with the input
    auto scaled = truth;
    scaled.B *= 1.1;
    CHECK_FALSE(analyze_residuals(scaled, truth.initial_state(), u, y).independent);
}
}  // namespace ident_arx_validation_test
