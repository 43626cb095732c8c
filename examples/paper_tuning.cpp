// The paper's PID tuning (Sung, Lee & Lee, Table 2), both ways of reading it:
// (A) the continuous loop with the ideal PID and the exact ISE, as the paper
// analyses it; (B) the same actuator driven by a 100 kHz digital PID with a
// derivative filter, anti-windup and the 0..180 V limit, tuned on the
// sampled ISE with both policies. Prints the gain tables and writes the
// scenario-B responses (the paper's Fig. 11/12) to CSV for
// examples/plots/tuning_responses.py.
//
// usage: sloop_paper_tuning [output_dir]
#include <sloop/sloop.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/tune/tune.hpp>

#include <cstdio>
#include <fstream>
#include <string>

using namespace sloop;

namespace {

state_space<double, 2, 1, 1> paper_plant() {  // Table 1
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -1.9512e7, -57018;
    p.B << 0.00591, -333.55;
    p.C << 1, 0;
    return p;
}

pid<double> gains(double kp, double ki, double kd, double tf) {
    pid<double> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.filter_time = tf;
    c.windup = anti_windup::clamping;
    return c;
}

// Fraction of samples at which the drive sits on its 0 V or 180 V rail.
template <class L>
double saturated_fraction(const L& loop, const horizon<double>& h) {
    long long n = 0, k = 0;
    run(loop, h, [&](const sample_t<L>& s) {
        ++k;
        if (s.v(0) <= 0.0 || s.v(0) >= 180.0) ++n;
    });
    return k ? static_cast<double>(n) / static_cast<double>(k) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : ".";
    const auto plant = paper_plant();
    const double T = 6.173e6;  // V/m, Table 3

    // ---- scenario A: continuous loop, ideal PID, exact ISE --------------------
    const pwm<double> pwm_ref{1.5e-6, 100.0, 0.5};
    const double horizon_a = 0.02;
    const auto loop_a = closed_loop(pwm_ref, gains(2, 8, 5, 0.0), gain<double>{T}, plant);
    const Eigen::Vector3d lo_a(0.1, 1.0, 0.1), hi_a(20.0, 1e4, 5.0);  // contain nominal and paper gains
    const auto exact = value_only([&](const auto& l) { return exact_ise(l, horizon_a); });
    const auto ta_nm = tune(loop_a, exact, nelder_mead{}, lo_a, hi_a);
    const auto ta_bf = tune(loop_a, exact, finite_difference_bfgs{}, lo_a, hi_a);

    std::printf("Scenario A: continuous loop, ideal PID, exact ISE of the 100 Hz 1.5 um PWM over %.0f ms\n",
                horizon_a * 1e3);
    std::printf("bounds kp [%g, %g], ki [%g, %g], kd [%g, %g]\n", lo_a(0), hi_a(0), lo_a(1), hi_a(1), lo_a(2), hi_a(2));
    std::printf("%-22s %10s %10s %10s %14s %8s %9s\n", "gains", "kp", "ki", "kd", "ISE [m^2 s]", "evals", "time [ms]");
    const auto row_a = [&](const char* name, const pid<double>& c, long evals, double secs) {
        const auto l = loop_a.with_controller(c);
        std::printf("%-22s %10.4g %10.4g %10.4g %14.4e %8ld %9.2f\n", name, c.kp, c.ki, c.kd, exact_ise(l, horizon_a),
                    evals, secs * 1e3);
    };
    row_a("nominal (Table 2)", gains(2, 8, 5, 0.0), 0, 0.0);
    row_a("paper (Table 2)", gains(10.3147, 6.0e3, 2.4951, 0.0), 0, 0.0);
    row_a("sloop nelder_mead", ta_nm.controller, ta_nm.evaluations, ta_nm.seconds);
    row_a("sloop bfgs (fin. diff.)", ta_bf.controller, ta_bf.evaluations, ta_bf.seconds);

    // ---- scenario B: 100 kHz digital PID, 0..180 V, sampled ISE ---------------
    const horizon<double> h{1e-5, 0.02};
    const double tf = 5e-5;
    const auto loop_b = closed_loop(pwm_ref, gains(2, 8, 5, tf), series(gain<double>{T}, saturation<double>{0.0, 180.0}),
                                    plant);
    const Eigen::Vector3d lo_b(0, 0, 0), hi_b(20, 2e4, 1e-3);
    const auto tb_nm = tune(loop_b, h, nelder_mead{}, lo_b, hi_b);
    const auto tb_bf = tune(loop_b, h, bfgs{}, lo_b, hi_b);

    std::printf("\nScenario B: 100 kHz PID (tf = %g s, clamping anti-windup), 0..180 V, sampled ISE over %.0f ms\n", tf,
                h.duration * 1e3);
    std::printf("bounds kp [%g, %g], ki [%g, %g], kd [%g, %g]\n", lo_b(0), hi_b(0), lo_b(1), hi_b(1), lo_b(2), hi_b(2));
    std::printf("%-22s %10s %10s %10s %14s %12s %8s %9s\n", "gains", "kp", "ki", "kd", "ISE [m^2 s]", "on a rail",
                "evals", "time [ms]");
    const auto row_b = [&](const char* name, const pid<double>& c, long evals, double secs) {
        const auto l = loop_b.with_controller(c);
        std::printf("%-22s %10.4g %10.4g %10.4g %14.4e %11.1f%% %8ld %9.2f\n", name, c.kp, c.ki, c.kd, ise(l, h),
                    100.0 * saturated_fraction(l, h), evals, secs * 1e3);
    };
    row_b("nominal (Table 2)", gains(2, 8, 5, tf), 0, 0.0);
    row_b("paper (Table 2)", gains(10.3147, 6.0e3, 2.4951, tf), 0, 0.0);
    row_b("sloop nelder_mead", tb_nm.controller, tb_nm.evaluations, tb_nm.seconds);
    row_b("sloop bfgs (dual)", tb_bf.controller, tb_bf.evaluations, tb_bf.seconds);

    // ---- traces behind the figures ----------------------------------------------
    const std::string path = out + "/tuning_scenario_b.csv";
    std::ofstream csv(path);
    csv << "t,r,y_nominal,y_paper,y_nelder_mead,y_bfgs,v_nominal,v_paper,v_nelder_mead,v_bfgs\n";
    const auto tr_n = simulate(loop_b.with_controller(gains(2, 8, 5, tf)), h);
    const auto tr_p = simulate(loop_b.with_controller(gains(10.3147, 6.0e3, 2.4951, tf)), h);
    const auto tr_m = simulate(loop_b.with_controller(tb_nm.controller), h);
    const auto tr_b = simulate(loop_b.with_controller(tb_bf.controller), h);
    for (std::size_t k = 0; k < tr_n.size(); ++k) {
        csv << tr_n.time[k] << ',' << tr_n.reference[k](0) << ',' << tr_n.output[k](0) << ',' << tr_p.output[k](0)
            << ',' << tr_m.output[k](0) << ',' << tr_b.output[k](0) << ',' << tr_n.drive[k](0) << ','
            << tr_p.drive[k](0) << ',' << tr_m.drive[k](0) << ',' << tr_b.drive[k](0) << '\n';
    }
    std::printf("\nwrote %s (draw with examples/plots/tuning_responses.py)\n", path.c_str());
    return 0;
}
