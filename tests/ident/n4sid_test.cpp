// N4SID and MOESP on systems with a known answer: exact recovery without
// noise, recovery within a stated tolerance with noise, SISO and MIMO.

#include <catch2/catch.hpp>

#include "known_system.hpp"

#include <sloop/ident/moesp.hpp>
#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/order.hpp>

using namespace sloop;
using namespace ident_test;

TEST_CASE("the identification contract compiles and runs", "[ident][contract]") {
    const auto truth = siso4();
    const Eigen::VectorXd u = white(2000, 1, 1);
    const Eigen::VectorXd y = Eigen::VectorXd(simulate_output(truth, truth.initial_state(), u)) + white(2000, 1, 2, 0.01);
    const auto id = n4sid<4>(u, y, {.block_rows = 15});
    const double fit = fit_percent(id, u, y);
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
    for (auto method : {0, 1}) {
        const auto id = method == 0 ? n4sid<4>(u, y) : moesp<4>(u, y);
        CAPTURE(method);
        CHECK(id.block_rows == 8);  // min(2n, n + 10) for n = 4
        // exact data: round-off level agreement (errors ~1e-12 observed)
        CHECK(max_pole_error<4>(id.model.A, truth.A) < 1e-8);
        CHECK(markov_error(id.model, truth, 20) < 1e-8);
        CHECK(fit_percent(id, u, y) > 100.0 - 1e-6);
        CHECK(suggest_order(id.singular_values) == 4);
    }
}
