// Play and Prandtl-Ishlinskii operators against hand-computed sequences, the
// inverse construction against composition, and the fit against known weights.

#include <sloop/hysteresis/fit_operators.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace sloop;

namespace {
Eigen::VectorXd random_walk(int n, unsigned seed, double scale) {
    std::mt19937 gen(seed);
    std::normal_distribution<double> d(0.0, scale);
    Eigen::VectorXd v(n);
    double x = 0.0;
    for (int k = 0; k < n; ++k) v(k) = x += d(gen);
    return v;
}
}  // namespace

TEST_CASE("play operator follows the hand-computed backlash sequence", "[hysteresis][play]") {
    // r = 1 from rest at 0: input 0.5 stays inside the band, 2 drags the
    // output to 1, 1.5 stays, -1 drags it to 0, 0.5 stays at 0.
    const double in[] = {0.5, 2.0, 1.5, -1.0, 0.5, 3.0};
    const double expected[] = {0.0, 1.0, 1.0, 0.0, 0.0, 2.0};
    double z = 0.0;
    for (int k = 0; k < 6; ++k) {
        z = play(in[k], 1.0, z);
        CHECK(z == expected[k]);
    }
}

TEST_CASE("PI operator with two plays matches the hand sum", "[hysteresis][pi]") {
    prandtl_ishlinskii<double, 2> pi;
    pi.thresholds << 0.0, 1.0;
    pi.weights << 1.0, 2.0;
    Eigen::VectorXd v(5);
    v << 2.0, 1.5, 0.0, -2.0, 1.0;
    // play r=1 gives 1, 1, 1, -1, 0; y = v + 2 * play.
    Eigen::VectorXd expected(5);
    expected << 4.0, 3.5, 2.0, -4.0, 1.0;
    CHECK((pi.response(v) - expected).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("inverse PI from the Kuhnen formula on a two-play example", "[hysteresis][pi]") {
    prandtl_ishlinskii<double, 2> pi;
    pi.thresholds << 0.0, 1.0;
    pi.weights << 1.0, 2.0;
    const auto inv = pi.inverse();
    // r'_1 = w_0 (r_1 - r_0) = 1, w'_0 = 1, w'_1 = -2 / (3 * 1).
    CHECK(inv.thresholds(1) == 1.0);
    CHECK(inv.weights(0) == 1.0);
    CHECK(inv.weights(1) == Approx(-2.0 / 3.0).epsilon(1e-15));
    // Loading from 0: y = v up to v = 1, slope 3 above, so y = 7 at v = 3.
    Eigen::VectorXd y(1);
    y << 7.0;
    CHECK(inv.response(y)(0) == Approx(3.0).epsilon(1e-14));
}

TEST_CASE("inverse composed with the operator is the identity on random inputs", "[hysteresis][pi]") {
    prandtl_ishlinskii<double, 10> pi;
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> w(0.05, 1.0);
    for (int i = 0; i < 10; ++i) {
        pi.thresholds(i) = 0.3 * i;
        pi.weights(i) = w(gen);
    }
    pi.input_offset = 0.4;
    pi.output_offset = -1.2;
    const Eigen::VectorXd v = random_walk(3000, 3, 0.3);
    const Eigen::VectorXd back = pi.inverse().response(pi.response(v));
    // Each sample passes through 20 plays and two dot products of O(1)
    // terms whose magnitude is about max|v| * sum w: a few hundred ulps.
    const double scale = v.cwiseAbs().maxCoeff();
    CHECK((back - v).cwiseAbs().maxCoeff() <= 1e-12 * scale);
    // And the other way round, operator after inverse.
    const Eigen::VectorXd fwd = pi.response(pi.inverse().response(v));
    CHECK((fwd - v).cwiseAbs().maxCoeff() <= 1e-12 * scale);
}

TEST_CASE("inverse from a non-virgin memory continues the identity", "[hysteresis][pi]") {
    prandtl_ishlinskii<double, 6> pi;
    pi.thresholds << 0.0, 0.2, 0.5, 0.9, 1.4, 2.0;
    pi.weights << 0.5, 0.3, -0.1, 0.4, 0.2, 0.1;  // one negative weight, partial sums still positive
    const Eigen::VectorXd v = random_walk(2000, 11, 0.2);
    auto s = pi.initial_state();
    Eigen::VectorXd y(v.size());
    for (Eigen::Index k = 0; k < v.size(); ++k) y(k) = pi.update(s, v(k));
    // Split the record: the inverse built from the memory at sample 999
    // must reproduce v from sample 1000 on.
    auto s2 = pi.initial_state();
    for (int k = 0; k < 1000; ++k) pi.update(s2, v(k));
    const auto inv = pi.inverse(s2);
    auto si = inv.initial_state();
    double worst = 0.0;
    for (Eigen::Index k = 1000; k < v.size(); ++k) worst = std::max(worst, std::abs(inv.update(si, y(k)) - v(k)));
    CHECK(worst <= 1e-12 * v.cwiseAbs().maxCoeff());
    // The inverse of the inverse is the operator again.
    const auto back = pi.inverse().inverse();
    CHECK((back.thresholds - pi.thresholds).norm() <= 1e-14);
    CHECK((back.weights - pi.weights).norm() <= 1e-14);
}

TEST_CASE("inverse refuses a non-increasing operator", "[hysteresis][pi]") {
    prandtl_ishlinskii<double, 2> pi;
    pi.thresholds << 0.0, 1.0;
    pi.weights << 1.0, -1.5;
    CHECK_THROWS_AS(pi.inverse(), std::domain_error);
}

TEST_CASE("PI fit recovers the weights of a simulated operator", "[hysteresis][fit]") {
    // Data from a PI operator whose thresholds sit on the fit's own grid, so
    // the true weights are reachable; NNLS must find them to rounding.
    const Eigen::VectorXd v = 2.0 * Eigen::VectorXd::LinSpaced(2000, 0.0, 40.0).array().sin() *
                              (1.0 + 0.5 * Eigen::VectorXd::LinSpaced(2000, 0.0, 3.0).array().cos());
    const double half = 0.5 * (v.maxCoeff() - v.minCoeff());
    prandtl_ishlinskii<double, 8> truth;
    for (int i = 0; i < 8; ++i) truth.thresholds(i) = half * i / 8;
    truth.weights << 1.0, 0.5, 0.0, 0.3, 0.2, 0.0, 0.1, 0.05;
    truth.input_offset = v(0);
    truth.output_offset = 0.7;
    const Eigen::VectorXd y = truth.response(v);
    const auto fit = fit_prandtl_ishlinskii<8>(v, y);
    CHECK((fit.weights - truth.weights).cwiseAbs().maxCoeff() <= 1e-9);
    CHECK(fit.output_offset == Approx(0.7).margin(1e-9));
    CHECK((fit.response(v) - y).cwiseAbs().maxCoeff() <= 1e-9);
}

TEST_CASE("the issue's contract: fit, response, inverse", "[hysteresis][contract]") {
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(1500, 0.0, 3.0);
    const Eigen::VectorXd v_train = 1.8 + 1.8 * (2.0 * M_PI * t.array()).sin();
    // A saturating loop as data: tanh of a play makes a non-PI target.
    Eigen::VectorXd y_train(v_train.size());
    double z = 0.0;
    for (Eigen::Index k = 0; k < v_train.size(); ++k) {
        z = play(v_train(k) - v_train(0), 0.4, z);
        y_train(k) = 3.0 * z + std::tanh(v_train(k));
    }
    const auto pi = fit_prandtl_ishlinskii<10>(v_train, y_train);
    const Eigen::VectorXd v = v_train.reverse();
    const Eigen::VectorXd yh = pi.response(v);
    const auto inv = pi.inverse();
    CHECK((inv.response(pi.response(v)) - v).cwiseAbs().maxCoeff() <= 1e-12 * v.cwiseAbs().maxCoeff());
    CHECK(yh.allFinite());
    const Eigen::VectorXd fit_train = pi.response(v_train);
    const double nrmse = (fit_train - y_train).norm() / (y_train.array() - y_train.mean()).matrix().norm();
    CHECK(nrmse < 0.05);
    CHECK((pi.weights.array() >= 0.0).all());
}

TEST_CASE("nnls matches the unconstrained solution when it is feasible and clips otherwise", "[hysteresis][nnls]") {
    Eigen::MatrixXd a(4, 2);
    a << 1, 0, 0, 1, 1, 1, 2, 1;
    Eigen::VectorXd b(4);
    b << 1, 2, 3, 4;  // exactly a * (1, 2)
    const Eigen::VectorXd x = nnls(a, b);
    CHECK((x - Eigen::Vector2d(1, 2)).norm() <= 1e-12);
    // b = a * (-1, 2): the constrained optimum sets x0 = 0 and solves for x1
    // alone: x1 = (a1 . b) / (a1 . a1).
    const Eigen::VectorXd b2 = a * Eigen::Vector2d(-1, 2);
    const Eigen::VectorXd x2 = nnls(a, b2);
    CHECK(x2(0) == 0.0);
    CHECK(x2(1) == Approx(a.col(1).dot(b2) / a.col(1).squaredNorm()).epsilon(1e-12));
}
