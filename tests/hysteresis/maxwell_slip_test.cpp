// Maxwell slip against a hand-computed elasto-slide sequence, against its
// Prandtl-Ishlinskii form, and its fit against known stiffnesses.

#include <sloop/hysteresis/fit_operators.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <type_traits>

namespace hysteresis_maxwell_slip_test {  // the names of this file stay its own in a unity build

using namespace sloop;

TEST_CASE("one elasto-slide element follows the hand-computed force sequence", "[hysteresis][maxwell]") {
    maxwell_slip<double, 1> m;
    m.stiffness << 2.0;
    m.breakaway << 1.0;  // slips beyond a deflection of 0.5
    // x: 0.25 stretches (F = 0.5), 1 slips (F = 1), 0.75 unloads (F = 0.5),
    // -1 slips the other way (F = -1), -0.5 unloads (F = 0).
    const double x[] = {0.25, 1.0, 0.75, -1.0, -0.5};
    const double f[] = {0.5, 1.0, 0.5, -1.0, 0.0};
    auto s = m.initial_state();
    for (int k = 0; k < 5; ++k) CHECK(m.update(s, x[k]) == Approx(f[k]).margin(1e-15));
}

TEST_CASE("Maxwell slip equals its Prandtl-Ishlinskii form and inverts through it", "[hysteresis][maxwell]") {
    maxwell_slip<double, 5> m;
    m.stiffness << 1.0, 0.5, 2.0, 0.3, 0.8;
    m.breakaway << 0.1, 0.2, 0.9, 0.5, 1.6;
    m.linear_stiffness = 0.7;
    m.input_offset = 0.2;
    m.output_offset = -0.4;
    std::mt19937 gen(5);
    std::normal_distribution<double> d(0.0, 0.3);
    Eigen::VectorXd v(2000);
    double acc = 0.0;
    for (Eigen::Index k = 0; k < v.size(); ++k) v(k) = acc += d(gen);
    const auto pi = m.to_prandtl_ishlinskii();
    // The two forms sum the same terms in a different order: rounding only.
    const double scale = v.cwiseAbs().maxCoeff() * (m.stiffness.sum() + m.linear_stiffness);
    CHECK((m.response(v) - pi.response(v)).cwiseAbs().maxCoeff() <= 1e-13 * scale);
    // With a linear spring every partial weight sum is positive, so the inverse exists.
    CHECK((pi.inverse().response(m.response(v)) - v).cwiseAbs().maxCoeff() <= 1e-12 * v.cwiseAbs().maxCoeff());
}

TEST_CASE("Maxwell-slip fit recovers stiffnesses placed on its grid", "[hysteresis][maxwell][fit]") {
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(3000, 0.0, 6.0);
    const Eigen::VectorXd v = (2.0 * M_PI * t.array()).sin() * (1.0 - 0.12 * t.array());
    const double half = 0.5 * (v.maxCoeff() - v.minCoeff());
    maxwell_slip<double, 6> truth;
    truth.stiffness << 1.0, 1e-12, 0.5, 2.0, 1e-12, 0.25;
    for (int i = 0; i < 6; ++i) truth.breakaway(i) = truth.stiffness(i) * half * (i + 1) / 6;
    truth.linear_stiffness = 0.3;
    truth.input_offset = v(0);
    truth.output_offset = 1.5;
    const Eigen::VectorXd y = truth.response(v);
    const auto fit = fit_maxwell_slip<6>(v, y);
    CHECK((fit.stiffness - truth.stiffness).cwiseAbs().maxCoeff() <= 1e-9);
    CHECK(fit.linear_stiffness == Approx(0.3).margin(1e-9));
    CHECK(fit.output_offset == Approx(1.5).margin(1e-9));
}

TEST_CASE("fits reject records they cannot use", "[hysteresis][fit]") {
    const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(50, 0.0, 1.0);
    CHECK_THROWS_AS(fit_prandtl_ishlinskii<4>(v, Eigen::VectorXd::Zero(49)), std::invalid_argument);
    CHECK_THROWS_AS(fit_prandtl_ishlinskii<4>(Eigen::VectorXd::Ones(50), v), std::invalid_argument);
    Eigen::VectorXd bad = v;
    bad(7) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(fit_maxwell_slip<4>(bad, v), std::invalid_argument);
    CHECK_THROWS_AS(fit_prandtl_ishlinskii<60>(v, v), std::invalid_argument);
}

TEST_CASE("Maxwell slip validates its parameters and its input record", "[hysteresis][maxwell][errors]") {
    maxwell_slip<double, 2> m;
    m.stiffness << 1.0, 2.0;
    m.breakaway << 0.5, 0.0;  // a zero breakaway force is a plain (always slipping) element
    CHECK_NOTHROW(m.validate());
    auto bad = m;
    bad.stiffness(1) = 0.0;  // update() divides by it
    CHECK_THROWS_WITH(bad.validate(), "maxwell_slip: stiffness(1) = 0, expected a finite stiffness > 0");
    bad = m;
    bad.breakaway(0) = -1.0;
    CHECK_THROWS_WITH(bad.validate(), Catch::Contains("breakaway(0) = -1"));
    bad = m;
    bad.linear_stiffness = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(bad.response(Eigen::VectorXd::Zero(4)), std::invalid_argument);
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0);
    v(2) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(m.response(v), Catch::Contains("maxwell_slip::response: v(2) = inf"));
}

// The options' name before issue 16, kept for one release (README,
// changelog); its deprecation warning is silenced here only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
static_assert(std::is_same_v<operator_fit_options, fit_prandtl_ishlinskii_options>);
#pragma GCC diagnostic pop
static_assert(std::is_same_v<fit_maxwell_slip_options, fit_prandtl_ishlinskii_options>);

TEST_CASE("Maxwell-slip fit rejects a bad threshold_span and an output with no hysteresis", "[hysteresis][maxwell][fit][errors]") {
    const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(300, 0.0, 12.0).array().sin();
    CHECK_THROWS_WITH(fit_maxwell_slip<3>(v, v, {.threshold_span = std::numeric_limits<double>::quiet_NaN()}),
                      "fit_maxwell_slip: threshold_span = nan, expected a finite value > 0 (the largest threshold as a "
                      "fraction of half the input range)");
    CHECK_THROWS_AS(fit_maxwell_slip<3>(v, v, {.threshold_span = 1e308}), std::invalid_argument);  // 1e308 * 3 overflows
    CHECK_THROWS_AS(fit_maxwell_slip<3>(v, v, {.threshold_span = -0.5}), std::invalid_argument);
    CHECK_THROWS_AS(fit_maxwell_slip<3>(v, Eigen::VectorXd::Constant(300, -4.0)), std::domain_error);
    // y = v is a linear spring alone: fitted exactly, with finite thresholds.
    const auto fit = fit_maxwell_slip<3>(v, v);
    CHECK(fit.linear_stiffness == Approx(1.0).epsilon(1e-9));
    CHECK(fit.to_prandtl_ishlinskii().thresholds.allFinite());
}
}  // namespace hysteresis_maxwell_slip_test
