// The paper's identification experiment (Sung, Lee & Lee, Fig. 6-8, Table 1),
// redone with sloop: a 90 V, 100 Hz triangle drives the Table 1 plant through
// a Prandtl-Ishlinskii hysteresis (sloop/hysteresis), the displacement is
// measured at 1 MHz with sensor noise, and a second-order model is identified
// by N4SID and MOESP, refined by the simulation-error fit (BFGS, dual-number gradients)
// and converted to continuous time to be set beside Table 1. Then the same
// workflow on the real data sets shipped in data/.
//
// Usage: sloop_paper_identification [output.csv] [--data DIR]   (default identification_paper.csv)
// Plot:  python3 examples/plots/identification_paper.py output.csv docs/figures

#include <sloop/hysteresis/prandtl_ishlinskii.hpp>
#include <sloop/ident/convert.hpp>
#include <sloop/ident/fit.hpp>
#include <sloop/ident/moesp.hpp>
#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/order.hpp>
#include <sloop/ident/refine.hpp>
#include <sloop/ident/validation.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/discretize.hpp>

#include "common/data_files.hpp"
#include "common/experiment.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

using namespace sloop;

namespace {

using plant2 = state_space<double, 2, 1, 1>;
using paper::describe;
using summary = paper::model_summary;

// A NaN fit marks a row without one (the paper's own Table 1): printed as "-".
void print_row(const char* name, const summary& s, double fit) {
    char fit_text[32] = "-";
    if (std::isfinite(fit)) std::snprintf(fit_text, sizeof fit_text, "%.2f", fit);
    std::printf("%-28s %10.1f %12.1f %10.1f %12.4e %9.3g %11.3f %9s\n", name, s.p1.real(), s.p2.real(), s.zero,
                s.dc_gain, s.form.A(1, 0), s.form.A(1, 1), fit_text);
    std::printf("%-28s   A = [0 1; %.5g %.5g], B = [%.5g; %.5g], C = [%.3g %.3g]%s\n", "", s.form.A(1, 0),
                s.form.A(1, 1), s.form.B(0), s.form.B(1), s.form.C(0), s.form.C(1),
                s.p1.imag() != 0.0 ? "  (complex pair)" : "");
}

// d2c can fail honestly (a real discrete pole at z <= 0 has no continuous
// ZOH counterpart): then the discrete poles are printed instead.
void print_discrete(const char* name, const discrete_state_space<double, 2, 1, 1>& d, double fit) {
    try {
        print_row(name, describe(d2c(d)), fit);
    } catch (const std::domain_error& e) {
        Eigen::EigenSolver<matrix<double, 2, 2>> es(d.A, false);
        std::printf("%-28s discrete poles %.5g%+.5gi, %.5g%+.5gi; fit %.2f %%\n%-28s   %s\n", name,
                    es.eigenvalues()(0).real(), es.eigenvalues()(0).imag(), es.eigenvalues()(1).real(),
                    es.eigenvalues()(1).imag(), fit, "", e.what());
    }
}

void header() {
    std::printf("%-28s %10s %12s %10s %12s %9s %11s %9s\n", "model", "pole1", "pole2", "zero", "DC gain",
                "A21", "A22", "fit %");
    std::printf("%-28s %10s %12s %10s %12s %9s %11s %9s\n", "", "[rad/s]", "[rad/s]", "[rad/s]", "[m/V]", "", "", "");
}

void real_data(const std::string& dir, const std::string& rel, int nu) {
    const std::string path = paper::require_data_file(dir, rel, "sloop_paper_identification");
    const table t = read_csv(path);
    std::vector<std::string> in, out;
    for (std::size_t j = 0; j < t.names.size(); ++j) (static_cast<int>(j) < nu ? in : out).push_back(t.names[j]);
    const identification_data d = read_identification_data(path, in, out);
    auto report = [&](const char* what, const auto& model, const auto& x0) {
        const Eigen::VectorXd f = goodness_of_fit_per_output(d.y, simulate_output(model, x0, d.u));
        const residual_analysis r = analyze_residuals(model, x0, d.u, d.y);
        std::printf("  %-22s fit %s %%  residual white: %s, independent of input: %s\n", what,
                    [&] { std::string s; for (Eigen::Index j = 0; j < f.size(); ++j) s += std::to_string(f(j)).substr(0, 6) + " "; return s; }().c_str(),
                    r.white ? "yes" : "no", r.independent ? "yes" : "no");
    };
    std::printf("%s (%ld samples)\n", rel.c_str(), static_cast<long>(d.samples()));
    if (nu == 1) {
        const int i = rel.find("ib01") != std::string::npos ? 15 : 0;
        const auto id = n4sid<4>(d, {.block_rows = i, .feedthrough = true});
        std::printf("  order suggested by the singular values: %d\n", suggest_order(id.singular_values, 10));
        report(("n4sid order 4 (" + std::string(to_string(id.weighting)) + ")").c_str(), id.model, id.x0);
        const auto plain = n4sid<4>(d, {.block_rows = i, .feedthrough = true, .weighting = subspace_weighting::none});
        report("n4sid order 4 (none)", plain.model, plain.x0);
        const auto mo = moesp<4>(d, {.block_rows = i, .feedthrough = true});
        report("moesp order 4", mo.model, mo.x0);
        const auto rf = refine(id, d.u, d.y);
        report("n4sid + refine", rf.model, rf.x0);
    } else {
        const auto id = n4sid<8, 2, 2>(d, {.feedthrough = true});
        std::printf("  order suggested by the singular values: %d\n", suggest_order(id.singular_values, 12));
        report(("n4sid order 8 (" + std::string(to_string(id.weighting)) + ")").c_str(), id.model, id.x0);
        const auto plain = n4sid<8, 2, 2>(d, {.feedthrough = true, .weighting = subspace_weighting::none});
        report("n4sid order 8 (none)", plain.model, plain.x0);
        const auto mo = moesp<8, 2, 2>(d, {.feedthrough = true});
        report("moesp order 8", mo.model, mo.x0);
    }
}

}  // namespace

int main(int argc, char** argv) {
    const std::string csv = argc > 1 && std::string(argv[1]) != "--data" ? argv[1] : "identification_paper.csv";
    const std::string data = paper::data_dir(argc, argv);
    const double dt = 1e-6;  // 1 MHz: the fast pole -56674 rad/s moves z by 5.5% per sample
    const paper::experiment_record rec = paper::triangle_experiment(dt, 3);
    const int n = static_cast<int>(rec.voltage.size());  // three periods of the 100 Hz triangle
    const Eigen::VectorXd& u = rec.voltage;
    const Eigen::VectorXd& y = rec.measured;
    const Eigen::VectorXd& y_lin = rec.linear_measured;
    const Eigen::VectorXd& y_clean = rec.noise_free;

    std::printf("Paper experiment: 90 V 100 Hz triangle, Table 1 plant, 1 MHz, 2 nm noise, %d samples\n\n", n);
    header();
    print_row("Table 1 (paper)", describe(paper::plant()), std::numeric_limits<double>::quiet_NaN());

    // Without hysteresis first: the method must give Table 1 back.
    // 30 block rows span 30 us, about two time constants of the fast pole.
    const subspace_options opt{.block_rows = 30, .dt = dt};
    const auto lin = n4sid<2>(u, y_lin, opt);
    print_discrete("n4sid, linear plant", lin.model, goodness_of_fit(lin, u, y_lin));
    subspace_options plain_opt = opt;
    plain_opt.weighting = subspace_weighting::none;
    const auto lin_plain = n4sid<2>(u, y_lin, plain_opt);
    print_discrete("n4sid (none), linear plant", lin_plain.model, goodness_of_fit(lin_plain, u, y_lin));
    const auto lin_mo = moesp<2>(u, y_lin, opt);
    print_discrete("moesp, linear plant", lin_mo.model, goodness_of_fit(lin_mo, u, y_lin));
    const auto lin_rf = refine(lin_mo, u, y_lin);
    print_discrete("moesp + refine, linear", lin_rf.model, goodness_of_fit(lin_rf.model, lin_rf.x0, u, y_lin));

    const auto id = n4sid<2>(u, y, opt);
    print_discrete("n4sid, with hysteresis", id.model, goodness_of_fit(id, u, y));
    std::printf("%-28s   n4sid kept the %s weighting (linear plant: %s)\n", "",
                std::string(to_string(id.weighting)).c_str(), std::string(to_string(lin.weighting)).c_str());
    const auto mo = moesp<2>(u, y, opt);
    print_discrete("moesp, with hysteresis", mo.model, goodness_of_fit(mo, u, y));
    const auto rf = refine(mo, u, y);
    print_discrete("moesp + refine, hysteresis", rf.model, goodness_of_fit(rf.model, rf.x0, u, y));
    std::printf("\nrefine: mean squared scaled error %.4g -> %.4g in %ld evaluations\n", rf.cost_before,
                rf.cost_after, rf.evaluations);
    const residual_analysis ra = analyze_residuals(rf.model, rf.x0, u, y);
    std::printf("residuals: white %s (%d lags outside), independent of input %s (%d outside): the hysteresis "
                "is what a linear model leaves\n\n",
                ra.white ? "yes" : "no", ra.auto_outside, ra.independent ? "yes" : "no", ra.cross_outside);

    const Eigen::VectorXd yhat = simulate_output(rf.model, rf.x0, u);
    const Eigen::VectorXd yhat_n4 = simulate_output(id.model, id.x0, u);
    std::vector<double> tc(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) tc[static_cast<std::size_t>(k)] = k * dt;
    auto col = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
    write_csv(csv, {"t_s", "voltage_V", "measured_m", "noise_free_m", "n4sid_m", "refined_m"},
              {tc, col(u), col(y), col(y_clean), col(yhat_n4), col(yhat)});
    std::printf("wrote %s\n\nReal data sets\n", csv.c_str());

    real_data(data, "slicot/ib01_example.csv", 1);
    real_data(data, "daisy/robot_arm.csv", 1);
    real_data(data, "daisy/cd_player_arm.csv", 2);
    return 0;
}
