// N4SID and MOESP on systems with a known answer: exact recovery without
// noise, recovery within a stated tolerance with noise, SISO and MIMO.

#include <catch2/catch.hpp>

#include "known_system.hpp"

#include <sloop/ident/moesp.hpp>
#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/order.hpp>

#include <cmath>

namespace ident_n4sid_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace ident_test;

TEST_CASE("the identification contract compiles and runs", "[ident][contract]") {
    const auto truth = siso4();
    const Eigen::VectorXd u = white(2000, 1, 1);
    const Eigen::VectorXd y = Eigen::VectorXd(simulate_output(truth, truth.initial_state(), u)) + white(2000, 1, 2, 0.01);
    const auto id = n4sid<4>(u, y, {.block_rows = 15});
    const double fit = goodness_of_fit(id, u, y);
    const auto sv = id.singular_values;
    const auto m = id.model;
    static_assert(std::is_same_v<std::remove_const_t<decltype(m)>, discrete_state_space<double, 4, 1, 1>>);
    CHECK(sv.size() == 15);
    CHECK(id.block_rows == 15);
    // output noise is ~0.4% of the output RMS, so the fit is close to 100
    CHECK(fit > 98.0);
}

TEST_CASE("noise-free SISO data are reproduced exactly", "[ident]") {
    const auto truth = siso4();
    const Eigen::VectorXd u = white(600, 1, 3);
    vector<double, 4> x0;
    x0 << 1.0, -2.0, 0.5, 3.0;
    const Eigen::VectorXd y = simulate_output(truth, x0, u);
    for (auto method : {0, 1, 2}) {  // n4sid (CVA, which falls back to MOESP's weight here), moesp, unweighted
        const auto id = method == 0 ? n4sid<4>(u, y)
                        : method == 1 ? moesp<4>(u, y)
                                      : n4sid<4>(u, y, {.weighting = subspace_weighting::none});
        CAPTURE(method);
        CHECK(id.block_rows == 8);  // min(2n, n + 10) for n = 4
        // exact data: round-off level agreement (errors ~1e-12 observed)
        CHECK(max_pole_error<4>(id.model.A, truth.A) < 1e-8);
        CHECK(markov_error(id.model, truth, 20) < 1e-8);
        CHECK(goodness_of_fit(id, u, y) > 100.0 - 1e-6);
        CHECK(suggest_order(id.singular_values) == 4);
    }
}

TEST_CASE("noisy SISO data: poles, DC gain and Markov parameters within tolerance", "[ident]") {
    const auto truth = siso4();
    const Eigen::Index n = 4000;
    const Eigen::VectorXd u = white(n, 1, 11);
    const Eigen::VectorXd y0 = simulate_output(truth, truth.initial_state(), u);
    const double sigma = 0.05 * std::sqrt(y0.squaredNorm() / static_cast<double>(n));  // SNR 26 dB
    const Eigen::VectorXd y = y0 + white(n, 1, 12, sigma);
    const double dc = dc_gain(truth)(0, 0);
    for (auto w : {subspace_weighting::none, subspace_weighting::moesp, subspace_weighting::cva}) {
        const auto id = w == subspace_weighting::moesp ? moesp<4>(u, y, {.block_rows = 10})
                                                      : n4sid<4>(u, y, {.block_rows = 10, .weighting = w});
        CAPTURE(static_cast<int>(w), max_pole_error<4>(id.model.A, truth.A), dc_gain(id.model)(0, 0), dc,
                markov_error(id.model, truth, 20), goodness_of_fit(id, u, y));
        // White output noise at 5% RMS over 4000 samples: parameter errors scale
        // like 0.05/sqrt(4000) ~ 1e-3 times a conditioning factor. Observed with
        // this seed: MOESP poles 4e-3, Markov 2e-3, DC 2e-4; CVA alike; the
        // unweighted N4SID projection keeps the part of the past correlated
        // with the future input and is noisier (poles 1.8e-2, Markov 1.7e-2).
        // Tolerances are about 3x the observed errors. The DC gain of this
        // system is small (0.017 against Markov parameters near 1), so it is
        // compared with the largest Markov parameter.
        const bool plain = w == subspace_weighting::none;
        CHECK(max_pole_error<4>(id.model.A, truth.A) < (plain ? 0.05 : 0.015));
        CHECK(std::abs(dc_gain(id.model)(0, 0) - dc) < (plain ? 0.1 : 0.002));
        CHECK(markov_error(id.model, truth, 20) < (plain ? 0.05 : 0.01));
        // the ideal fit is 100 (1 - 0.05) = 95: noise alone costs 5 points
        CHECK(goodness_of_fit(id, u, y) > 94.0);
        CHECK(goodness_of_fit(id, u, y0) > (plain ? 97.0 : 99.0));
        if (!plain) CHECK(suggest_order(id.singular_values, 8) == 4);
    }
}

TEST_CASE("noisy MIMO data (2 inputs, 2 outputs, feedthrough) are recovered", "[ident][mimo]") {
    const auto truth = mimo3();
    const Eigen::Index n = 3000;
    const Eigen::MatrixXd u = white(n, 2, 21);
    vector<double, 3> x0(0.5, -1.0, 2.0);
    const Eigen::MatrixXd y0 = simulate_output(truth, x0, u);
    const Eigen::MatrixXd y = y0 + white(n, 2, 22, 0.02);
    for (auto method : {0, 1}) {
        const subspace_options o{.block_rows = 8, .feedthrough = true};
        const auto id = method == 0 ? n4sid<3, 2, 2>(u, y, o) : moesp<3, 2, 2>(u, y, o);
        const auto fit = goodness_of_fit(id, u, y);
        static_assert(std::is_same_v<decltype(fit), const vector<double, 2>>);
        CAPTURE(method, max_pole_error<3>(id.model.A, truth.A), markov_error(id.model, truth, 15), fit.transpose());
        // noise is ~1.5% of the output RMS: errors seen ~1e-3, tolerance tenfold
        CHECK(max_pole_error<3>(id.model.A, truth.A) < 0.01);
        CHECK(markov_error(id.model, truth, 15) < 0.01);
        CHECK((dc_gain(id.model) - dc_gain(truth)).cwiseAbs().maxCoeff() < 0.02 * dc_gain(truth).cwiseAbs().maxCoeff());
        CHECK(fit.minCoeff() > 97.0);
        CHECK(suggest_order(id.singular_values, 6) == 3);
        // the initial state is recovered in the model's own coordinates: compare its free response
        CHECK((simulate_output(id.model, id.x0, Eigen::MatrixXd::Zero(30, 2)) -
               simulate_output(truth, x0, Eigen::MatrixXd::Zero(30, 2))).cwiseAbs().maxCoeff() < 0.05);
    }
}

TEST_CASE("an unstable system is identified and flagged, not thrown", "[ident][unstable]") {
    // siso4 with the pole 0.7 moved to 1.05: noise-free data over 400
    // samples grow like 1.05^400 = 3e8. The subspace step recovers A exactly;
    // the result says it is unstable, and B, D, x0 are fitted on the prefix
    // over which 1.05^k <= 1e6 (283 samples), which for exact data still
    // gives the exact B and x0.
    auto truth = siso4();
    truth.A(2, 2) = 1.05;
    const Eigen::VectorXd u = white(400, 1, 51);
    vector<double, 4> x0;
    x0 << 1.0, -2.0, 0.5, 3.0;
    const Eigen::VectorXd y = simulate_output(truth, x0, u);
    for (int method : {0, 1}) {
        const auto id = method == 0 ? moesp<4>(u, y) : n4sid<4>(u, y);
        CAPTURE(method, id.spectral_radius, id.fitted_samples);
        CHECK_FALSE(id.stable);
        CHECK(id.spectral_radius == Approx(1.05).epsilon(1e-9));
        CHECK(max_pole_error<4>(id.model.A, truth.A) < 1e-8);
        CHECK(id.fitted_samples == static_cast<Eigen::Index>(std::log(1e6) / std::log(1.05)));
        // exact data: round-off level Markov parameters
        CHECK(markov_error(id.model, truth, 20) < 1e-8);
        // the free response from the estimated x0 matches the truth's
        CHECK((simulate_output(id.model, id.x0, Eigen::VectorXd::Zero(30)) -
               simulate_output(truth, x0, Eigen::VectorXd::Zero(30))).cwiseAbs().maxCoeff() < 1e-6);
    }
    // the stable siso4 reports itself stable, fitted on the whole record
    const auto stable = moesp<4>(u, Eigen::VectorXd(simulate_output(siso4(), x0, u)));
    CHECK(stable.stable);
    CHECK(stable.spectral_radius == Approx(std::sqrt(0.9 * 0.9 + 0.3 * 0.3)).epsilon(1e-9));
    CHECK(stable.fitted_samples == 400);
}

TEST_CASE("the order helper on the singular values alone finds the true order", "[ident][order]") {
    const auto truth = siso4();
    const Eigen::VectorXd u = white(3000, 1, 31);
    const Eigen::VectorXd y = Eigen::VectorXd(simulate_output(truth, truth.initial_state(), u)) + white(3000, 1, 32, 0.02);
    const Eigen::VectorXd sv = subspace_singular_values(u, y);
    CHECK(sv.size() == 15);
    CHECK(suggest_order(sv, 10) == 4);
    const Eigen::VectorXd exact = (Eigen::VectorXd(5) << 3, 2, 1, 0, 0).finished();
    CHECK(suggest_order(exact) == 3);
    CHECK_THROWS_AS(suggest_order(Eigen::VectorXd::Zero(4)), std::domain_error);
}

TEST_CASE("bad data are rejected with a clear message", "[ident][errors]") {
    Eigen::VectorXd u = white(500, 1, 41), y = white(500, 1, 42);
    CHECK_THROWS_WITH(n4sid<4>(u, Eigen::VectorXd(y.head(400))), Catch::Contains("samples"));
    Eigen::VectorXd bad = y;
    bad(17) = std::nan("");
    CHECK_THROWS_WITH(n4sid<4>(u, bad), Catch::Contains("not finite"));
    CHECK_THROWS_WITH(n4sid<4>(Eigen::VectorXd(u.head(20)), Eigen::VectorXd(y.head(20))), Catch::Contains("block rows"));
    CHECK_THROWS_WITH(n4sid<4>(u, y, {.block_rows = 4}), Catch::Contains("smaller than the number of block rows"));
    CHECK_THROWS_WITH(n4sid<4>(Eigen::VectorXd::Zero(500), y), Catch::Contains("identically zero"));
    CHECK_THROWS_AS((n4sid<2, 2, 1>(Eigen::MatrixXd(u), Eigen::MatrixXd(y))), std::invalid_argument);
    CHECK_THROWS_AS(make_identification_data(u, y, -1.0), std::invalid_argument);
}
}  // namespace ident_n4sid_test
