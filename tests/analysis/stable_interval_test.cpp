// stable_interval against an eigenvalue sweep of the closed-loop matrix on
// the paper's loop, and its answers to bad and hopeless input.
// stable_interval_property_test.cpp holds the randomized sweeps.
#include <catch2/catch.hpp>

#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include "paper_fixture.hpp"

#include <limits>
#include <string>

namespace analysis_stable_interval_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using sloop_test::make_pid;

namespace {

bool in_set(const stable_gain_set& s, double g) {
    for (const auto& iv : s.intervals)
        if (g > iv.lower && g < iv.upper) return true;
    return false;
}

}  // namespace

TEST_CASE("stable intervals of kp, ki, kd match an eigenvalue sweep", "[interval]") {
    step<double> s;
    for (const auto& c : {sloop_test::table2_pid(), make_pid(2, 8, 5, 0.0), sloop_test::table2_pid(1e-5),
                          make_pid(2, 8, 5, 1e-5)}) {
        const auto loop = closed_loop(s, c, gain<double>{sloop_test::converter}, sloop_test::paper_plant());
        for (auto g : {&pid<double>::kp, &pid<double>::ki, &pid<double>::kd}) {
            const auto set = stable_interval(loop, g);
            CHECK(set.contains_current);
            // sweep +-3 decades around the present gain, both signs, plus the endpoints' neighbourhoods
            std::vector<double> probes;
            const double g0 = loop.controller.*g;
            for (int k = -60; k <= 60; ++k) {
                probes.push_back(g0 * std::pow(10.0, k / 20.0));
                probes.push_back(-g0 * std::pow(10.0, k / 20.0));
            }
            for (const auto& iv : set.intervals)
                for (double e : {iv.lower, iv.upper})
                    if (std::isfinite(e)) {
                        probes.push_back(e * (1 + 1e-6) + 1e-9);
                        probes.push_back(e * (1 - 1e-6) - 1e-9);
                    }
            for (double v : probes) {
                auto l = loop;
                l.controller.*g = v;
                bool eig_stable = false;
                try {
                    eig_stable = closed_loop_poles(l).abscissa() < 0.0;
                } catch (const std::domain_error&) {
                    continue;  // not well-posed (1 + T kd C B == 0)
                }
                if (v == 0.0) continue;  // the structure changes at 0
                INFO("gain value " << v);
                CHECK(in_set(set, v) == eig_stable);
            }
        }
    }
}

TEST_CASE("stable_interval checks its gain and says when no gain is stable (issue 17)", "[interval][errors]") {
    step<double> s;
    const auto loop = closed_loop(s, make_pid(2, 8, 5, 1e-5), gain<double>{sloop_test::converter}, sloop_test::paper_plant());
    for (auto g : {&pid<double>::kp, &pid<double>::ki, &pid<double>::kd}) {
        for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
            auto l = loop;  // assigned after the loop was built: nothing checked it yet
            l.controller.*g = bad;
            // the varied gain's present value was replaced, never checked, and the
            // answer was "unstable" (NaN compares false with every bound)
            CHECK_THROWS_WITH(stable_interval(l, g), Catch::Matchers::Contains(std::string("stable_interval: ") +
                                                                               detail::pid_gain_name(g) + " = "));
            // a bad gain that is held is an error too
            auto other = loop;
            other.controller.*(g == &pid<double>::kp ? &pid<double>::ki : &pid<double>::kp) = bad;
            CHECK_THROWS_AS(stable_interval(other, g), std::invalid_argument);
        }
    }
    // G = 1 / (s^2 - 3 s + 2): with P or PI control the s^2 (s^3) coefficient
    // stays -3, so no gain stabilizes it (the intervals were NaN).
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -2, 3;
    p.B << 0, 1;
    p.C << 1, 0;
    const auto never = closed_loop(s, make_pid(1, 1, 0), gain<double>{1.0}, p);
    for (auto g : {&pid<double>::kp, &pid<double>::ki}) {
        const auto set = stable_interval(never, g);
        CHECK(set.empty());
        CHECK(set.intervals.empty());
        CHECK_FALSE(set.contains_current);
        CHECK(set.lower == std::numeric_limits<double>::infinity());
        CHECK(set.upper == -std::numeric_limits<double>::infinity());
        for (double v : {-1e6, -10.0, -1.0, 0.5, 3.0, 100.0, 1e6}) {
            auto l = never;
            l.controller.*g = v;
            CHECK(closed_loop_poles(l).abscissa() > 0.0);  // the eigenvalues agree
        }
    }
    // an unstable present gain in a loop that has stable gains: an empty
    // interval, not NaN, and the stable set still reported
    auto off = loop;
    off.controller.kp = -10.0;
    const auto set = stable_interval(off, &pid<double>::kp);
    CHECK_FALSE(set.contains_current);
    CHECK_FALSE(set.empty());
    CHECK(set.lower > set.upper);
    CHECK_FALSE(std::isnan(set.lower));
    // kd varied with an ideal derivative on a plant with feedthrough: the
    // command would contain its own derivative, no loop exists
    state_space<double, 2, 1, 1> fed = sloop_test::paper_plant();
    fed.D << 1e-8;
    const auto improper = closed_loop(s, make_pid(2, 8, 0, 0), gain<double>{sloop_test::converter}, fed);
    CHECK_THROWS_AS(stable_interval(improper, &pid<double>::kd), std::domain_error);
    CHECK_NOTHROW(stable_interval(improper, &pid<double>::kp));
    auto filtered = improper;
    filtered.controller.filter_time = 1e-5;
    CHECK_NOTHROW(stable_interval(filtered, &pid<double>::kd));
}
}  // namespace analysis_stable_interval_test
