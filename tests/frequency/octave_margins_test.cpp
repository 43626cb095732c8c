// margins() against GNU Octave's `margin` (control package 3.4) on the same
// loops: the paper's plant under PI and PID, continuous and sampled (ZOH
// plant, the digital PID as pid::step runs it), and 1/(s+1)^3 under P and a
// filtered PID. The reference values were printed by
//   octave --no-gui --quiet tests/frequency/reference_octave.m
// (the script is beside this file); they agree to 1e-8 relative, the
// agreement issue 11 asks for, except where Octave's margin misses a
// crossover (second test case). Octave writes a missing margin as Inf (gain)
// or 180 degrees at a NaN frequency (phase); sloop as +inf with its flag
// false.

#include <sloop/frequency/margins.hpp>

#include "paper_fixture.hpp"
#include "frequency_loops.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace frequency_octave_margins_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace frequency_test;

constexpr double inf = std::numeric_limits<double>::infinity();

struct octave_margin {
    double gm, pm, wpc, wgc;  // Octave's margin(L): inf for none (gm), NaN frequency for none
};

template <class L>
void check_against(const char* name, const L& loop, double dt, const octave_margin& ref) {
    const auto m = dt > 0.0 ? margins(loop, dt) : margins(loop);
    INFO(name << ": sloop GM " << m.gain_margin << " at " << m.phase_crossover << ", PM " << m.phase_margin << " at "
              << m.gain_crossover);
    if (std::isinf(ref.gm)) {
        CHECK(!m.has_gain_margin);
        CHECK(m.gain_margin == inf);
    } else {
        REQUIRE(m.has_gain_margin);
        CHECK(m.gain_margin == Approx(ref.gm).epsilon(1e-8));
        CHECK(m.phase_crossover == Approx(ref.wpc).epsilon(1e-8));
    }
    if (std::isnan(ref.wgc)) {
        CHECK(!m.has_phase_margin);
        CHECK(m.phase_margin == inf);
    } else {
        REQUIRE(m.has_phase_margin);
        CHECK(m.phase_margin == Approx(ref.pm).epsilon(1e-8));
        CHECK(m.gain_crossover == Approx(ref.wgc).epsilon(1e-8));
    }
}

auto paper(const pid<double>& c) {
    return closed_loop(step<double>{1e-6}, c, gain<double>{sloop_test::converter}, sloop_test::paper_plant());
}

TEST_CASE("margins agree with Octave's margin on the paper's loops", "[frequency][octave]") {
    const double nan = std::nan("");
    check_against("paper PI, continuous", paper(sloop_test::table2_pi()), 0.0,
                  {inf, 98.536153868674973, nan, 372013.91569295136});
    check_against("tuned scenario B, 100 kHz", paper(sloop_test::scenario_b_tuned_pid()), 1e-5,
                  {1.2617812820483059, 51.018965736798322, 314159.26535897929, 176739.37549500924});
}

TEST_CASE("on two 1 MHz loops Octave's margin misses a gain crossover that its freqresp confirms", "[frequency][octave]") {
    // margin(L) gives GM 5.3178 / 27.2028 at pi/dt (sloop agrees) but "no gain
    // crossover" (PM 180 at NaN); yet |L| falls through 1 near 3.7e5 and
    // 4.7e4 rad/s. Octave's freqresp at sloop's crossover (the script's `at`
    // lines) gives |L| = 1 + 1.8e-15 and 1 + 9.6e-14, and the phase margins below.
    struct case_ {
        const char* name;
        pid<double> c;
        double gm, wpc, pm_freqresp;
    };
    const case_ cases[] = {
        {"paper PI, 1 MHz", sloop_test::table2_pi(), 5.3177963735247555, 3141592.6535897935, 87.670460846157525},
        {"paper PID, 1 MHz", make(2.0, 8.0e3, 1e-6, 5e-5), 27.202831132990863, 3141592.6535897935, 134.0061616775038},
    };
    for (const auto& k : cases) {
        const auto m = margins(paper(k.c), 1e-6);
        INFO(k.name);
        REQUIRE(m.has_gain_margin);
        CHECK(m.gain_margin == Approx(k.gm).epsilon(1e-8));
        CHECK(m.phase_crossover == Approx(k.wpc).epsilon(1e-12));
        REQUIRE(m.has_phase_margin);
        REQUIRE(m.phase_margins.size() == 1);
        CHECK(m.phase_margin == Approx(k.pm_freqresp).epsilon(1e-8));
        CHECK(std::abs(std::abs(loop_transfer(paper(k.c), m.gain_crossover, 1e-6)) - 1.0) <= 1e-12);
    }
}

TEST_CASE("margins agree with Octave's margin on 1/(s+1)^3", "[frequency][octave]") {
    check_against("P, k = 5", loop_of(triple_lag(), make(5.0)), 0.0,
                  {1.6000000000000005, 17.367338298922334, 1.7320508075688776, 1.3870896648064486});
    check_against("filtered PID", loop_of(triple_lag(), make(2.0, 1.0, 0.5, 0.05)), 0.0,
                  {6.3530155421174328, 39.910380225022294, 2.1956463241081905, 0.82274495919866408});
}

}  // namespace frequency_octave_margins_test
