// tune under the robustness constraints of tune/robust.hpp, on the paper's
// scenario B (sampled at 100 kHz, 0..180 V drive): unconstrained, the tuned
// loop's Ms is far above 2; with max_sensitivity, min_phase_margin and
// min_delay_margin the result is stable and meets its limit, checked afresh
// by the frequency layer, and pays for it in ISE. The constraints' own
// verdicts are checked against a direct evaluation on loops of known margins.

#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/frequency/margins.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/loop/small_signal.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/tune/robust.hpp>
#include <sloop/tune/tune.hpp>

#include "paper_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace tune_robust_test {  // the names of this file stay its own in a unity build

using namespace sloop;

constexpr double dt = sloop_test::scenario_b_horizon.dt;  // 100 kHz

// Scenario B without the derivative term.
auto scenario_b() { return sloop_test::scenario_b_loop(sloop_test::scenario_b_pid(2.0, 8.0, 0.0)); }

const horizon<double> h = sloop_test::scenario_b_horizon;
const vector<double, 3> lo = sloop_test::scenario_b_lower, hi = sloop_test::scenario_b_upper;

TEST_CASE("robust tuning: max_sensitivity bounds Ms of the tuned sampled loop", "[tune][robust]") {
    const auto loop = scenario_b();
    const auto free = tune(loop, h, nelder_mead{}, lo, hi);
    const double ms_free = sensitivity_peaks(loop.with_controller(free.controller), dt).ms;
    CHECK(ms_free > 2.0);  // the ISE alone picks fragile gains (the report's 4.8)
    double previous_cost = free.cost;
    for (const double limit : {2.0, 1.4}) {
        const auto t = tune(loop, h, nelder_mead{}, lo, hi, {}, max_sensitivity{.ms = limit, .dt = dt});
        const auto tuned = loop.with_controller(t.controller);
        INFO("Ms limit " << limit << ": kp " << t.controller.kp << " ki " << t.controller.ki << " kd "
                         << t.controller.kd);
        // checked afresh: stable once sampled, and the peak within the limit
        CHECK(sampled_stable(small_signal_loop(tuned), dt));
        CHECK(sensitivity_peaks(tuned, dt).ms <= limit);
        CHECK(std::isfinite(t.cost));
        // a tighter limit cannot buy a lower cost than the looser search found
        CHECK(t.cost >= previous_cost * (1.0 - 1e-9));
        previous_cost = t.cost;
    }
}

TEST_CASE("robust tuning: min_phase_margin and min_delay_margin hold on the result", "[tune][robust]") {
    const auto loop = scenario_b();
    const auto tp = tune(loop, h, nelder_mead{}, lo, hi, {}, min_phase_margin{.degrees = 60.0, .dt = dt});
    const auto mp = margins(loop.with_controller(tp.controller), dt);
    for (const auto& c : mp.phase_margins) CHECK(c.margin >= 60.0);
    CHECK(sampled_stable(small_signal_loop(loop.with_controller(tp.controller)), dt));
    const auto td = tune(loop, h, nelder_mead{}, lo, hi, {}, min_delay_margin{.seconds = 2e-5, .dt = dt});
    CHECK(margins(loop.with_controller(td.controller), dt).delay_margin >= 2e-5);
    // composed with another constraint: both hold
    const both_constraints<max_sensitivity, min_phase_margin> both{{.ms = 1.6, .dt = dt}, {.degrees = 50.0, .dt = dt}};
    const auto tb = tune(loop, h, nelder_mead{}, lo, hi, {}, both);
    const auto lb = loop.with_controller(tb.controller);
    CHECK(sensitivity_peaks(lb, dt).ms <= 1.6);
    for (const auto& c : margins(lb, dt).phase_margins) CHECK(c.margin >= 50.0);
}

TEST_CASE("robust constraints: verdicts on loops of known margins, continuous", "[tune][robust]") {
    // k/(s+1)^3 under P control: unstable for k >= 8, GM = 8/k, and
    // Ms = 1 / min |1 + L| grows without bound as k -> 8
    state_space<double, 3, 1, 1> p;
    p.A << 0, 1, 0, 0, 0, 1, -1, -3, -3;
    p.B << 0, 0, 1;
    p.C << 1, 0, 0;
    const auto loop_k = [&](double k) { return closed_loop(step<double>{1.0}, pid<double>{.kp = k}, gain<double>{1.0}, p); };
    for (const double k : {0.5, 2.0, 4.0, 7.0, 9.0}) {
        const auto l = loop_k(k);
        const bool stable = k < 8.0;
        const double ms = sensitivity_peaks(l).ms;
        INFO("k = " << k << ", Ms = " << ms);
        CHECK(max_sensitivity{.ms = 1e6}(l) == stable);  // an unstable loop fails whatever its peak
        if (stable) {
            CHECK(max_sensitivity{.ms = ms * (1 + 1e-9)}(l));
            CHECK(!max_sensitivity{.ms = ms * (1 - 1e-6)}(l));
            const double pm = margins(l).has_phase_margin ? margins(l).phase_margin : 180.0;
            CHECK(min_phase_margin{.degrees = std::min(179.0, pm * (1 - 1e-6))}(l));
            if (margins(l).has_phase_margin) CHECK(!min_phase_margin{.degrees = pm * (1 + 1e-6)}(l));
        } else {
            CHECK(!min_phase_margin{.degrees = 1.0}(l));
            CHECK(!min_delay_margin{.seconds = 1e-9}(l));
        }
    }
}

TEST_CASE("robust constraints: bad limits are named", "[tune][robust]") {
    const auto l = scenario_b();
    CHECK_THROWS_WITH(max_sensitivity{.ms = std::nan("")}(l), Catch::Contains("max_sensitivity: ms = nan"));
    CHECK_THROWS_WITH(max_sensitivity{.ms = 0.5}(l), Catch::Contains("max_sensitivity: ms = 0.5"));
    CHECK_THROWS_WITH((max_sensitivity{.ms = 1.4, .dt = -1.0}(l)), Catch::Contains("max_sensitivity: dt = -1"));
    CHECK_THROWS_WITH(min_phase_margin{.degrees = 200.0}(l), Catch::Contains("min_phase_margin: degrees = 200"));
    CHECK_THROWS_WITH(min_delay_margin{.seconds = 0.0}(l), Catch::Contains("min_delay_margin: seconds = 0"));
    CHECK_THROWS_WITH((min_delay_margin{.seconds = 1e-6, .dt = std::numeric_limits<double>::infinity()}(l)),
                      Catch::Contains("min_delay_margin: dt = inf"));
}

}  // namespace tune_robust_test
