// Scenario A of paper-scenario.md, analysed exactly: the paper's loop (Table 1
// plant, T = 6.173e6 V/m, ideal PID of eq. 5) with its nominal and optimized
// gains. Prints the closed-loop poles, the Routh table, the exact ISE for a
// 1.5 um step and the 100 Hz PWM, the stable interval of each gain, and
// whether the gains survive sampling; writes the kp-kd stability maps.
//
//   sloop_paper_stability [output-folder]   (CSV files stability_*.csv)

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/analysis/stability_map.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/io/csv.hpp>
#include <sloop/loop/closed_loop.hpp>

#include <cstdio>
#include <string>

using namespace sloop;

namespace {

state_space<double, 2, 1, 1> piezo() {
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
    return c;
}

void print_interval(const char* name, const stable_gain_set& s) {
    std::printf("    %s stable for:", name);
    for (const auto& iv : s.intervals) std::printf(" (%.6g, %.6g)", iv.lower, iv.upper);
    std::printf("\n");
}

void map_csv(const std::string& path, const std::vector<stability_point>& m) {
    std::vector<double> a, b, st;
    for (const auto& p : m) {
        a.push_back(p.g1);
        b.push_back(p.g2);
        st.push_back(p.stable ? 1.0 : 0.0);
    }
    write_csv(path, {"kp", "kd", "stable"}, {a, b, st});
}

}  // namespace

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : ".";
    const gain<double> conv{6.173e6};
    step<double> st;
    st.amplitude = 1.5e-6;
    pwm<double> pw;
    pw.amplitude = 1.5e-6;
    pw.frequency = 100;
    pwm<double> duty = pw;
    duty.duty_sequence = {0.5, 0.25, 0.75, 0.4};

    struct named {
        const char* name;
        pid<double> c;
    };
    for (const named& g : {named{"nominal (2, 8, 5)", gains(2, 8, 5, 0)},
                           named{"optimized (10.3147, 6.0e3, 2.4951)", gains(10.3147, 6.0e3, 2.4951, 0)}}) {
        const auto loop = closed_loop(st, g.c, conv, piezo());
        std::printf("== %s, ideal derivative (tf = 0), continuous time\n", g.name);
        const auto poles = closed_loop_poles(loop);
        std::printf("  poles [rad/s]:");
        for (int i = 0; i < poles.n; ++i) std::printf(" %.6g%+.6gj", poles.p[static_cast<std::size_t>(i)].real(), poles.p[static_cast<std::size_t>(i)].imag());
        const auto p = characteristic_polynomial(loop);
        std::printf("\n  characteristic polynomial (highest first):");
        for (int k = 0; k <= p.degree; ++k) std::printf(" %.10g", p[k]);
        const auto rh = routh_hurwitz(p);
        std::printf("\n  Routh table:\n");
        for (int i = 0; i <= rh.degree; ++i) {
            std::printf("    s^%d:", rh.degree - i);
            for (double v : rh.table[static_cast<std::size_t>(i)]) std::printf(" %14.6g", v);
            std::printf("\n");
        }
        std::printf("  Routh: stable %s, rhp %d, on axis %d\n", rh.stable ? "yes" : "no", rh.rhp, rh.on_axis);
        std::printf("  exact ISE [m^2 s]: step 20 ms %.10e, step infinite %.10e\n", exact_ise(loop, 0.02), exact_ise(loop));
        std::printf("                     PWM 100 Hz 20 ms %.10e, duty-sequence PWM 20 ms %.10e\n",
                    exact_ise(loop.with_reference(pw), 0.02), exact_ise(loop.with_reference(duty), 0.02));
        print_interval("kp", stable_interval(loop, &pid<double>::kp));
        print_interval("ki", stable_interval(loop, &pid<double>::ki));
        print_interval("kd", stable_interval(loop, &pid<double>::kd));
        for (double tf : {0.0, 1e-6, 1e-5, 1e-4}) {
            auto c = g.c;
            c.filter_time = tf;
            const auto l = loop.with_controller(c);
            std::printf("  sampled, tf = %g s: 100 kHz %s (radius %.6f), 1 MHz %s (radius %.6f)\n", tf,
                        sampled_stable(l, 1e-5) ? "stable" : "UNSTABLE", sampled_spectral_radius(l, 1e-5),
                        sampled_stable(l, 1e-6) ? "stable" : "UNSTABLE", sampled_spectral_radius(l, 1e-6));
        }
        for (double dt : {1e-5, 1e-6}) {
            double found = -1;
            for (int k = 0; k <= 80 && found < 0; ++k) {
                auto c = g.c;
                c.filter_time = 1e-8 * std::pow(10.0, k / 16.0);
                if (sampled_stable(loop.with_controller(c), dt)) found = c.filter_time;
            }
            std::printf("  smallest stable tf on a 16-per-decade grid at dt = %g s: %g s\n", dt, found);
        }
    }

    // kp-kd maps at the optimized ki: continuous with the ideal derivative,
    // sampled with tf = 1e-5 s.
    std::vector<double> kp, kd;
    for (int i = 0; i <= 120; ++i) kp.push_back(-10.0 + 60.0 * i / 120.0);
    for (int i = 0; i <= 120; ++i) kd.push_back(-0.5 + 6.0 * i / 120.0);
    const auto base = closed_loop(st, gains(10.3147, 6.0e3, 2.4951, 0), conv, piezo());
    map_csv(out + "/stability_continuous.csv", stability_map(base, &pid<double>::kp, kp, &pid<double>::kd, kd));
    const auto filt = base.with_controller(gains(10.3147, 6.0e3, 2.4951, 1e-5));
    map_csv(out + "/stability_100khz.csv", stability_map(filt, &pid<double>::kp, kp, &pid<double>::kd, kd, 1e-5));
    map_csv(out + "/stability_1mhz.csv", stability_map(filt, &pid<double>::kp, kp, &pid<double>::kd, kd, 1e-6));
    std::printf("maps written to %s/stability_{continuous,100khz,1mhz}.csv\n", out.c_str());
}
