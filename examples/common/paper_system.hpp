#pragma once
// The paper's actuator as the examples share it: Table 1 plant, the
// volts-per-metre converter of Table 3 and the 0..180 V amplifier limit,
// and Table 2's gains (Sung, Lee & Lee, piezo actuator PID control).

#include "progress.hpp"

#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/concepts.hpp>
#include <sloop/reference/references.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

namespace paper {

inline constexpr double converter = 6.173e6;  // V/m, Table 3
inline constexpr double v_min = 0.0, v_max = 180.0;

inline sloop::state_space<double, 2, 1, 1> plant() {
    sloop::state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -1.9512e7, -57018;
    p.B << 0.00591, -333.55;
    p.C << 1, 0;
    p.D << 0;
    return p;
}

inline auto drive() {
    return sloop::series(sloop::gain<double>{converter}, sloop::saturation<double>{v_min, v_max});
}

struct gains {
    const char* name;
    double kp, ki, kd;
};
inline constexpr gains nominal{"nominal", 2.0, 8.0, 5.0};
inline constexpr gains optimized{"paper-optimized", 10.3147, 6.0e3, 2.4951};

inline sloop::pid<double> controller(const gains& g, double tf = 0.0) {
    sloop::pid<double> c;
    c.kp = g.kp;
    c.ki = g.ki;
    c.kd = g.kd;
    c.filter_time = tf;
    return c;
}

// 100 Hz, 1.5 um PWM (Fig. 12) and one whose duty changes every period (Fig. 13).
inline sloop::pwm<double> pwm_reference() {
    return sloop::pwm<double>{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5};
}
inline sloop::pwm<double> duty_cycle_reference() {
    auto r = pwm_reference();
    r.duty_sequence = {0.2, 0.35, 0.5, 0.65, 0.8};
    return r;
}

// "Uncontrolled" is the actuator driven open loop: the reference converted
// to volts, no feedback. A user-written Controller block is all it takes.
struct open_loop_command {
    using scalar_type = double;
    static constexpr int inputs = 1;
    static constexpr int outputs = 1;
    struct state_type {};
    state_type initial_state() const { return {}; }
    sloop::vector<double, 1> step(state_type&, const sloop::vector<double, 1>& r, const sloop::vector<double, 1>&,
                                  double, const sloop::limits<double, 1>&) const {
        return r;
    }
};
static_assert(sloop::Controller<open_loop_command>);

// Runs a plotting script from examples/plots with python3, given the folder
// as an argument (an argument vector: no shell ever reads the folder name,
// so quotes, $(...) or ; in it are only characters). A plot is never
// required: a missing script or python3 is reported and skipped. The status
// says how the script ended, for a caller that must not go on after an
// interrupted or failed plot (the main job).
inline child_status plot(const std::string& script, const std::string& folder) {
    const std::string path = std::string(SLOOP_SOURCE_DIR) + "/examples/plots/" + script;
    if (!std::filesystem::exists(path)) {
        std::printf("(plot skipped: %s not found)\n", path.c_str());
        return {};
    }
    // Debian's interpreter, where matplotlib comes from python3-matplotlib,
    // before whatever python3 comes first in PATH (a pyenv one may lack it)
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const child_status st = run_program({python, path, folder});
    if (!st.started)
        std::printf("(plot skipped: python3 %s)\n", st.describe().c_str());
    else if (st.signal)
        std::printf("(plot interrupted: python3 %s %s)\n", script.c_str(), st.describe().c_str());
    else if (!st.ok())
        std::printf("(plot failed: python3 %s %s; is python3-matplotlib installed?)\n", script.c_str(),
                    st.describe().c_str());
    return st;
}

}  // namespace paper
