// The sampled ISE of the paper's saturated loop against the loop written
// out by hand in scalars (tests/support/hand_written_loop.hpp): the kernel
// (run, the steppers, pid, the drive, the PWM) and the hand-written loop
// share only zoh, so an error in the recursion's order, the anti-windup or
// the rails shows here, where comparing ise with simulate (one run under
// both) cannot see it.
#include <sloop/cost/ise.hpp>

#include <catch2/catch.hpp>

#include <cmath>

#include "hand_written_loop.hpp"
#include "paper_fixture.hpp"

namespace loop_ise_hand_written_test {  // the names of this file stay its own in a unity build

using namespace sloop;

TEST_CASE("ise of the paper's saturated loop equals the loop written out by hand", "[ise][paper]") {
    using sloop_test::hand_loop;
    const auto r = sloop_test::paper_pwm();
    const hand_loop cases[] = {
        // Table 2's PI with a 10 us filter at 1 MHz (benchmarks/cost/bench_ise.cpp's loop)
        {sloop_test::table2_kp, sloop_test::table2_ki, 0.0, 1e-5, 1e-6, 0.02, r.amplitude, r.frequency, r.duty},
        // scenario B at its tuned gains, 100 kHz
        {sloop_test::scenario_b_tuned_kp, sloop_test::scenario_b_tuned_ki, 0.0, 5e-5, 1e-5, 0.02, r.amplitude, r.frequency, r.duty},
        // a filtered derivative against the rails, 100 kHz, 30 % duty
        {2.0, 8.0, 1e-4, 5e-5, 1e-5, 0.03, r.amplitude, r.frequency, 0.3},
    };
    for (const auto& c : cases) {
        pid<double> p = sloop_test::make_pid(c.kp, c.ki, c.kd, c.tf);
        p.windup = anti_windup::clamping;
        const pwm<double> ref{.amplitude = c.amplitude, .frequency = c.frequency, .duty = c.duty};
        const auto loop = closed_loop(ref, p, sloop_test::paper_drive(), sloop_test::paper_plant());
        long long clipped = 0;
        const double want = sloop_test::hand_written_ise(c, &clipped);
        INFO("kp " << c.kp << " ki " << c.ki << " kd " << c.kd << " tf " << c.tf << " dt " << c.dt);
        REQUIRE(std::isfinite(want));
        CHECK(clipped > 0);  // the rails act: 8893, 952 and 2103 samples
        // The same operations in another order (matrix products against
        // scalar ones): equal to the last bit on x86-64 (measured). Where the
        // compiler contracts a * b + c into an FMA, a rail's switch can move by
        // a sample, 2e-5 in J (benchmarks/CMakeLists.txt); the other two
        // anti-windups move it by 0.4 % to 150 % on these loops.
        CHECK(ise(loop, horizon<double>{.dt = c.dt, .duration = c.duration}) == Approx(want).epsilon(1e-4));
    }
}
}  // namespace loop_ise_hand_written_test
