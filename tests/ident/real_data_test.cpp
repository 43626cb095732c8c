// Identification of the real data sets in ../shared/data, with the fit set
// beside Octave's n4sid (control 3.4.0, SLICOT IB01AD/BD/CD) on the same data
// and the same order and block rows, measured by benchmarks/peers/run_peers.py
// (part c, benchmarks/peers/octave_peers.m).

#include <catch2/catch.hpp>

#include <sloop/ident/fit.hpp>
#include <sloop/ident/moesp.hpp>
#include <sloop/ident/n4sid.hpp>
#include <sloop/ident/order.hpp>

#include <algorithm>
#include <filesystem>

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
    const id_data d = read_id_data(at("slicot/ib01_example.csv"), {"u"}, {"y"});
    const Eigen::VectorXd u = d.u.col(0), y = d.y.col(0);
    const auto id = n4sid<4>(u, y, {.block_rows = 15, .feedthrough = true});
    const auto mo = moesp<4>(u, y, {.block_rows = 15, .feedthrough = true});
    const double fit = fit_percent(id, u, y), fit_mo = fit_percent(mo, u, y);
    WARN("ib01: sloop n4sid fit " << fit << " %, moesp " << fit_mo << " % (Octave n4sid 84.317, moesp 77.676)");
    // the reference run finds order 4: the helper agrees (MOESP singular values, 15 block rows)
    CHECK(suggest_order(subspace_singular_values(u, y, {.block_rows = 15}), 10) == 4);
    CHECK(fit > 84.317 - 0.5);
    CHECK(fit_mo > 77.676 - 0.5);
}

TEST_CASE("DaISy robot arm, order 4", "[ident][real]") {
    if (!have("daisy/robot_arm.csv")) return;
    const id_data d = read_id_data(at("daisy/robot_arm.csv"), {"u"}, {"y"});
    const auto id = n4sid<4>(d.u, d.y, {.feedthrough = true});
    const auto mo = moesp<4>(d.u, d.y, {.feedthrough = true});
    const double fit = fit_percent(id, d.u, d.y), fit_mo = fit_percent(mo, d.u, d.y);
    WARN("robot arm: sloop n4sid fit " << fit << " %, moesp " << fit_mo << " % (Octave n4sid 94.570, moesp -16.19)");
    CHECK(fit_mo > 94.570 - 0.5);
    CHECK(fit > 94.570 - 0.5);
    // The automatic weighting keeps the best of the three: its fit is the
    // largest of the fits each weighting gets alone.
    double best = -1e300;
    for (auto w : {subspace_weighting::none, subspace_weighting::moesp, subspace_weighting::cva}) {
        const auto one = n4sid<4>(d.u, d.y, {.feedthrough = true, .weighting = w});
        CHECK(one.weighting == w);
        best = std::max(best, fit_percent(one, d.u, d.y));
        // the unweighted 1994 projection is the weak one here (79 %)
        if (w == subspace_weighting::none) CHECK(fit_percent(one, d.u, d.y) > 78.0);
    }
    CHECK(id.weighting != subspace_weighting::automatic);
    CHECK(fit == Approx(best).epsilon(1e-12));
}

TEST_CASE("DaISy CD player arm, two inputs and two outputs, order 8", "[ident][real][mimo]") {
    if (!have("daisy/cd_player_arm.csv")) return;
    const id_data d = read_id_data(at("daisy/cd_player_arm.csv"), {"u1", "u2"}, {"y1", "y2"});
    const auto id = n4sid<8, 2, 2>(d, {.feedthrough = true});
    const auto fit = fit_percent(id, d.u, d.y);
    const auto mo = moesp<8, 2, 2>(d, {.feedthrough = true});
    const auto fit_mo = fit_percent(mo, d.u, d.y);
    WARN("cd player: sloop n4sid fit " << fit.transpose() << " %, moesp " << fit_mo.transpose()
                                       << " % (Octave n4sid 30.92 60.85)");
    CHECK(fit(0) > 30.924 - 0.5);
    CHECK(fit(1) > 60.848 - 0.5);
}
