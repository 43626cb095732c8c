// Play and Prandtl-Ishlinskii operators against hand-computed sequences, the
// inverse construction against composition, and the fit against known weights.

#include <sloop/hysteresis/fit_operators.hpp>

#include <Eigen/SVD>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace hysteresis_prandtl_ishlinskii_test {  // the names of this file stay its own in a unity build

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

TEST_CASE("nnls solves entries near 1e200 and 1e-300 like entries near 1", "[hysteresis][nnls][errors]") {
    // The case: the unscaled tolerance 10 eps ||A|| ||b|| n overflowed
    // to inf and nnls returned 0. Answer by construction: b = A (1, 2).
    Eigen::MatrixXd a(3, 2);
    a << 1e200, 0, 0, 1e200, 1e200, 1e200;
    const Eigen::VectorXd b = a * Eigen::Vector2d(1, 2);
    const Eigen::VectorXd x = nnls(a, b);
    CHECK(x(0) == Approx(1.0).epsilon(1e-14));
    CHECK(x(1) == Approx(2.0).epsilon(1e-14));
    // Tiny entries: the tolerance used to underflow to 0.
    Eigen::MatrixXd tiny(3, 2);
    tiny << 1e-300, 0, 0, 1e-300, 1e-300, 1e-300;
    const Eigen::VectorXd xt = nnls(tiny, Eigen::Vector3d(1e-300, 2e-300, 3e-300));
    CHECK(xt(0) == Approx(1.0).epsilon(1e-14));
    CHECK(xt(1) == Approx(2.0).epsilon(1e-14));
    // A subnormal column (its scale 2^1029 does not fit a double; ldexp applies it exactly).
    Eigen::MatrixXd sub(2, 1);
    sub << 2e-310, 4e-310;
    const Eigen::VectorXd xs = nnls(sub, Eigen::Vector2d(1e-10, 2e-10));
    CHECK(xs(0) == Approx(0.5e300).epsilon(1e-9));  // subnormals carry about 10 significant digits here
    // b = 0 and a solution beyond the range of a double.
    CHECK(nnls(a, Eigen::Vector3d::Zero()).isZero(0.0));
    Eigen::MatrixXd small(1, 1);
    small << 1e-300;
    CHECK_THROWS_AS(nnls(small, Eigen::VectorXd::Constant(1, 1e300)), std::domain_error);
    // Non-finite entries and mismatched sizes are bad arguments.
    Eigen::MatrixXd with_nan = a;
    with_nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(nnls(with_nan, b), std::invalid_argument);
    CHECK_THROWS_AS(nnls(a, Eigen::Vector2d(1.0, 2.0)), std::invalid_argument);
}

TEST_CASE("nnls property: column and right-hand-side scales from 1e-250 to 1e250 leave the answer", "[hysteresis][nnls]") {
    // Seeded random problems b = A x_true, x_true >= 0 with about a third of
    // its entries zero: x_true is then the NNLS optimum (zero residual), the
    // independent answer. Each column is scaled by 10^s_j and b by 10^t, which
    // scales the answer to x_j = x_true_j 10^(t - s_j). Tolerance: the solver
    // works on the column-equilibrated problem, whose QR is backward stable,
    // so the relative error is at most a small multiple of n cond eps; we
    // allow 1e3 n cond eps (cond of the equilibrated matrix, from its SVD).
    std::mt19937 gen(1717);
    std::uniform_int_distribution<int> dim(1, 6);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> exponent(-250, 250);
    int checked = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const int n = dim(gen);
        const int m = n + 2 + dim(gen);
        Eigen::MatrixXd a(m, n);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < n; ++j) a(i, j) = normal(gen);
        Eigen::VectorXd xt(n);
        for (int j = 0; j < n; ++j) xt(j) = unit(gen) < 0.33 ? 0.0 : 0.1 + 10.0 * unit(gen);
        const Eigen::VectorXd b = a * xt;
        const int t = exponent(gen);
        Eigen::VectorXi s(n);
        for (int j = 0; j < n; ++j) {
            do s(j) = exponent(gen);
            while (std::abs(t - s(j)) > 290);  // the scaled answer must stay a normal double
        }
        Eigen::MatrixXd as(m, n);
        Eigen::VectorXd expected(n);
        for (int j = 0; j < n; ++j) {
            as.col(j) = a.col(j) * std::pow(10.0, s(j));
            expected(j) = xt(j) * std::pow(10.0, t - s(j));
        }
        const Eigen::VectorXd bs = b * std::pow(10.0, t);
        Eigen::MatrixXd eq = a;
        for (int j = 0; j < n; ++j) eq.col(j) /= a.col(j).norm();
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(eq);
        const double cond = svd.singularValues()(0) / svd.singularValues()(n - 1);
        if (!(cond < 1e6)) continue;  // a nearly dependent random draw says nothing about scaling
        const double tol = 1e3 * n * cond * std::numeric_limits<double>::epsilon();
        const Eigen::VectorXd x = nnls(as, bs);
        INFO("trial " << trial << " n " << n << " m " << m << " t " << t << " cond " << cond);
        REQUIRE(x.size() == n);
        for (int j = 0; j < n; ++j) {
            INFO("j " << j << " s " << s(j) << " x " << x(j) << " expected " << expected(j));
            CHECK(x(j) >= 0.0);
            const double unit_j = 10.0 * std::pow(10.0, t - s(j));  // the size of a nonzero entry there
            CHECK(std::abs(x(j) - expected(j)) <= tol * unit_j);
        }
        ++checked;
    }
    CHECK(checked > 250);
}

TEST_CASE("the PI response rejects a non-finite input sample", "[hysteresis][pi][errors]") {
    // A play ignores NaN (every comparison is false), so without this check
    // the sample vanished from the output silently.
    prandtl_ishlinskii<double, 2> pi;
    pi.thresholds << 0.0, 0.5;
    pi.weights << 1.0, 0.5;
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(10, 0.0, 2.0);
    CHECK(pi.response(v).allFinite());
    v(5) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(pi.response(v), std::invalid_argument);
    CHECK_THROWS_WITH(pi.response(v), Catch::Contains("prandtl_ishlinskii::response") && Catch::Contains("v(5) = nan"));
    v(5) = -std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(pi.response(v), Catch::Contains("v(5) = -inf"));
}

TEST_CASE("the PI operator validates its parameters", "[hysteresis][pi][errors]") {
    prandtl_ishlinskii<double, 2> pi;
    pi.thresholds << 0.0, 0.5;
    pi.weights << 1.0, -0.5;  // negative weights are allowed
    CHECK_NOTHROW(pi.validate());
    auto bad = pi;
    bad.thresholds(1) = -0.25;
    CHECK_THROWS_WITH(bad.validate(), "prandtl_ishlinskii: thresholds(1) = -0.25, expected a finite threshold >= 0");
    CHECK_THROWS_AS(bad.response(Eigen::VectorXd::Zero(3)), std::invalid_argument);
    bad = pi;
    bad.weights(0) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(bad.validate(), Catch::Contains("weights(0) = inf"));
    bad = pi;
    bad.input_offset = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(bad.validate(), Catch::Contains("input_offset = nan"));
}

TEST_CASE("PI fit rejects a bad threshold_span and an output with no hysteresis", "[hysteresis][fit][errors]") {
    const Eigen::VectorXd v = 2.0 * Eigen::VectorXd::LinSpaced(400, 0.0, 20.0).array().sin();
    const Eigen::VectorXd y = v + 0.3 * v.array().cos().matrix();
    for (double span : {std::numeric_limits<double>::quiet_NaN(), 0.0, -1.0, std::numeric_limits<double>::infinity(),
                        1e308}) {
        INFO("span " << span);
        CHECK_THROWS_AS(fit_prandtl_ishlinskii<4>(v, y, {.threshold_span = span}), std::invalid_argument);
        CHECK_THROWS_WITH(fit_prandtl_ishlinskii<4>(v, y, {.threshold_span = span}), Catch::Contains("threshold_span"));
    }
    // A span past the half-range is legal (its plays never move) and stays finite.
    const auto wide = fit_prandtl_ishlinskii<4>(v, y, {.threshold_span = 3.0});
    CHECK(wide.thresholds.allFinite());
    CHECK(wide.thresholds(3) == Approx(0.5 * (v.maxCoeff() - v.minCoeff()) * 3.0 * 3 / 4));
    // Constant output, and one that falls as the input rises: every weight is
    // zero, and the old fit's inverse (weights 1e-306) put out NaN.
    CHECK_THROWS_AS(fit_prandtl_ishlinskii<4>(v, Eigen::VectorXd::Constant(400, 2.0)), std::domain_error);
    CHECK_THROWS_WITH(fit_prandtl_ishlinskii<4>(v, Eigen::VectorXd(-v)), Catch::Contains("no hysteresis to fit"));
}
}  // namespace hysteresis_prandtl_ishlinskii_test
