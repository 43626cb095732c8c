// The paper's PWM tracking (its Fig. 12 to 14) on the loop as it would run:
// a PI at 1 MHz through the converter and the 0..180 V amplifier into the
// Table 1 plant. Prints the ISE of each run and writes CSV traces and plots.
//
//   sloop_pwm_tracking [output-folder]

#include "common/paper_system.hpp"

#include <sloop/cost/ise.hpp>
#include <sloop/io/trace_csv.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/loop/simulate.hpp>
#include <sloop/sim/horizon.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace {

template <class Trace>
double rms_error(const Trace& tr) {
    double s = 0;
    for (const auto& e : tr.error) s += e(0) * e(0);
    return std::sqrt(s / static_cast<double>(tr.size()));
}

template <class Reference>
void track(const char* name, const Reference& r, const std::filesystem::path& out) {
    using namespace sloop;
    pid<double> pi = paper::controller(paper::optimized);
    pi.kd = 0.0;  // the PI part of Table 2's optimized gains
    const horizon<double> h{.dt = 1e-6, .duration = 0.04};
    const auto loop = closed_loop(r, pi, paper::drive(), paper::plant());
    const auto open = closed_loop(r, paper::open_loop_command{}, paper::drive(), paper::plant());
    const double j = ise(loop, h);
    const double j_open = ise(open, h);
    const auto tr = simulate(loop, h);
    const auto tr_open = simulate(open, h);
    std::size_t saturated = 0;
    for (const auto& v : tr.drive) saturated += (v(0) <= paper::v_min || v(0) >= paper::v_max);
    std::printf("%-10s ISE %.4e m^2 s (open loop %.4e), RMS error %.3f nm (open loop %.3f nm), "
                "drive at a limit %.1f %% of samples\n",
                name, j, j_open, 1e9 * rms_error(tr), 1e9 * rms_error(tr_open),
                100.0 * static_cast<double>(saturated) / static_cast<double>(tr.size()));
    write_csv((out / (std::string(name) + "_controlled.csv")).string(), tr);
    write_csv((out / (std::string(name) + "_uncontrolled.csv")).string(), tr_open);
}

}  // namespace

int main(int argc, char** argv) {
    const std::filesystem::path out = argc > 1 ? argv[1] : "pwm_tracking_out";
    std::filesystem::create_directories(out);
    std::printf("PI kp = %.4f, ki = %.1f through T = %.4g V/m and a %.0f..%.0f V drive, sampled at 1 MHz\n",
                paper::optimized.kp, paper::optimized.ki, paper::converter, paper::v_min, paper::v_max);
    track("pwm", paper::pwm_reference(), out);
    track("duty_pwm", paper::duty_cycle_reference(), out);
    paper::plot("pwm_tracking.py", out.string());
    std::printf("traces and figures in %s\n", out.string().c_str());
}
