// Compensation on the paper's loop: the Table 1 dynamics with a Bouc-Wen
// hysteresis element in front (the actuator), driven through the converter
// gain T = 6.173e6 V/m and the 0..180 V limit by a digital PID at 100 kHz.
// A Prandtl-Ishlinskii model is fitted to a quasi-static identification
// sweep of the actuator; its exact inverse then sits in front of the
// actuator as a feed-forward compensator. PID alone vs PID + inverse PI on a
// 100 Hz triangle and the 100 Hz 1.5 um PWM.
//
//   sloop_hysteresis_compensation [--csv PREFIX] [--kp K --ki K --kd K]

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/fit_operators.hpp>
#include <sloop/hysteresis/hammerstein_plant.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/loop/simulate.hpp>

#include "common/compensation.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

using namespace sloop;

namespace {
constexpr double converter = 6.173e6;  // V/m, paper eq. 6 and Table 3

state_space<double, 2, 1, 1> table1() {
    state_space<double, 2, 1, 1> p;
    p.A << 0.0, 1.0, -1.9512e7, -57018.0;
    p.B << 0.00591, -333.55;
    p.C << 1.0, 0.0;
    return p;
}

prandtl_ishlinskii<double, 10> identify(const bouc_wen_hysteresis<double>& bw, double peak_voltage) {
    auto fitted = paper::identify_actuator(bw, peak_voltage);
    std::printf("PI<10> fit of the actuator on a 0..%.0f V sweep: NRMSE fit %.2f %%\n", peak_voltage, fitted.goodness_of_fit);
    return fitted.model;
}

struct outcome {
    double rms;
    double ise_value;
    trace<double, 1, 1, 1> tr;
};

template <class Loop>
outcome evaluate(const Loop& loop, const horizon<double>& h) {
    auto tr = simulate(loop, h);
    double s = 0.0;
    for (const auto& e : tr.error) s += e(0) * e(0);
    return {std::sqrt(s / static_cast<double>(tr.size())), ise(loop, h), std::move(tr)};
}

void write(const std::string& path, const outcome& a, const outcome& b, const outcome& ideal) {
    std::ofstream f(path);
    f << "t_s,reference_m,y_pid_m,y_pid_ff_m,y_linear_m,v_pid_V,v_pid_ff_V\n";
    f.precision(10);
    for (std::size_t k = 0; k < a.tr.size(); ++k)
        f << a.tr.time[k] << ',' << a.tr.reference[k](0) << ',' << a.tr.output[k](0) << ',' << b.tr.output[k](0)
          << ',' << ideal.tr.output[k](0) << ',' << a.tr.drive[k](0) << ',' << b.tr.drive[k](0) << '\n';
}
}  // namespace

int main(int argc, char** argv) {
    std::string prefix;
    pid<double> c{.kp = 2.0, .ki = 8000.0, .kd = 0.0, .filter_time = 0.0};
    for (int i = 1; i + 1 < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--csv") prefix = argv[i + 1];
        if (a == "--kp") c.kp = std::stod(argv[i + 1]);
        if (a == "--ki") c.ki = std::stod(argv[i + 1]);
        if (a == "--kd") c.kd = std::stod(argv[i + 1]);
        if (a == "--tf") c.filter_time = std::stod(argv[i + 1]);
    }
    const auto bw = paper::bouc_wen_actuator();
    prandtl_ishlinskii<double, 1> none;  // the identity: no compensation
    none.weights << 1.0;
    const auto plant_pid = hammerstein(hysteresis_cascade<decltype(none), decltype(bw)>{none, bw, 0.0, 180.0}, table1());
    const auto drive = series(gain<double>{converter}, saturation<double>{0.0, 180.0});
    const horizon<double> h{.dt = 1e-5, .duration = 0.05};
    std::printf("PID kp %.4g ki %.4g kd %.4g, dt 10 us, horizon %.3g s\n", c.kp, c.ki, c.kd, h.duration);
    std::printf("%-22s %-14s %14s %14s\n", "reference", "loop", "error RMS (m)", "ISE (m^2 s)");
    // The actuator cannot pull below its 0 V rest, and after a descent the
    // hysteresis leaves it extended at 0 V: references that return to 0 m
    // are unreachable, so the triangle and the second PWM ride on an offset.
    const triangle<double> tri{.amplitude = 12e-6, .frequency = 100.0, .offset = 3e-6};
    const pwm<double> biased{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5, .offset = 3e-6};
    const pwm<double> square{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5};
    const auto run_pair = [&](const auto& r, const char* name, const char* tag, double peak_voltage) {
        const auto pi = identify(bw, peak_voltage);
        const auto inv = pi.inverse();
        const auto plant_ff =
            hammerstein(hysteresis_cascade<decltype(inv), decltype(bw)>{inv, bw, 0.0, 180.0}, table1());
        const auto a = evaluate(closed_loop(r, c, drive, plant_pid), h);
        const auto b = evaluate(closed_loop(r, c, drive, plant_ff), h);
        const auto ideal = evaluate(closed_loop(r, c, drive, table1()), h);
        std::printf("%-22s %-14s %14.4g %14.4g\n", name, "PID", a.rms, a.ise_value);
        std::printf("%-22s %-14s %14.4g %14.4g\n", name, "PID + inv PI", b.rms, b.ise_value);
        std::printf("%-22s %-14s %14.4g %14.4g\n", name, "no hysteresis", ideal.rms, ideal.ise_value);
        if (!prefix.empty()) write(prefix + tag + ".csv", a, b, ideal);
    };
    run_pair(tri, "triangle 100 Hz 3-15 um", "_triangle", 180.0);
    run_pair(square, "PWM 100 Hz 0-1.5 um", "_pwm", 30.0);
    run_pair(biased, "PWM 100 Hz 3-4.5 um", "_pwm_biased", 60.0);
    return 0;
}
