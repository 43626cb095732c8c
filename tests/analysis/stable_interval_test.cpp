// stable_interval against an eigenvalue sweep of the closed-loop matrix.
#include <catch2/catch.hpp>

#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include "paper_loop.hpp"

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
    for (const auto& c : {make_pid(10.3147, 6.0e3, 2.4951, 0.0), make_pid(2, 8, 5, 0.0), make_pid(10.3147, 6.0e3, 2.4951, 1e-5),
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
