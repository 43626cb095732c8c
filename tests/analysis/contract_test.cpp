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

#include "paper_loop.hpp"

namespace analysis_contract_test {  // the names of this file stay its own in a unity build

using namespace sloop;

TEST_CASE("the issue's contract compiles and gives consistent answers", "[contract]") {
    const auto piezo = sloop_test::paper_plant();
    pid<double> c; c.kp = 10.3147; c.ki = 6.0e3; c.kd = 2.4951; c.tf = 0.0;
    step<double> s; s.amplitude = 1.5e-6;
    const auto loop = closed_loop(s, c, gain<double>{6.173e6}, piezo);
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
    CHECK(j_20ms > 0.0);
    CHECK(j_20ms <= j_inf);
    WARN("contract: J(inf) = " << j_inf << ", J(20 ms) = " << j_20ms);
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
