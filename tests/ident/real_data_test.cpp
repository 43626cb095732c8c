// Identification of the real data sets in ../shared/data, with the fit set
// beside Octave's n4sid (control 3.4.0, SLICOT IB01AD/BD/CD) on the same data
// and the same order and block rows, measured by benchmarks/peers/run_peers.py
// (part c, benchmarks/peers/octave_peers.m).

#include <catch2/catch.hpp>

#include <sloop/ident/fit.hpp>
#include <sloop/ident/moesp.hpp>
#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/order.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace ident_real_data_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
bool have(const std::string& rel) {
    if (std::filesystem::exists(std::string(SLOOP_DATA_DIR) + "/" + rel)) return true;
    WARN("SKIPPED: " << rel << " not found under " << SLOOP_DATA_DIR);
    return false;
}
std::string at(const std::string& rel) { return std::string(SLOOP_DATA_DIR) + "/" + rel; }
}  // namespace

TEST_CASE("SLICOT IB01AD example: order 4 with 15 block rows", "[ident][real]") {
    if (!have("slicot/ib01_example.csv")) return;
    const identification_data d = read_identification_data(at("slicot/ib01_example.csv"), {"u"}, {"y"});
    const Eigen::VectorXd u = d.u.col(0), y = d.y.col(0);
    const auto id = n4sid<4>(u, y, {.block_rows = 15, .feedthrough = true});
    const auto mo = moesp<4>(u, y, {.block_rows = 15, .feedthrough = true});
    const double fit = goodness_of_fit(id, u, y), fit_mo = goodness_of_fit(mo, u, y);
    WARN("ib01: sloop n4sid fit " << fit << " %, moesp " << fit_mo << " % (Octave n4sid 84.317, moesp 77.676)");
    // the reference run finds order 4: the helper agrees (MOESP singular values, 15 block rows)
    CHECK(suggest_order(subspace_singular_values(u, y, {.block_rows = 15}), 10) == 4);
    CHECK(fit > 84.317 - 0.5);
    CHECK(fit_mo > 77.676 - 0.5);
}

TEST_CASE("DaISy robot arm, order 4", "[ident][real]") {
    if (!have("daisy/robot_arm.csv")) return;
    const identification_data d = read_identification_data(at("daisy/robot_arm.csv"), {"u"}, {"y"});
    const auto id = n4sid<4>(d.u, d.y, {.feedthrough = true});
    const auto mo = moesp<4>(d.u, d.y, {.feedthrough = true});
    const double fit = goodness_of_fit(id, d.u, d.y), fit_mo = goodness_of_fit(mo, d.u, d.y);
    WARN("robot arm: sloop n4sid fit " << fit << " %, moesp " << fit_mo << " % (Octave n4sid 94.570, moesp -16.19)");
    CHECK(fit_mo > 94.570 - 0.5);
    CHECK(fit > 94.570 - 0.5);
    // The automatic weighting keeps the best of the three: its fit is the
    // largest of the fits each weighting gets alone.
    double best = -1e300;
    for (auto w : {subspace_weighting::none, subspace_weighting::moesp, subspace_weighting::cva}) {
        const auto one = n4sid<4>(d.u, d.y, {.feedthrough = true, .weighting = w});
        CHECK(one.weighting == w);
        best = std::max(best, goodness_of_fit(one, d.u, d.y));
        // the unweighted 1994 projection is the weak one here (79 %)
        if (w == subspace_weighting::none) CHECK(goodness_of_fit(one, d.u, d.y) > 78.0);
    }
    CHECK(id.weighting != subspace_weighting::automatic);
    CHECK(fit == Approx(best).epsilon(1e-12));
}

TEST_CASE("DaISy CD player arm, two inputs and two outputs, order 8", "[ident][real][mimo]") {
    if (!have("daisy/cd_player_arm.csv")) return;
    const identification_data d = read_identification_data(at("daisy/cd_player_arm.csv"), {"u1", "u2"}, {"y1", "y2"});
    const auto id = n4sid<8, 2, 2>(d, {.feedthrough = true});
    const auto fit = goodness_of_fit(id, d.u, d.y);
    const auto mo = moesp<8, 2, 2>(d, {.feedthrough = true});
    const auto fit_mo = goodness_of_fit(mo, d.u, d.y);
    WARN("cd player: sloop n4sid fit " << fit.transpose() << " %, moesp " << fit_mo.transpose()
                                       << " % (Octave n4sid 30.92 60.85)");
    CHECK(fit(0) > 30.924 - 0.5);
    CHECK(fit(1) > 60.848 - 0.5);
}

TEST_CASE("P-885 piezo record: an unstable MOESP model is returned flagged, n4sid keeps a stable one",
          "[ident][real][unstable]") {
    // Issue 14: on the tutorial's record (voltage -> sensor, 200 Hz, the
    // operating point removed, the second half as in examples/tutorial.cpp),
    // MOESP with 3 block rows gives an A with spectral radius 1.43. The
    // former code threw "the simulated responses overflow" from the B, D, x0
    // least squares; now the model comes back with stable == false, and
    // n4sid's automatic weighting keeps the stable plain projection.
    if (!have("piezo/p885_feedforward_test.csv")) return;
    const double dt = 0.005;
    identification_data all =
        read_identification_data(at("piezo/p885_feedforward_test.csv"), {"voltage_V"}, {"sensor"}, dt);
    all.u.array() -= all.u.mean();
    all.y.array() -= all.y.mean();
    const Eigen::Index half = all.samples() / 2;
    const Eigen::Index rest = all.samples() - half;
    const identification_data val = make_identification_data(all.u.bottomRows(rest), all.y.bottomRows(rest), dt);
    const subspace_options opt{.block_rows = 3};

    const auto mo = moesp<2>(val, opt);
    const Eigen::EigenSolver<matrix<double, 2, 2>> es(mo.model.A, false);
    const double rho = es.eigenvalues().cwiseAbs().maxCoeff();
    WARN("P-885, 3 block rows: moesp spectral radius " << mo.spectral_radius << " (eigensolver " << rho
                                                       << "), B, D, x0 fitted on " << mo.fitted_samples << " samples");
    CHECK_FALSE(mo.stable);
    CHECK(mo.spectral_radius == Approx(rho).epsilon(1e-12));  // independent: Eigen's eigensolver
    CHECK(rho > 1.2);
    // fitted on the prefix over which rho^k <= 1e6: ln(1e6) / ln(1.43) = 38 samples
    CHECK(mo.fitted_samples == static_cast<Eigen::Index>(std::log(1e6) / std::log(rho)));
    CHECK(mo.fitted_samples < val.samples());
    CHECK(all_finite(mo.model.B));
    CHECK(all_finite(mo.x0));
    // its simulation diverges over the record: the fit says so, without NaN
    const double fit_mo = goodness_of_fit(mo, val.u, val.y);
    CHECK(fit_mo == -std::numeric_limits<double>::infinity());
    // n4sid with MOESP's weight is the same unstable model ...
    const auto n4_moesp = n4sid<2>(val, {.block_rows = 3, .weighting = subspace_weighting::moesp});
    CHECK_FALSE(n4_moesp.stable);
    CHECK((n4_moesp.model.A - mo.model.A).cwiseAbs().maxCoeff() == 0.0);
    // ... and the automatic choice passes over it (and CVA's, also unstable)
    // for the stable plain projection: fit 96.07 % measured.
    const auto n4 = n4sid<2>(val, opt);
    const double fit = goodness_of_fit(n4, val.u, val.y);
    WARN("P-885, 3 block rows: n4sid (" << to_string(n4.weighting) << ") fit " << fit << " %, spectral radius "
                                        << n4.spectral_radius);
    CHECK(n4.stable);
    CHECK(n4.weighting == subspace_weighting::none);
    CHECK(n4.fitted_samples == val.samples());
    CHECK(fit > 95.0);
}
}  // namespace ident_real_data_test
