// Main job, stage 5: the tuned sampled loop and the open loop on the 100 Hz
// PWM and on the duty-cycle PWM (Figs. 12 to 14).
#include "stages.hpp"

#include <sloop/cost/ise.hpp>
#include <sloop/io/trace_csv.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/loop/simulate.hpp>

#include <string>

using namespace sloop;

namespace paper {

namespace {

template <class Trace>
void save_trace(const std::filesystem::path& folder, const std::string& name, const Trace& tr) {
    try {
        write_csv((folder / name).string(), tr);
    } catch (const std::runtime_error& e) {
        throw usage_error(e.what());
    }
}

}  // namespace

void tracking(stage_context& c, const tuned_gains& g) {
    const auto& opt = c.opt;
    const auto& out = c.out;
    auto& rep = c.rep;
    auto& log = c.log;
    const double dt_b = c.dt_b;
    const pid<double>& tuned_b = g.sampled;
    log.begin("tracking: the 100 Hz 1.5 um PWM and the duty-cycle PWM, tuned loop vs open loop");
    const horizon<double> h_track{.dt = dt_b, .duration = opt.quick ? 0.02 : 0.04};
    const auto track = [&](const char* name, const pwm<double>& r) {
        const auto loop = closed_loop(r, tuned_b, paper::drive(), paper::plant());
        const auto open = closed_loop(r, paper::open_loop_command{}, paper::drive(), paper::plant());
        const auto tr = simulate(loop, h_track);
        const auto to = simulate(open, h_track);
        save_trace(out, std::string(name) + "_controlled.csv", tr);
        save_trace(out, std::string(name) + "_uncontrolled.csv", to);
        rep.tracking({name, ise(loop, h_track), ise(open, h_track), rms(tr), rms(to), rail_fraction(tr)});
    };
    if (opt.reference != "duty") track("pwm", paper::pwm_reference());
    if (opt.reference != "pwm") track("duty_pwm", paper::duty_cycle_reference());
    log.done("traces written");
}

}  // namespace paper
