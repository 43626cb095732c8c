// The main job: the whole method of Sung, Lee & Lee on the paper's actuator,
// end to end, with sloop. Experiment (90 V, 100 Hz triangle through a
// hysteresis) -> identification (a second-order model beside Table 1) ->
// stability (Routh-Hurwitz, stable gain intervals, sampled-data verdicts)
// -> tuning (scenario A: the continuous loop and its exact ISE; scenario B:
// the loop as it runs, sampled with a 0..180 V drive) -> PWM tracking ->
// hysteresis compensation. Writes CSV traces, the figures and report.md.
//
//   sloop_paper_reproduction [--out report] [--rate 100000] [--reference both] [--quick]
//
// The report is built in a temporary folder beside --out and moved into
// place at the end, replacing an earlier report whole; an interrupted run
// (Ctrl-C, SIGTERM) or a failed one leaves no report. Exit codes: 0 done,
// 1 a stage failed, 2 a bad option or an unusable --out (one line on
// stderr), the plotting script's status when it failed, and death by the
// signal that interrupted the run.

#include "common/compensation.hpp"
#include "common/experiment.hpp"
#include "common/paper_system.hpp"
#include "common/progress.hpp"
#include "common/report_writer.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace sloop;
namespace fs = std::filesystem;

namespace {

using options = paper::run_options;

// A CSV file of the report; a failed write (a full disk) is an error of
// --out, exit code 2, like an unwritable folder found at the start.
void save_csv(const fs::path& folder, const std::string& name, const std::vector<std::string>& names,
          const std::vector<std::vector<double>>& columns) {
    try {
        write_csv((folder / name).string(), names, columns);
    } catch (const std::runtime_error& e) {
        throw paper::usage_error(e.what());
    }
}
template <class Trace>
void save_csv(const fs::path& folder, const std::string& name, const Trace& tr) {
    try {
        write_csv((folder / name).string(), tr);
    } catch (const std::runtime_error& e) {
        throw paper::usage_error(e.what());
    }
}

std::vector<double> col(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Scenario B's controller: the gains with a derivative filter and clamping.
pid<double> sampled_pid(double kp, double ki, double kd, double tf) {
    return pid<double>{.kp = kp, .ki = ki, .kd = kd, .tf = tf, .windup = anti_windup::clamping};
}

template <class Trace>
double rms(const Trace& tr) {
    double s = 0;
    for (const auto& e : tr.error) s += e(0) * e(0);
    return std::sqrt(s / static_cast<double>(tr.size()));
}

template <class Trace>
double rail_fraction(const Trace& tr) {
    std::size_t n = 0;
    for (const auto& v : tr.drive) n += (v(0) <= paper::v_min || v(0) >= paper::v_max);
    return 100.0 * static_cast<double>(n) / static_cast<double>(tr.size());
}

// Step response of the continuous linear loop, exact at the sample times:
// the state jumps at t = 0 (an ideal derivative's impulse) and then follows
// the closed-loop matrix, advanced by its exact discretization.
template <class Loop>
std::vector<double> continuous_step_response(const Loop& loop, double amplitude, double dt, int n) {
    const auto m = linear_closed_loop(loop);
    constexpr int N = std::remove_cvref_t<decltype(m)>::max_states;
    const state_space<double, N, 1, 1> ss{m.A, m.B, m.cy, matrix<double, 1, 1>::Constant(m.dy)};
    const auto d = zoh(ss, dt);
    vector<double, N> x = m.jump * amplitude;
    std::vector<double> y;
    for (int k = 0; k < n; ++k) {
        y.push_back((m.cy * x)(0) + m.dy * amplitude);
        x = d.A * x + d.B * amplitude;
    }
    return y;
}

// The same at the given times (any spacing), each from t = 0+ by the exact
// matrix exponential of the closed loop over that time.
template <class Loop>
std::vector<double> continuous_step_response_at(const Loop& loop, double amplitude, const std::vector<double>& times) {
    const auto m = linear_closed_loop(loop);
    constexpr int N = std::remove_cvref_t<decltype(m)>::max_states;
    const state_space<double, N, 1, 1> ss{m.A, m.B, m.cy, matrix<double, 1, 1>::Constant(m.dy)};
    const vector<double, N> x0 = m.jump * amplitude;
    std::vector<double> y;
    for (const double t : times) {
        const auto d = zoh(ss, t);
        y.push_back((m.cy * (d.A * x0 + d.B * amplitude))(0) + m.dy * amplitude);
    }
    return y;
}

// The options, checked before anything is computed: a bad value, an
// unknown flag or a stray argument is exit code 2 with one line.
int parse_options(int argc, char** argv, options& opt) {
    CLI::App app{"sloop: the paper's method end to end (Sung, Lee & Lee, piezo actuator PID control)"};
    app.add_option("--out", opt.out, "folder for report.md, figures and CSV traces (replaced whole by a rerun)")
        ->capture_default_str();
    // CLI::Range lets NaN through (NaN compares false with both ends), so
    // the rate is checked by check_options below as well.
    app.add_option("--rate", opt.rate, "sample rate of the digital loop in scenario B, Hz, 1e3 to 1e7")
        ->capture_default_str();
    app.add_option("--reference", opt.reference, "reference tracked in stage 5: pwm, duty or both")
        ->check(CLI::IsMember({"pwm", "duty", "both"}))
        ->capture_default_str();
    app.add_flag("--quick", opt.quick, "reduced sizes: shorter records, coarser maps (for tests)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help
        throw paper::usage_error(paper::one_line(e.what()) + " (see --help)");
    }
    paper::check_options(opt);
    return -1;
}

int run(const options& opt, paper::interruption& watch);

}  // namespace

int main(int argc, char** argv) {
    // First, before any thread exists: SIGINT/SIGTERM/SIGHUP go to the
    // watcher thread, which removes the unfinished report.
    auto& watch = paper::interruption::start();
    // An interrupted run ends by its signal, not with an error of its own
    // (a write into the removed folder fails while the watcher finishes).
    const auto unless_interrupted = [&](const char* note = "; no report was written") {
        if (watch.interrupted_by() != 0) watch.end_interrupted(note);
    };
    int code = 0;
    try {
        options opt;
        if (const int done = parse_options(argc, argv, opt); done >= 0) return done;
        code = run(opt, watch);
    } catch (const paper::usage_error& e) {
        unless_interrupted();
        code = paper::exit_usage;
        std::fprintf(stderr, "sloop_paper_reproduction: %s\n", paper::one_line(e.what()).c_str());
    } catch (const paper::child_failure& e) {
        unless_interrupted();
        std::fprintf(stderr, "sloop_paper_reproduction: %s; no report was written\n", paper::one_line(e.what()).c_str());
        const int sig = e.status.signal;
        if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP) paper::interruption::die_by(sig);
        code = e.status.exit_code > 0 ? e.status.exit_code : paper::exit_failure;
    } catch (const std::exception& e) {
        unless_interrupted();
        code = paper::exit_failure;
        std::fprintf(stderr, "sloop_paper_reproduction: %s\n", paper::one_line(e.what()).c_str());
    }
    unless_interrupted(code == 0 ? "; the report was complete and is in place" : "; no report was written");
    std::fflush(stdout);
    return code;
}

namespace {

int run(const options& opt, paper::interruption& watch) {
    paper::staged_folder stage(opt.out, &watch);
    const fs::path out = stage.path();
    paper::report_writer rep(out);
    paper::stage_log log(6);
    const double dt_b = 1.0 / opt.rate;
    const auto T = paper::converter;
    std::printf("sloop paper reproduction -> %s (scenario B at %.0f kHz%s)\n", stage.destination().string().c_str(),
                opt.rate / 1e3, opt.quick ? ", quick" : "");

    // ---------------------------------------------------------------- 1
    log.begin("experiment: 90 V, 100 Hz triangle into the Table 1 actuator with hysteresis, 2 nm sensor noise");
    const double dt_id = opt.quick ? 2e-6 : 1e-6;
    const auto rec = paper::triangle_experiment(dt_id, opt.quick ? 2 : 3);
    const auto n_id = rec.voltage.size();
    std::vector<double> t_id;
    for (Eigen::Index k = 0; k < n_id; ++k) t_id.push_back(static_cast<double>(k) * dt_id);
    log.done(std::to_string(n_id) + " samples at " + std::to_string(static_cast<int>(1e-3 / dt_id)) + " kHz");

    // ---------------------------------------------------------------- 2
    log.begin("identification: MOESP order 2, refined by simulation error (BFGS), converted to continuous time");
    const subspace_options sub{.block_rows = opt.quick ? 20 : 30, .dt = dt_id};
    const auto mo = moesp<2>(rec.voltage, rec.measured, sub);
    const auto rf = refine(mo, rec.voltage, rec.measured);
    const auto identified = d2c(rf.model);
    const auto id_sum = paper::describe(identified);
    const auto table1 = paper::describe(paper::plant());
    const double fit = fit_percent(rf.model, rf.x0, rec.voltage, rec.measured);
    const Eigen::VectorXd y_model = simulate_output(rf.model, rf.x0, rec.voltage);
    save_csv(out, "experiment.csv", {"t_s", "voltage_V", "measured_m", "noise_free_m", "model_m"},
             {t_id, col(rec.voltage), col(rec.measured), col(rec.noise_free), col(y_model)});
    log.done("fit " + paper::fmt("%.2f", fit) + " %, poles " + paper::fmt("%.1f", id_sum.p1.real()) + " and " +
             paper::fmt("%.0f", id_sum.p2.real()) + " rad/s (Table 1: -344.3, -56674)");
    rep.identification(table1, id_sum, fit, rf.evaluations, dt_id, n_id);

    // ---------------------------------------------------------------- 3
    log.begin("stability: Routh-Hurwitz, stable gain intervals, sampled-data verdicts, stability maps");
    const step<double> step_ref{.amplitude = 1.5e-6};
    const auto loop_c = [&](const paper::gains& g) {
        return closed_loop(step_ref, paper::controller(g, 0.0), gain<double>{T}, paper::plant());
    };
    for (const auto* g : {&paper::nominal, &paper::optimized}) {
        const auto l = loop_c(*g);
        paper::stability_row row;
        row.name = g->name;
        row.kp = g->kp, row.ki = g->ki, row.kd = g->kd;
        const auto cp = characteristic_polynomial(l);
        for (int i = 0; i <= cp.degree; ++i) row.polynomial.push_back(cp.c[static_cast<std::size_t>(i)]);
        const auto rh = routh_hurwitz(cp);
        row.stable = rh.stable;
        row.rhp = rh.rhp;
        for (int i = 0; i <= rh.degree; ++i) row.routh_first_column.push_back(rh.table[static_cast<std::size_t>(i)][0]);
        const auto poles = closed_loop_poles(l);
        for (int i = 0; i < poles.n; ++i) row.poles.push_back(poles.p[static_cast<std::size_t>(i)]);
        for (auto gp : {&pid<double>::kp, &pid<double>::ki, &pid<double>::kd}) {
            std::vector<gain_interval> iv = stable_interval(l, gp).intervals;
            row.intervals.push_back(iv);
        }
        for (double tf : {0.0, 1e-5}) {
            const auto ls = l.with_controller(paper::controller(*g, tf));
            row.sampled.push_back({tf, sampled_spectral_radius(ls, 1e-5), sampled_spectral_radius(ls, 1e-6)});
        }
        rep.stability(row);
    }
    {
        // kp-kd maps at the paper's ki, kd on a log scale (the sampled stable
        // region lives below kd ~ 1e-3 s): continuous, 100 kHz and 1 MHz.
        const int nk = opt.quick ? 21 : 81;
        std::vector<double> kp, kd;
        for (int i = 0; i < nk; ++i) kp.push_back(-5.0 + 45.0 * i / (nk - 1));
        for (int i = 0; i < nk; ++i) kd.push_back(std::pow(10.0, -8.0 + 9.0 * i / (nk - 1)));
        const auto base = loop_c(paper::optimized);
        const auto filtered = base.with_controller(paper::controller(paper::optimized, 1e-5));
        paper::progress_bar bar("stability maps", 3);
        const auto save = [&](const std::string& name, const std::vector<stability_point>& pts) {
            std::vector<double> a, b, s;
            for (const auto& p : pts) a.push_back(p.g1), b.push_back(p.g2), s.push_back(p.stable ? 1.0 : 0.0);
            save_csv(out, name, {"kp", "kd", "stable"}, {a, b, s});
        };
        save("stability_continuous.csv", stability_map(base, &pid<double>::kp, kp, &pid<double>::kd, kd));
        bar.update(1);
        save("stability_100khz.csv", stability_map(filtered, &pid<double>::kp, kp, &pid<double>::kd, kd, 1e-5));
        bar.update(2);
        save("stability_1mhz.csv", stability_map(filtered, &pid<double>::kp, kp, &pid<double>::kd, kd, 1e-6));
        bar.finish();
    }
    log.done("both of Table 2's gain sets are stable in continuous time; see the sampled verdicts in the report");

    // ---------------------------------------------------------------- 4
    log.begin("tuning: scenario A (continuous, exact ISE) and scenario B (sampled, 0..180 V drive)");
    const auto pwm_ref = paper::pwm_reference();
    const double horizon_a = 0.02;
    const auto loop_a = closed_loop(pwm_ref, paper::controller(paper::nominal), gain<double>{T}, paper::plant());
    const Eigen::Vector3d lo_a(0.1, 1.0, 0.1), hi_a(20.0, 1e4, 5.0);  // contain Table 2's gains
    long evals_a = 0;
    const long budget_a = opt.quick ? 300 : 2000;
    paper::progress_bar bar_a("scenario A", budget_a);
    const auto exact_cost = value_only([&](const auto& l) {
        bar_a.update(++evals_a);
        return exact_ise(l, horizon_a);
    });
    const auto ta = tune(loop_a, exact_cost, nelder_mead{.max_evaluations = budget_a}, lo_a, hi_a);
    bar_a.finish();
    for (const auto* g : {&paper::nominal, &paper::optimized}) {
        const auto l = loop_a.with_controller(paper::controller(*g));
        rep.scenario_a({g->name, g->kp, g->ki, g->kd, exact_ise(l, horizon_a), exact_ise(loop_c(*g)),
                        closed_loop_poles(l).abscissa(), 0, 0.0});
    }
    {
        const auto& c = ta.controller;
        const auto l = loop_a.with_controller(c);
        const auto ls = closed_loop(step_ref, c, gain<double>{T}, paper::plant());
        rep.scenario_a({"sloop Nelder-Mead", c.kp, c.ki, c.kd, ta.cost, exact_ise(ls), closed_loop_poles(l).abscissa(),
                        ta.evaluations, ta.seconds});
    }

    const double tf_b = 5e-5;
    const horizon<double> h_b{.dt = dt_b, .duration = 0.02};
    const auto loop_b = closed_loop(pwm_ref, sampled_pid(2, 8, 5, tf_b), paper::drive(), paper::plant());
    const Eigen::Vector3d lo_b(0, 0, 0), hi_b(20, 2e4, 1e-3);
    const auto row_b = [&](const char* name, const pid<double>& c, long evals, double secs) {
        const auto l = loop_b.with_controller(c);
        const auto tr = simulate(l, h_b);
        const double radius = sampled_spectral_radius(small_signal_loop(l), dt_b);
        rep.scenario_b({name, c.kp, c.ki, c.kd, ise(l, h_b), rail_fraction(tr), radius, evals, secs});
    };
    row_b("nominal (Table 2)", sampled_pid(2, 8, 5, tf_b), 0, 0.0);
    row_b("paper-optimized (Table 2)", sampled_pid(10.3147, 6.0e3, 2.4951, tf_b), 0, 0.0);
    long evals_b = 0;
    paper::progress_bar bar_b("scenario B", opt.quick ? 400 : 1500);
    const auto sampled_cost = [&](const auto& l) {
        bar_b.update(++evals_b);
        return ise(l, h_b);
    };
    const auto tb_nm = tune(loop_b, sampled_cost, nelder_mead{}, lo_b, hi_b, {}, sampled_stability{dt_b});
    const auto tb_bf = tune(loop_b, sampled_cost, bfgs{}, lo_b, hi_b, {}, sampled_stability{dt_b});
    bar_b.finish();
    row_b("sloop Nelder-Mead", tb_nm.controller, tb_nm.evaluations, tb_nm.seconds);
    row_b("sloop BFGS (dual gradients)", tb_bf.controller, tb_bf.evaluations, tb_bf.seconds);
    const pid<double> tuned_b = tb_nm.cost <= tb_bf.cost ? tb_nm.controller : tb_bf.controller;
    rep.tuning_notes(horizon_a, dt_b, tf_b);
    log.done("scenario A ISE " + paper::fmt("%.3e", ta.cost) + " m^2 s, scenario B ISE " +
             paper::fmt("%.3e", std::min(tb_nm.cost, tb_bf.cost)) + " m^2 s in " +
             paper::fmt("%.1f", 1e3 * (tb_nm.seconds + tb_bf.seconds)) + " ms of tuning");

    // Fig. 11: step responses, continuous (Table 2 gains, scenario A) and sampled (scenario B).
    {
        const double dt_s = 2e-6;
        const int n = 2500;
        const auto yn = continuous_step_response(loop_c(paper::nominal), 1.5e-6, dt_s, n);
        const auto yo = continuous_step_response(loop_c(paper::optimized), 1.5e-6, dt_s, n);
        const auto ya = continuous_step_response(
            closed_loop(step_ref, ta.controller, gain<double>{T}, paper::plant()), 1.5e-6, dt_s, n);
        const auto tr = simulate(closed_loop(step_ref, tuned_b, paper::drive(), paper::plant()),
                                 horizon<double>{.dt = dt_b, .duration = n * dt_s});
        std::vector<double> t, yb;
        for (int k = 0; k < n; ++k) t.push_back(k * dt_s);
        for (int k = 0; k < n; ++k) {
            const auto j = std::min(tr.size() - 1, static_cast<std::size_t>(k * dt_s / dt_b));
            yb.push_back(tr.output[j](0));
        }
        save_csv(out, "step_responses.csv", {"t_s", "nominal_m", "paper_m", "sloop_a_m", "sloop_b_m"},
                 {t, yn, yo, ya, yb});
        // The error on log axes, over a horizon that shows the slowest pole of
        // each loop: the nominal gains' is near -0.3 rad/s, so the continuous
        // loops run to 20 s (exact at log-spaced times); the sampled loop's
        // slowest mode decays in about 2 ms and is simulated over 200 ms.
        std::vector<double> tl, el[3];
        const pid<double> cs[3] = {paper::controller(paper::nominal, 0.0), paper::controller(paper::optimized, 0.0),
                                   ta.controller};
        for (int k = 0; k <= 240; ++k) tl.push_back(dt_s * std::pow(10.0, k / 24.0));  // 2 us .. 20 s
        for (int i = 0; i < 3; ++i) el[i] = continuous_step_response_at(
                                        closed_loop(step_ref, cs[i], gain<double>{T}, paper::plant()), 1.5e-6, tl);
        save_csv(out, "step_errors_continuous.csv", {"t_s", "nominal_m", "paper_m", "sloop_a_m"},
                 {tl, el[0], el[1], el[2]});
        const auto trl = simulate(closed_loop(step_ref, tuned_b, paper::drive(), paper::plant()),
                                  horizon<double>{.dt = dt_b, .duration = 0.2});
        std::vector<double> tb, ybl;
        for (std::size_t j = 1; j < trl.size(); j = std::max(j + 1, static_cast<std::size_t>(j * 1.05)))
            tb.push_back(trl.time[j]), ybl.push_back(trl.output[j](0));
        save_csv(out, "step_errors_sampled.csv", {"t_s", "sloop_b_m"}, {tb, ybl});
    }

    // ---------------------------------------------------------------- 5
    log.begin("tracking: the 100 Hz 1.5 um PWM and the duty-cycle PWM, tuned loop vs open loop");
    const horizon<double> h_track{.dt = dt_b, .duration = opt.quick ? 0.02 : 0.04};
    const auto track = [&](const char* name, const pwm<double>& r) {
        const auto loop = closed_loop(r, tuned_b, paper::drive(), paper::plant());
        const auto open = closed_loop(r, paper::open_loop_command{}, paper::drive(), paper::plant());
        const auto tr = simulate(loop, h_track);
        const auto to = simulate(open, h_track);
        save_csv(out, std::string(name) + "_controlled.csv", tr);
        save_csv(out, std::string(name) + "_uncontrolled.csv", to);
        rep.tracking({name, ise(loop, h_track), ise(open, h_track), rms(tr), rms(to), rail_fraction(tr)});
    };
    if (opt.reference != "duty") track("pwm", paper::pwm_reference());
    if (opt.reference != "pwm") track("duty_pwm", paper::duty_cycle_reference());
    log.done("traces written");

    // ---------------------------------------------------------------- 6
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
        rep.compensation(fitted.fit_percent, {{"PID alone", rms(a), ise(closed_loop(biased, c, paper::drive(), plain), h)},
                                              {"PID + inverse PI", rms(b), ise(closed_loop(biased, c, paper::drive(), compensated), h)},
                                              {"no hysteresis (reference)", rms(lin), ise(closed_loop(biased, c, paper::drive(), paper::plant()), h)}});
        log.done("error RMS " + paper::fmt("%.1f", 1e9 * rms(a)) + " nm -> " + paper::fmt("%.1f", 1e9 * rms(b)) +
                 " nm with the feed-forward");
    }

    // The figures first, then report.md, which links only those drawn; a
    // plot that was interrupted or failed ends the run without a report.
    const auto drawn = paper::plot("paper_report.py", out.string());
    if (drawn.started && !drawn.ok()) throw paper::child_failure("plotting: python3 paper_report.py " + drawn.describe(), drawn);
    try {
        rep.finish(opt.rate, opt.quick);
    } catch (const std::runtime_error& e) {
        throw paper::usage_error(e.what());
    }
    stage.commit();
    std::printf("report: %s (%.1f s in all%s)\n", (stage.destination() / "report.md").string().c_str(),
                log.total_seconds(),
                rep.missing_figures() ? paper::fmt(", %d figures not drawn", rep.missing_figures()).c_str() : "");
    return 0;
}

}  // namespace
