#pragma once
// report.md of the main job: one section per stage, its tables, its figures
// and a paragraph on what the numbers mean, filled in from the run; written
// last, once the figures are drawn, and checked like every other write.

#include "model_summary.hpp"
#include "progress.hpp"

#include <sloop/analysis/stable_interval.hpp>
#include <sloop/io/atomic_file.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace paper {

inline std::string fmt(const char* f, ...) {
    va_list ap, again;
    va_start(ap, f);
    va_copy(again, ap);
    const int n = std::vsnprintf(nullptr, 0, f, ap);
    va_end(ap);
    std::string out(static_cast<std::size_t>(n > 0 ? n : 0) + 1, '\0');
    std::vsnprintf(out.data(), out.size(), f, again);
    va_end(again);
    out.pop_back();
    return out;
}

inline std::string complex_str(std::complex<double> z) {
    if (std::abs(z.imag()) < 1e-9 * std::abs(z.real())) return fmt("%.4g", z.real());
    return fmt("%.4g %c %.4gj", z.real(), z.imag() < 0 ? '-' : '+', std::abs(z.imag()));
}

inline std::string interval_str(const std::vector<sloop::gain_interval>& iv) {
    if (iv.empty()) return "none";
    std::string s;
    for (const auto& i : iv) {
        if (!s.empty()) s += " U ";
        const auto num = [](double v) { return fmt("%.4g", v == 0.0 ? 0.0 : v); };
        s += "(" + (std::isinf(i.lower) ? std::string(i.lower < 0 ? "-inf" : "inf") : num(i.lower)) + ", " +
             (std::isinf(i.upper) ? std::string(i.upper < 0 ? "-inf" : "inf") : num(i.upper)) + ")";
    }
    return s;
}

struct stability_row {
    std::string name;
    double kp = 0, ki = 0, kd = 0;
    std::vector<double> polynomial, routh_first_column;
    std::vector<std::complex<double>> poles;
    bool stable = false;
    int rhp = 0;
    std::vector<std::vector<sloop::gain_interval>> intervals;  // kp, ki, kd
    struct sampled_verdict {
        double tf, radius_100k, radius_1m;
    };
    std::vector<sampled_verdict> sampled;
};

struct tuning_row {
    std::string name;
    double kp, ki, kd;
    double cost;       // scenario A: exact ISE of the PWM; scenario B: sampled ISE
    double second;     // scenario A: exact ISE of the step, infinite horizon; B: % of samples on a rail
    double third;      // scenario A: slowest pole real part; B: small-signal spectral radius
    long evaluations;  // 0 for the paper's rows
    double seconds;
};

struct tracking_row {
    std::string name;
    double ise_closed, ise_open, rms_closed, rms_open, rail_percent;
};

struct compensation_row {
    std::string name;
    double rms, ise_value;
};

// Stage 7: scenario B tuned under a limit on Ms (+inf: stage 4's gains).
struct robust_row {
    double limit, kp, ki, kd, cost, ms, phase_margin, overshoot, settling_time;
};

// Stage 7: a gain set's margins (small-signal), peaks, bandwidth, and the
// step metrics of the loop as it runs.
struct frequency_row {
    std::string name, loop;
    double gain_margin = 0, phase_margin = 0, delay_margin = 0;
    bool has_gain_margin = false, has_phase_margin = false;
    double ms = 0, mt = 0, bandwidth = 0, overshoot = 0, settling_time = 0;
};

class report_writer {
public:
    explicit report_writer(std::filesystem::path folder) : folder_(std::move(folder)) {}

    void identification(const model_summary& paper, const model_summary& id, double fit, long evals, double dt,
                        long samples) {
        auto& s = section_[0];
        s += "## 1. Experiment and 2. identification\n\n";
        s += fmt("The paper's experiment (its Fig. 6) is re-run on the Table 1 actuator with a Prandtl-Ishlinskii "
                 "hysteresis in front of it and 2 nm RMS sensor noise: a 90 V, 100 Hz triangle, %ld samples at "
                 "%.0f kHz. A second-order model is identified by MOESP, refined by minimizing the simulation "
                 "error (BFGS with dual-number gradients, %ld evaluations) and converted to continuous time.\n\n",
                 samples, 1e-3 / dt, evals);
        s += "| model | slow pole [rad/s] | fast pole [rad/s] | zero [rad/s] | DC gain [m/V] | A21 | A22 | fit [%] |\n";
        s += "|---|---|---|---|---|---|---|---|\n";
        const auto row = [&](const char* name, const model_summary& m, const std::string& f) {
            s += fmt("| %s | %s | %s | %.1f | %.4e | %.4g | %.5g | %s |\n", name, complex_str(m.p1).c_str(),
                     complex_str(m.p2).c_str(), m.zero, m.dc_gain, m.form.A(1, 0), m.form.A(1, 1), f.c_str());
        };
        row("Table 1 (paper)", paper, "-");
        row("identified by sloop", id, fmt("%.2f", fit));
        s += fmt("\nThe identified model is the linear part of a hysteretic actuator, so it cannot fit it exactly: "
                 "the %.2f %% fit is what remains once the hysteresis loop is averaged out, which is the paper's "
                 "own observation in its Fig. 8. The slow pole is off by %.1f %%, the fast pole by %.1f %% and the "
                 "DC gain by %.2f %% from Table 1: the hysteresis and the noise, not the method, set these "
                 "(on the same experiment without hysteresis MOESP recovers Table 1's slow pole to 0.1 %%; "
                 "`build/release/examples/sloop_paper_identification`).\n\n",
                 fit, 100 * std::abs(id.p1.real() / paper.p1.real() - 1), 100 * std::abs(id.p2.real() / paper.p2.real() - 1),
                 100 * std::abs(id.dc_gain / paper.dc_gain - 1));
        s += "![Fig. 6: the experiment](fig06_experiment.png)\n\n";
        s += "![Fig. 7: measured and model displacement](fig07_model_vs_measured.png)\n\n";
        s += "![Fig. 8: displacement against voltage](fig08_hysteresis.png)\n\n";
    }

    void stability(const stability_row& r) {
        auto& s = section_[1];
        if (s.empty())
            s += "## 3. Stability\n\nThe continuous loop of the paper's Fig. 9: PID `kp + ki/s + kd s` (ideal "
                 "derivative, as in its eq. 5), the converter T = 6.173e6 V/m, the Table 1 plant. The "
                 "characteristic polynomial is formed exactly and its Routh table counts right-half-plane roots; "
                 "each gain's stable interval holds the other two at their values.\n\n";
        s += fmt("### %s gains (kp %.6g, ki %.6g, kd %.6g)\n\n", r.name.c_str(), r.kp, r.ki, r.kd);
        s += "- characteristic polynomial (highest degree first): ";
        for (double c : r.polynomial) s += fmt("%.6g ", c);
        s += "\n- Routh first column: ";
        for (double c : r.routh_first_column) s += fmt("%.6g ", c);
        s += fmt("\n- verdict: %s (%d roots in the right half-plane)\n- closed-loop poles [rad/s]: ",
                 r.stable ? "stable" : "UNSTABLE", r.rhp);
        for (std::size_t i = 0; i < r.poles.size(); ++i) s += (i ? ", " : "") + complex_str(r.poles[i]);
        s += "\n- stable intervals: kp " + interval_str(r.intervals[0]) + ", ki " + interval_str(r.intervals[1]) +
             ", kd " + interval_str(r.intervals[2]) + "\n";
        for (const auto& v : r.sampled)
            s += fmt("- sampled (backward-difference derivative, tf = %g s): spectral radius %.4g at 100 kHz (%s), "
                     "%.4g at 1 MHz (%s)\n",
                     v.tf, v.radius_100k, v.radius_100k < 1 ? "stable" : "UNSTABLE", v.radius_1m,
                     v.radius_1m < 1 ? "stable" : "UNSTABLE");
        s += "\n";
        any_sampled_stable_ = any_sampled_stable_ || std::any_of(r.sampled.begin(), r.sampled.end(), [](const auto& v) {
                                  return v.radius_100k < 1 || v.radius_1m < 1;
                              });
    }

    void scenario_a(const tuning_row& r) { rows_a_.push_back(r); }
    void scenario_b(const tuning_row& r) { rows_b_.push_back(r); }
    void tuning_notes(double horizon_a, double dt_b, double tf_b) {
        horizon_a_ = horizon_a;
        dt_b_ = dt_b;
        tf_b_ = tf_b;
    }
    void tracking(const tracking_row& r) { rows_t_.push_back(r); }
    void frequency(const frequency_row& r) { rows_f_.push_back(r); }
    void robust(const robust_row& r) { rows_r_.push_back(r); }
    void compensation(double fit, std::vector<compensation_row> rows) {
        fit_pi_ = fit;
        rows_c_ = std::move(rows);
    }

    // Writes report.md, after the figures have been drawn (or not): a figure
    // that is not in the folder is named as not drawn instead of linked, so
    // the report never shows a figure that does not exist. Every write is
    // checked; a failure is a std::runtime_error.
    void finish(double rate, bool quick) {
        std::ostringstream f;
        f << section_[0] << section_[1] << "![Stability maps](stability_maps.png)\n\n";
        f << (any_sampled_stable_ ? "" : "**Neither of Table 2's gain sets survives sampling.** ")
          << "The paper's analysis is continuous. With an ideal derivative the direct path through it, "
             "`T kd C B` (about 1.8e5 for the nominal gains), is absorbed algebraically and the loop is stable. "
             "Sampled, the same path multiplies the error from one sample to the next by a factor of that order, "
             "which is the spectral radius printed above; a derivative filter does not cure it at these sample "
             "rates. The maps show the sampled stable region shrinking to kd below about 1e-3 s, four decades "
             "below Table 2.\n\n";
        write_tuning(f);
        write_tracking(f);
        f << "## 6. Hysteresis compensation\n\n"
          << fmt("A Bouc-Wen element in front of the Table 1 dynamics plays the actuator's hysteresis; a "
                 "Prandtl-Ishlinskii operator with 10 plays fitted to a quasi-static sweep of it (fit %.2f %%) is "
                 "inverted exactly and placed before the actuator as a feed-forward. The PID (kp 2, ki 8000, "
                 "100 kHz) tracks a 100 Hz, 1.5 um PWM on a 3 um offset (the actuator cannot pull below its 0 V "
                 "rest).\n\n",
                 fit_pi_)
          << "| loop | error RMS [nm] | ISE [m^2 s] |\n|---|---|---|\n";
        for (const auto& r : rows_c_) f << fmt("| %s | %.2f | %.4e |\n", r.name.c_str(), 1e9 * r.rms, r.ise_value);
        if (rows_c_.size() == 3) {
            const double gained = rows_c_[0].rms - rows_c_[1].rms, lost = rows_c_[0].rms - rows_c_[2].rms;
            f << (gained > 0 ? fmt("\nThe feed-forward takes back %.0f %% of the error RMS that the hysteresis costs "
                                   "the feedback loop alone (the last row is the same loop on a hysteresis-free "
                                   "actuator).\n\n",
                                   lost > 0 ? 100.0 * gained / lost : 100.0)
                             : std::string("\nOn this reference the feed-forward does not help: the inverse model's "
                                           "error outweighs the hysteresis it removes.\n\n"));
        }
        f << "![Hysteresis compensation](fig_compensation.png)\n\n";
        write_frequency(f);
        int figures = 0;
        missing_figures_ = 0;
        const std::string body = resolve_figures(f.str(), figures, missing_figures_);
        std::string head = std::string("# sloop: the paper end to end\n\n") +
                           "Sung, Lee & Lee, *A Method of Hysteresis Modeling and Traction Control for a Piezoelectric "
                           "Actuator*, redone with sloop by `scripts/reproduce`" +
                           (quick ? " (quick run: reduced sizes)" : "") +
                           fmt(", scenario B sampled at %.0f kHz.", rate / 1e3) +
                           " Every figure below is drawn from the CSV files beside this report.\n\n";
        if (missing_figures_ > 0)
            head += fmt("**%d of the %d figures were not drawn**: they need python3 with matplotlib and numpy; "
                        "`python3 examples/plots/paper_report.py <this folder>` draws them from the CSV files.\n\n",
                        missing_figures_, figures);
        sloop::detail::write_text_file((folder_ / "report.md").string(), head + body, "report_writer");
    }
    [[nodiscard]] int missing_figures() const { return missing_figures_; }

private:
    // The evaluations and time of a tuned row; the paper's rows were not
    // searched here, so they show "-" rather than a count of 0.
    template <class Row>
    static std::string search_cells(const Row& r) {
        if (r.evaluations <= 0) return "- | -";
        return fmt("%ld | %.1f", r.evaluations, 1e3 * r.seconds);
    }

    void write_tuning(std::ostream& f) const {
        f << "## 4. Tuning\n\n### Scenario A: the paper's continuous loop\n\n"
          << fmt("Ideal PID, exact ISE of the 100 Hz, 1.5 um PWM over %.0f ms (piecewise-constant reference, "
                 "modal sums), Nelder-Mead inside kp 0.1..20, ki 1..1e4, kd 0.1..5 (bounds that contain Table 2).\n\n",
                 1e3 * horizon_a_)
          << "| gains | kp | ki | kd | ISE, PWM 20 ms [m^2 s] | ISE, step, infinite [m^2 s] | slowest pole [rad/s] | evaluations | time [ms] |\n"
          << "|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& r : rows_a_)
            f << fmt("| %s | %.5g | %.5g | %.5g | %.4e | %.4e | %.4g | ", r.name.c_str(), r.kp, r.ki, r.kd, r.cost,
                     r.second, r.third)
              << search_cells(r) << " |\n";
        if (rows_a_.size() >= 3) {
            const bool paper_worse = rows_a_[1].cost > rows_a_[0].cost;
            f << fmt("\nsloop's gains lower the exact ISE to %.3g of the paper-optimized gains'. ", rows_a_[2].cost / rows_a_[1].cost)
              << (paper_worse ? "On this cost the paper's optimized gains do worse than its nominal ones, so Table 2's "
                                "ranking does not carry over to the exact continuous ISE of the PWM. "
                              : "The paper's optimized gains do better than its nominal ones, as Table 2 says. ")
              << "In continuous time, with an ideal derivative, higher gains keep paying off; a sampled loop cannot "
                 "follow them, which is why scenario B exists.\n\n";
        }
        f
          << "### Scenario B: the loop as it runs\n\n"
          << fmt("A digital PID every %.3g us with a derivative filter (tf = %g s) and clamping anti-windup, "
                 "the 0..180 V drive, the plant advanced exactly between samples; sampled ISE of the same PWM; "
                 "tuned inside kp 0..20, ki 0..2e4, kd 0..1e-3 and inside the sampled stable region "
                 "(small-signal spectral radius below 1).\n\n",
                 1e6 * dt_b_, tf_b_)
          << "| gains | kp | ki | kd | ISE [m^2 s] | drive on a rail [%] | spectral radius | evaluations | time [ms] |\n"
          << "|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& r : rows_b_)
            f << fmt("| %s | %.5g | %.5g | %.5g | %.4e | %.1f | %.4g | ", r.name.c_str(), r.kp, r.ki, r.kd, r.cost,
                     r.second, r.third)
              << search_cells(r) << " |\n";
        f << "\nWith the paper's gains the sampled loop is unstable (spectral radius above 1) and only the drive's "
             "limits keep it bounded: it chatters between 0 and 180 V. The tuned gains are stable and track; "
             "their ISE is the honest figure for the real actuator.\n\n"
          << "![Fig. 11: step responses](fig11_step_responses.png)\n\n";
    }

    // "-" for a margin that does not exist (no crossover to measure it at).
    static std::string margin_cell(bool has, double v, const char* format) {
        return has && std::isfinite(v) ? fmt(format, v) : std::string("-");
    }

    void write_frequency(std::ostream& f) const {
        f << "## 7. Margins, sensitivity and step metrics\n\n"
          << "What a control engineer checks before trusting gains: the gain margin (ratio) and phase margin "
             "(MATLAB's `margin`: the crossover nearest to instability), the delay margin, the peaks of the "
             "sensitivity |S| (Ms) and of |T| (Mt), the closed-loop bandwidth (-3 dB of T), and the overshoot "
             "and 2 % settling time of a 1.5 um step (MATLAB's `stepinfo`). Margins and peaks are those of the "
             "small-signal loop (the 0..180 V drive replaced by its gain); the step metrics of a sampled loop "
             "come from the loop as it runs, drive limits included, over 50 ms (`docs/frequency.md`). \"-\" is "
             "a margin without a crossover to measure it at.\n\n"
          << "| gains | loop | GM | PM [deg] | delay margin [us] | Ms | Mt | bandwidth [rad/s] | overshoot [%] | "
             "settling [ms] |\n|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& r : rows_f_)
            f << fmt("| %s | %s | ", r.name.c_str(), r.loop.c_str()) << margin_cell(r.has_gain_margin, r.gain_margin, "%.3g")
              << " | " << margin_cell(r.has_phase_margin, r.phase_margin, "%.1f") << " | "
              << margin_cell(r.has_phase_margin, 1e6 * r.delay_margin, "%.3g")
              << fmt(" | %.3g | %.3g | ", r.ms, r.mt)
              << (std::isfinite(r.bandwidth) ? fmt("%.3g", r.bandwidth) : std::string("-")) << fmt(" | %.1f | ", r.overshoot)
              << (std::isfinite(r.settling_time) ? fmt("%.3g", 1e3 * r.settling_time) : std::string("not settled"))
              << " |\n";
        f << "\n![Bode plot of the tuned loop](fig_bode.png)\n\n"
          << "![Nyquist plot of the tuned loop](fig_nyquist.png)\n\n"
          << "### Robust tuning: the ISE against Ms\n\n"
          << "The ISE alone rewards fragile gains. Scenario B tuned again (Nelder-Mead, same start and bounds) "
             "under `max_sensitivity{.ms = limit, .dt}`, a stable sampled loop whose peak of |S| is at most the "
             "limit, checked afresh on each result; the last row is stage 4's gains (stability only). Garpinger, "
             "Hagglund & Astrom (IFAC 2012) tune PID this way, a cost under a constraint on Ms.\n\n"
          << "| Ms limit | kp | ki | kd | ISE [m^2 s] | Ms | PM [deg] | overshoot [%] | settling [ms] |\n"
          << "|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& r : rows_r_)
            f << (std::isfinite(r.limit) ? fmt("| %.1f ", r.limit) : std::string("| none "))
              << fmt("| %.5g | %.5g | %.5g | %.4e | %.3g | %.1f | %.1f | ", r.kp, r.ki, r.kd, r.cost, r.ms,
                     r.phase_margin, r.overshoot)
              << (std::isfinite(r.settling_time) ? fmt("%.3g", 1e3 * r.settling_time) : std::string("not settled"))
              << " |\n";
        f << "\n![ISE against Ms](fig_ms_tradeoff.png)\n";
    }

    void write_tracking(std::ostream& f) const {
        f << "## 5. Tracking\n\nThe scenario B loop with its tuned gains on the paper's references, beside the "
             "actuator driven open loop (reference times T, no feedback).\n\n"
          << "| reference | ISE closed [m^2 s] | ISE open [m^2 s] | error RMS closed [nm] | open [nm] | drive on a rail [%] |\n"
          << "|---|---|---|---|---|---|\n";
        for (const auto& r : rows_t_)
            f << fmt("| %s | %.4e | %.4e | %.1f | %.1f | %.1f |\n", r.name.c_str(), r.ise_closed, r.ise_open,
                     1e9 * r.rms_closed, 1e9 * r.rms_open, r.rail_percent);
        f << "\nThe rising edges are fast; the falling edges are not, and no gain changes that: the drive cannot go "
             "below 0 V, so after each fall the actuator relaxes on its own slow pole (-344 rad/s, 2.9 ms). The "
             "paper's continuous simulation, without the drive limit, does not show this.\n\n";
        for (const auto& r : rows_t_) {
            if (r.name == "pwm")
                f << "![Fig. 12: PWM tracking](fig12_pwm_tracking.png)\n\n![Fig. 14: tracking error](fig14_pwm_error.png)\n\n";
            else
                f << "![Fig. 13: duty-cycle PWM tracking](fig13_duty_pwm_tracking.png)\n\n";
        }
    }

    // Each markdown image line "![caption](file)" whose file is not in the
    // folder becomes a line saying so.
    std::string resolve_figures(const std::string& text, int& figures, int& missing) const {
        std::istringstream in(text);
        std::string out, line;
        while (std::getline(in, line)) {
            const auto open = line.find("](");
            if (line.rfind("![", 0) == 0 && open != std::string::npos && line.back() == ')') {
                ++figures;
                const std::string file = line.substr(open + 2, line.size() - open - 3);
                if (!std::filesystem::exists(folder_ / file)) {
                    ++missing;
                    line = "*Figure not drawn: " + line.substr(2, open - 2) + " (`" + file + "`).*";
                }
            }
            out += line + "\n";
        }
        return out;
    }

    std::filesystem::path folder_;
    std::string section_[2];
    std::vector<tuning_row> rows_a_, rows_b_;
    std::vector<tracking_row> rows_t_;
    std::vector<compensation_row> rows_c_;
    std::vector<frequency_row> rows_f_;
    std::vector<robust_row> rows_r_;
    double horizon_a_ = 0, dt_b_ = 0, tf_b_ = 0, fit_pi_ = 0;
    bool any_sampled_stable_ = false;
    int missing_figures_ = 0;
};

}  // namespace paper
