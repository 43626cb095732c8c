// Main job, stage 7: what an engineer checks before trusting gains. The
// margins, sensitivity peaks, bandwidth and step metrics of Table 2's gains
// and of the tuned ones, continuous and as sampled, and the Bode and Nyquist
// data of the tuned loop (issue 11). A saturating drive is analysed by its
// small-signal gain; the step metrics come from the loop as it runs.
#include "stages.hpp"
#include "step_response.hpp"

#include <sloop/cost/ise.hpp>
#include <sloop/cost/step_info.hpp>
#include <sloop/frequency/bode.hpp>
#include <sloop/frequency/margins.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/loop/simulate.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/tune/robust.hpp>
#include <sloop/tune/tune.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace sloop;

namespace paper {

namespace {

// Log-spaced times from t0 to t1: the step metrics of a loop whose modes span
// microseconds to seconds, each crossing time to 0.5 % of itself.
std::vector<double> log_times(double t0, double t1, int n) {
    std::vector<double> t;
    for (int k = 0; k < n; ++k) t.push_back(t0 * std::pow(t1 / t0, static_cast<double>(k) / (n - 1)));
    return t;
}

template <class Loop>
frequency_row analyse(const std::string& name, const std::string& where, const Loop& loop, double dt,
                      const step_response_info& si) {
    frequency_row r;
    r.name = name;
    r.loop = where;
    const auto m = dt > 0.0 ? margins(loop, dt) : margins(loop);
    const auto p = dt > 0.0 ? sensitivity_peaks(loop, dt) : sensitivity_peaks(loop);
    r.gain_margin = m.gain_margin;
    r.phase_margin = m.phase_margin;
    r.delay_margin = m.delay_margin;
    r.has_gain_margin = m.has_gain_margin;
    r.has_phase_margin = m.has_phase_margin;
    r.ms = p.ms;
    r.mt = p.mt;
    r.bandwidth = dt > 0.0 ? bandwidth(loop, dt) : bandwidth(loop);
    r.overshoot = si.overshoot;
    r.settling_time = si.settling_time;
    return r;
}

}  // namespace

void frequency(stage_context& c, const tuned_gains& g) {
    const auto& opt = c.opt;
    const auto& out = c.out;
    auto& rep = c.rep;
    auto& log = c.log;
    log.begin("frequency: margins, sensitivity peaks, bandwidth and step metrics; Bode and Nyquist data");
    const double amplitude = 1.5e-6;
    const step<double> step_ref{.amplitude = amplitude};
    const auto linear = [&](const pid<double>& k) { return closed_loop(step_ref, k, gain<double>{converter}, plant()); };
    const auto running = [&](const pid<double>& k) { return closed_loop(step_ref, k, drive(), plant()); };

    // continuous loops (ideal derivative): the exact step response
    const auto times = log_times(1e-8, 40.0, opt.quick ? 1500 : 4000);
    const auto continuous_row = [&](const std::string& name, const pid<double>& k) {
        const auto y = continuous_step_response_at(linear(k), amplitude, times);
        rep.frequency(analyse(name, "continuous", linear(k), 0.0, step_info(times, y, amplitude)));
    };
    continuous_row("nominal (Table 2)", controller(nominal));
    continuous_row("paper-optimized (Table 2)", controller(optimized));
    continuous_row("sloop scenario A", g.continuous);

    // sampled loops: margins of the small-signal loop, step metrics of the
    // loop as it runs (0..180 V drive), over 50 ms
    const auto sampled_row = [&](const std::string& name, const pid<double>& k, double dt) {
        const double duration = 0.05;
        const auto tr = simulate(running(k), horizon<double>{.dt = dt, .duration = duration});
        const std::string where = dt <= 1e-6 ? fmt("sampled, %.0f MHz", 1e-6 / dt) : fmt("sampled, %.0f kHz", 1e-3 / dt);
        auto si = step_info(tr);
        // still leaving the band in the last tenth of the run: it has not
        // settled (an unstable loop held between the rails by the drive)
        if (si.settling_time > 0.9 * duration) si.settling_time = std::numeric_limits<double>::infinity();
        rep.frequency(analyse(name, where, running(k), dt, si));
    };
    sampled_row("nominal (Table 2)", sampled_pid(nominal.kp, nominal.ki, nominal.kd, g.tf_b), c.dt_b);
    sampled_row("paper-optimized (Table 2)", sampled_pid(optimized.kp, optimized.ki, optimized.kd, g.tf_b), c.dt_b);
    for (const double dt : {1e-5, 1e-6}) sampled_row("sloop scenario B", g.sampled, dt);

    // Bode and Nyquist data of the tuned scenario-B loop: continuous, and
    // sampled at 100 kHz and 1 MHz, each up to its Nyquist frequency
    const int n = opt.quick ? 300 : 1200;
    const auto loop_b = running(g.sampled);
    const auto save_tables = [&](const std::string& tag, const bode_table& b, const nyquist_table& q) {
        save_csv(out, "bode_" + tag + ".csv", {"w_rad_s", "magnitude_db", "phase_deg"}, {b.w, b.magnitude, b.phase});
        save_csv(out, "nyquist_" + tag + ".csv", {"w_rad_s", "re", "im"}, {q.w, q.re, q.im});
    };
    save_tables("continuous", bode(loop_b, 10.0, 1e8, n), nyquist(loop_b, 10.0, 1e8, n));
    for (const double dt : {1e-5, 1e-6}) {
        const double top = 3.141592653589793 / dt;
        const std::string tag = dt == 1e-5 ? "100khz" : "1mhz";
        save_tables(tag, bode(loop_b, 10.0, top, n, dt), nyquist(loop_b, 10.0, top, n, dt));
    }
    // The trade-off: scenario B tuned again under max_sensitivity for several
    // limits on Ms (issue 11, item 5), from stage 4's start and bounds; the
    // last row is stage 4's result (sampled stability only).
    {
        const auto loop_t = closed_loop(pwm_reference(), sampled_pid(2, 8, 5, g.tf_b), drive(), plant());
        const horizon<double> h_b{.dt = c.dt_b, .duration = 0.02};
        const vector<double, 3> lo(0, 0, 0), hi(20, 2e4, 1e-3);
        std::vector<double> limits, ms, cost;
        const auto row = [&](double limit, const pid<double>& k, double j) {
            const auto tuned = loop_t.with_controller(k);
            const auto tr = simulate(running(k), horizon<double>{.dt = c.dt_b, .duration = 0.05});
            const auto si = step_info(tr);
            const double ms_now = sensitivity_peaks(tuned, c.dt_b).ms;  // checked afresh, not taken from tune
            rep.robust({limit, k.kp, k.ki, k.kd, j, ms_now, margins(tuned, c.dt_b).phase_margin, si.overshoot,
                        si.settling_time});
            limits.push_back(limit), ms.push_back(ms_now), cost.push_back(j);
        };
        for (const double limit : {1.2, 1.4, 1.6, 2.0}) {
            const auto t = tune(loop_t, h_b, nelder_mead{}, lo, hi, {}, max_sensitivity{.ms = limit, .dt = c.dt_b});
            row(limit, t.controller, t.cost);
        }
        row(std::numeric_limits<double>::infinity(), g.sampled, ise(loop_t.with_controller(g.sampled), h_b));
        std::vector<double> shown_limits = limits;
        for (double& l : shown_limits) l = std::isfinite(l) ? l : 0.0;  // 0: unconstrained
        save_csv(out, "ms_tradeoff.csv", {"ms_limit", "ms", "ise_m2s"}, {shown_limits, ms, cost});
    }
    const auto m = margins(loop_b, c.dt_b);
    log.done("scenario B at the loop's rate: phase margin " + fmt("%.1f", m.phase_margin) + " deg, gain margin " +
             (m.has_gain_margin ? fmt("%.2f", m.gain_margin) : std::string("none")) + ", Ms " +
             fmt("%.2f", sensitivity_peaks(loop_b, c.dt_b).ms));
}

}  // namespace paper
