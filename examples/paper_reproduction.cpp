// The main job: the whole method of Sung, Lee & Lee on the paper's actuator,
// end to end, with sloop. Experiment (90 V, 100 Hz triangle through a
// hysteresis) -> identification (a second-order model beside Table 1) ->
// stability (Routh-Hurwitz, stable gain intervals, sampled-data verdicts)
// -> tuning (scenario A: the continuous loop and its exact ISE; scenario B:
// the loop as it runs, sampled with a 0..180 V drive) -> PWM tracking ->
// hysteresis compensation -> the margins, Bode and Nyquist data of the
// loops. Writes CSV traces, the figures and report.md. Each stage is a
// translation unit of its own (paper_reproduction/), built in parallel.
//
//   sloop_paper_reproduction [--out report] [--rate 100000] [--reference both] [--quick]
//
// The report is built in a temporary folder beside --out and moved into
// place at the end, replacing an earlier report whole; an interrupted run
// (Ctrl-C, SIGTERM) or a failed one leaves no report. Exit codes: 0 done,
// 1 a stage failed, 2 a bad option or an unusable --out (one line on
// stderr), the plotting script's status when it failed, and death by the
// signal that interrupted the run.

#include "paper_reproduction/stages.hpp"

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
    paper::report_writer rep(stage.path());
    paper::stage_log log(paper::stage_count);
    paper::stage_context c{opt, stage.path(), rep, log, 1.0 / opt.rate};
    std::printf("sloop paper reproduction -> %s (scenario B at %.0f kHz%s)\n", stage.destination().string().c_str(),
                opt.rate / 1e3, opt.quick ? ", quick" : "");
    paper::experiment_and_identification(c);
    paper::stability(c);
    const paper::tuned_gains tuned = paper::tuning(c);
    paper::tracking(c, tuned);
    paper::compensation(c);
    paper::frequency(c, tuned);
    const fs::path out = stage.path();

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
