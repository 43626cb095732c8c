// Main job, stage 6: hysteresis compensation, the PID alone against the PID
// with the inverse Prandtl-Ishlinskii feed-forward.
#include "stages.hpp"

#include "../common/compensation.hpp"

#include <sloop/cost/ise.hpp>
#include <sloop/hysteresis/hammerstein_plant.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/loop/simulate.hpp>

#include <vector>

using namespace sloop;

namespace paper {

void compensation(stage_context& c) {
    const auto& opt = c.opt;
    const auto& out = c.out;
    auto& rep = c.rep;
    auto& log = c.log;
    log.begin("hysteresis compensation: PID vs PID + inverse Prandtl-Ishlinskii feed-forward");
    {
        const auto bw = paper::bouc_wen_actuator();
        const auto fitted = paper::identify_actuator(bw, 60.0);
        const auto inv = fitted.model.inverse();
        prandtl_ishlinskii<double, 1> none;
        none.weights << 1.0;
        const auto plain = hammerstein(hysteresis_cascade<decltype(none), decltype(bw)>{none, bw, 0.0, 180.0},
                                       paper::plant());
        const auto compensated = hammerstein(hysteresis_cascade<decltype(inv), decltype(bw)>{inv, bw, 0.0, 180.0},
                                             paper::plant());
        // The actuator cannot pull below its 0 V rest and hysteresis leaves it
        // extended there, so the PWM rides on a 3 um offset.
        const pwm<double> biased{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5, .offset = 3e-6};
        const pid<double> c{.kp = 2.0, .ki = 8000.0};
        const horizon<double> h{.dt = 1e-5, .duration = opt.quick ? 0.02 : 0.05};
        const auto a = simulate(closed_loop(biased, c, paper::drive(), plain), h);
        const auto b = simulate(closed_loop(biased, c, paper::drive(), compensated), h);
        const auto lin = simulate(closed_loop(biased, c, paper::drive(), paper::plant()), h);
        std::vector<double> t, r, ya, yb, yl;
        for (std::size_t k = 0; k < a.size(); ++k) {
            t.push_back(a.time[k]), r.push_back(a.reference[k](0)), ya.push_back(a.output[k](0));
            yb.push_back(b.output[k](0)), yl.push_back(lin.output[k](0));
        }
        save_csv(out, "compensation.csv", {"t_s", "reference_m", "pid_m", "pid_ff_m", "linear_m"},
                 {t, r, ya, yb, yl});
        rep.compensation(fitted.goodness_of_fit, {{"PID alone", rms(a), ise(closed_loop(biased, c, paper::drive(), plain), h)},
                                              {"PID + inverse PI", rms(b), ise(closed_loop(biased, c, paper::drive(), compensated), h)},
                                              {"no hysteresis (reference)", rms(lin), ise(closed_loop(biased, c, paper::drive(), paper::plant()), h)}});
        log.done("error RMS " + paper::fmt("%.1f", 1e9 * rms(a)) + " nm -> " + paper::fmt("%.1f", 1e9 * rms(b)) +
                 " nm with the feed-forward");
    }
}

}  // namespace paper
