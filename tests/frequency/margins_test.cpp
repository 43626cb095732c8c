// Margins, sensitivity peaks and bandwidth against closed forms (k/(s+1)^3,
// first-order plant with PI, type-1 second order), a loop with three gain
// crossovers found from its own polynomial, a brute-force scan for Ms, the
// sampled margins converging to the continuous ones, and seeded random loops
// checked against direct evaluation and the classical Ms bounds.
#include <sloop/frequency/margins.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/loop/small_signal.hpp>

#include "paper_fixture.hpp"
#include "frequency_loops.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

namespace frequency_margins_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using cd = std::complex<double>;

using namespace frequency_test;

namespace {

constexpr double deg = 180.0 / std::numbers::pi;

}  // namespace

TEST_CASE("k/(s+1)^3: GM = 8/k at sqrt(3), PM and delay margin in closed form", "[frequency]") {
    for (double k : {0.5, 2.0, 5.0, 12.0}) {
        const auto m = margins(loop_of(triple_lag(), make(k)));
        REQUIRE(m.has_gain_margin);
        REQUIRE(m.gain_margins.size() == 1);
        CHECK(m.gain_margin == Approx(8.0 / k).epsilon(1e-13));
        CHECK(m.phase_crossover == Approx(std::sqrt(3.0)).epsilon(1e-13));
        if (k > 1.0) {
            const double wgc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1.0);
            const double pm = 180.0 - 3.0 * std::atan(wgc) * deg;
            REQUIRE(m.has_phase_margin);
            REQUIRE(m.phase_margins.size() == 1);
            CHECK(m.gain_crossover == Approx(wgc).epsilon(1e-13));
            CHECK(m.phase_margin == Approx(pm).epsilon(1e-12));
            // k = 12 > 8 is unstable: the margins are still those of the
            // crossovers (GM < 1, PM < 0), as MATLAB reports them; the delay
            // margin then is the lag that wraps once around to -180 degrees.
            const double lag = pm < 0.0 ? pm + 360.0 : pm;
            CHECK(m.delay_margin == Approx(lag / deg / wgc).epsilon(1e-12));
            CHECK((k > 8.0) == (m.gain_margin < 1.0));
            CHECK((k > 8.0) == (m.phase_margin < 0.0));
        } else {
            // |L| <= k < 1 everywhere: no gain crossover.
            CHECK_FALSE(m.has_phase_margin);
            CHECK(m.phase_margin == std::numeric_limits<double>::infinity());
            CHECK(m.gain_crossover == std::numeric_limits<double>::infinity());
            CHECK_FALSE(m.has_delay_margin);
            CHECK(m.phase_margins.empty());
        }
    }
}

TEST_CASE("first-order plant b/(s+a) with PI: phase margin in closed form, no gain margin", "[frequency]") {
    const double a = 3.0, b = 2.0;
    state_space<double, 1, 1, 1> p;
    p.A << -a;
    p.B << b;
    p.C << 1.0;
    for (const auto& g : {std::pair{1.0, 4.0}, std::pair{0.2, 30.0}, std::pair{10.0, 1.0}}) {
        const double kp = g.first, ki = g.second;
        const auto m = margins(loop_of(p, make(kp, ki)));
        // |L|^2 = 1: w^4 + (a^2 - b^2 kp^2) w^2 - b^2 ki^2 = 0.
        const double q = a * a - b * b * kp * kp;
        const double w2 = 0.5 * (-q + std::sqrt(q * q + 4.0 * b * b * ki * ki));
        const double w = std::sqrt(w2);
        const double pm = 180.0 + (std::atan2(kp * w, ki) - std::numbers::pi / 2 - std::atan(w / a)) * deg;
        REQUIRE(m.phase_margins.size() == 1);
        CHECK(m.gain_crossover == Approx(w).epsilon(1e-13));
        CHECK(m.phase_margin == Approx(pm).epsilon(1e-12));
        CHECK_FALSE(m.has_gain_margin);
        CHECK(m.gain_margin == std::numeric_limits<double>::infinity());
        CHECK(m.phase_crossover == std::numeric_limits<double>::infinity());
    }
}

TEST_CASE("type-1 second order kp/(s(s+a)): margins, Mt, bandwidth in closed form", "[frequency]") {
    const double a = 2.0;
    state_space<double, 2, 1, 1> p;  // an integrator in the plant
    p.A << 0, 1, 0, -a;
    p.B << 0, 1;
    p.C << 1, 0;
    for (double zeta : {0.15, 0.3, 0.5}) {
        // T = wn^2/(s^2 + 2 zeta wn s + wn^2) with 2 zeta wn = a, wn^2 = kp.
        const double wn = a / (2.0 * zeta), kp = wn * wn;
        const auto l = loop_of(p, make(kp));
        const auto m = margins(l);
        const double wgc = std::sqrt(0.5 * (-a * a + std::sqrt(a * a * a * a + 4.0 * kp * kp)));
        CHECK(m.gain_crossover == Approx(wgc).epsilon(1e-13));
        CHECK(m.phase_margin == Approx(90.0 - std::atan(wgc / a) * deg).epsilon(1e-12));
        CHECK_FALSE(m.has_gain_margin);
        const auto pk = sensitivity_peaks(l);
        CHECK(pk.mt == Approx(1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta))).epsilon(1e-13));
        CHECK(pk.mt_frequency == Approx(wn * std::sqrt(1.0 - 2.0 * zeta * zeta)).epsilon(1e-7));
        // -3 dB of T (MATLAB's level 10^(-3/20)): x^2 = 1 - 2 z^2 + sqrt((1 - 2 z^2)^2 - 1 + 1/g^2).
        const double g = std::pow(10.0, -3.0 / 20.0), c = 1.0 - 2.0 * zeta * zeta;
        const double x2 = c + std::sqrt(c * c - 1.0 + 1.0 / (g * g));
        CHECK(bandwidth(l) == Approx(wn * std::sqrt(x2)).epsilon(1e-13));
    }
}

TEST_CASE("a lightly damped resonance gives three gain crossovers, all found", "[frequency]") {
    // P = 1/(s+1) * wn^2/(s^2 + 2 zeta wn s + wn^2), kp = 10: |L| falls through
    // 1 near w = 10, rises above it on the resonance at wn = 100, falls again.
    const double wn = 100.0, zeta = 0.005, kp = 10.0;
    state_space<double, 3, 1, 1> p;
    p.A << -1, 0, 0, 0, 0, 1, wn * wn, -wn * wn, -2 * zeta * wn;
    p.B << 1, 0, 0;
    p.C << 0, 1, 0;
    const auto l = loop_of(p, make(kp));
    const auto m = margins(l);
    // The crossovers are the positive roots x = w^2 of
    // (1 + x)((wn^2 - x)^2 + 4 zeta^2 wn^2 x) - kp^2 wn^4, found here by
    // bisection in long double on brackets read off a fine scan.
    const auto f = [&](long double x) {
        return (1 + x) * ((wn * wn - x) * (wn * wn - x) + 4.0L * zeta * zeta * wn * wn * x) - kp * kp * wn * wn * wn * wn;
    };
    std::vector<double> roots;
    long double prev = 1.0L, fp = f(prev);
    for (long double x = 1.0L; x < 1e6L; x *= 1.0001L) {
        const long double fx = f(x);
        if ((fx > 0) != (fp > 0)) {
            long double lo = prev, hi = x;
            for (int i = 0; i < 200; ++i) {
                const long double mid = 0.5L * (lo + hi);
                ((f(mid) > 0) == (f(lo) > 0) ? lo : hi) = mid;
            }
            roots.push_back(static_cast<double>(std::sqrt(0.5L * (lo + hi))));
        }
        prev = x;
        fp = fx;
    }
    REQUIRE(roots.size() == 3);
    REQUIRE(m.phase_margins.size() == 3);
    for (int i = 0; i < 3; ++i) {
        CHECK(m.phase_margins[i].frequency == Approx(roots[i]).epsilon(1e-12));
        const cd s(0, roots[i]);
        const cd lw = kp / (s + 1.0) * wn * wn / (s * s + 2 * zeta * wn * s + wn * wn);
        double pm = 180.0 + std::arg(lw) * deg;
        if (pm > 180.0) pm -= 360.0;
        CHECK(m.phase_margins[i].margin == Approx(pm).margin(1e-9));
    }
    // "The" phase margin is the one nearest 0 degrees, as MATLAB's margin picks it.
    double best = m.phase_margins[0].margin;
    for (const auto& c : m.phase_margins)
        if (std::abs(c.margin) < std::abs(best)) best = c.margin;
    CHECK(m.phase_margin == best);
    for (const auto& c : m.gain_margins) {
        const cd lw = loop_transfer(l, c.frequency);
        CHECK(std::abs(std::abs(std::arg(lw)) * deg - 180.0) < 1e-9);
        CHECK(c.margin == Approx(1.0 / std::abs(lw)).epsilon(1e-15));
    }
    CHECK(m.gain_margins.size() >= 1);
}

TEST_CASE("Ms of k/(s+1)^3 against a brute-force scan; peaks are maxima", "[frequency]") {
    for (double k : {1.0, 4.0, 7.0}) {
        const auto l = loop_of(triple_lag(), make(k));
        const auto pk = sensitivity_peaks(l);
        // Scan |1 + L| on 2e6 points over [1e-2, 1e2], then parabola-free
        // ternary refinement around the best point: a different search.
        double best = 0.0, wb = 0.0;
        const int n = 2000000;
        for (int i = 0; i <= n; ++i) {
            const double w = std::pow(10.0, -2.0 + 4.0 * i / n);
            const double v = 1.0 / std::abs(1.0 + k / std::pow(cd(0, w) + 1.0, 3));
            if (v > best) {
                best = v;
                wb = w;
            }
        }
        CHECK(pk.ms == Approx(best).epsilon(1e-9));
        CHECK(pk.ms >= best * (1.0 - 1e-15));
        CHECK(pk.ms_frequency == Approx(wb).epsilon(1e-4));
    }
}

TEST_CASE("the sampled margins converge to the continuous ones as dt shrinks", "[frequency]") {
    const auto l = loop_of(triple_lag(), make(2.0, 0.5));
    const auto mc = margins(l);
    const auto pc = sensitivity_peaks(l);
    double prev_gm = 1.0, prev_pm = 1.0, prev_ms = 1.0;
    for (double dt : {1e-2, 1e-3, 1e-4, 1e-5}) {
        const auto md = margins(l, dt);
        const auto pd = sensitivity_peaks(l, dt);
        REQUIRE(md.has_gain_margin);
        REQUIRE(md.has_phase_margin);
        const double egm = std::abs(md.gain_margin / mc.gain_margin - 1.0);
        const double epm = std::abs(md.phase_margin - mc.phase_margin) / mc.phase_margin;
        const double ems = std::abs(pd.ms / pc.ms - 1.0);
        // First order in dt (the ZOH's half-sample lag): ~10x per decade.
        CHECK(egm < prev_gm / 7.0);
        CHECK(epm < prev_pm / 7.0);
        CHECK(ems < prev_ms / 7.0);
        prev_gm = egm;
        prev_pm = epm;
        prev_ms = ems;
        // The half-sample lag w dt / 2 is what the phase margin loses, to first order.
        CHECK(md.phase_margin == Approx(mc.phase_margin - mc.gain_crossover * dt / 2.0 * deg).epsilon(20.0 * dt));
    }
    CHECK(prev_gm < 1e-4);
    CHECK(prev_pm < 1e-4);
}

TEST_CASE("the paper's loop: crossovers satisfy |L| = 1 and arg L = -180 on the stiff plant", "[frequency]") {
    const auto plant = sloop_test::paper_plant();
    for (const auto& c : {sloop_test::table2_pi(), sloop_test::table2_pi(2.4951e-5, 1e-6), make(2.0, 8.0, 5e-5, 1e-6)}) {
        const auto l = loop_of(plant, c, sloop_test::converter);
        for (double dt : {0.0, 1e-5, 1e-6}) {
            const auto m = dt == 0.0 ? margins(l) : margins(l, dt);
            for (const auto& g : m.phase_margins) {
                const cd lw = dt == 0.0 ? loop_transfer(l, g.frequency) : loop_transfer(l, g.frequency, dt);
                CHECK(std::abs(std::abs(lw) - 1.0) < 1e-12);
            }
            for (const auto& g : m.gain_margins) {
                const cd lw = dt == 0.0 ? loop_transfer(l, g.frequency) : loop_transfer(l, g.frequency, dt);
                CHECK(std::abs(std::abs(std::arg(lw)) * deg - 180.0) < 1e-9);
            }
            const auto pk = dt == 0.0 ? sensitivity_peaks(l) : sensitivity_peaks(l, dt);
            CHECK(std::isfinite(pk.ms));
            // PI on a relative-degree-1 plant: the phase tends to -180 without
            // crossing it, so there may be no gain margin; never a NaN.
            CHECK_FALSE(std::isnan(m.gain_margin));
            CHECK(m.has_gain_margin == std::isfinite(m.gain_margin));
        }
    }
    // The Table 2 gains, ideal derivative: |L| -> kd * 6.173e6 * 0.00591 = 9.1e4
    // at high frequency, so |L| never falls to 1: no gain crossover at all.
    const auto ideal = margins(loop_of(plant, sloop_test::table2_pid(), sloop_test::converter));
    CHECK_FALSE(ideal.has_phase_margin);
    CHECK(ideal.phase_margin == std::numeric_limits<double>::infinity());
}

TEST_CASE("seeded random loops on stable plants: margins consistent with direct evaluation and the Ms bounds", "[frequency]") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto logu = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
    int crossovers = 0;
    double worst_mag = 0.0, worst_phase = 0.0;
    for (int trial = 0; trial < 60; ++trial) {
        // A chain of three lags with random poles, or a damped pair and a lag.
        state_space<double, 3, 1, 1> p;
        const double p1 = logu(0.1, 100.0), p2 = logu(0.1, 100.0), p3 = logu(0.1, 100.0);
        if (trial % 2 == 0) {
            p.A << -p1, 0, 0, p2, -p2, 0, 0, p3, -p3;
        } else {
            const double wn = logu(0.5, 50.0), zeta = logu(0.05, 0.9);
            p.A << -p1, 0, 0, 0, 0, 1, wn * wn, -wn * wn, -2 * zeta * wn;
        }
        p.B << p1, 0, 0;
        p.C << 0, 0, 1;
        if (trial % 2 == 1) p.C << 0, 1, 0;
        const pid<double> c = make(logu(0.3, 20.0), trial % 3 == 0 ? 0.0 : logu(0.01, 5.0), trial % 4 == 0 ? logu(1e-3, 0.1) : 0.0,
                                   trial % 4 == 0 ? 1e-3 : 0.0);
        const auto l = loop_of(p, c);
        for (double dt : {0.0, 1e-3}) {
            const auto m = dt == 0.0 ? margins(l) : margins(l, dt);
            const auto pk = dt == 0.0 ? sensitivity_peaks(l) : sensitivity_peaks(l, dt);
            const auto at = [&](double w) { return dt == 0.0 ? loop_transfer(l, w) : loop_transfer(l, w, dt); };
            for (const auto& g : m.phase_margins) {
                ++crossovers;
                const cd lw = at(g.frequency);
                worst_mag = std::max(worst_mag, std::abs(std::abs(lw) - 1.0));
                CHECK(std::abs(std::abs(lw) - 1.0) < 1e-12);
                // On |L| = 1, |1 + L| = 2 |sin(PM / 2)|.
                CHECK(std::abs(std::abs(1.0 + lw) - 2.0 * std::abs(std::sin(g.margin / deg / 2.0))) < 1e-12);
                // Ms bounds the phase margin: |PM| >= 2 asin(1 / (2 Ms)).
                CHECK(std::abs(g.margin) >= 2.0 * std::asin(1.0 / (2.0 * pk.ms)) * deg * (1.0 - 1e-9));
            }
            for (const auto& g : m.gain_margins) {
                const cd lw = at(g.frequency);
                worst_phase = std::max(worst_phase, std::abs(std::abs(std::arg(lw)) * deg - 180.0));
                CHECK(std::abs(std::abs(std::arg(lw)) * deg - 180.0) < 1e-9);
                // And the gain margin: GM >= Ms / (Ms - 1) (for GM > 1), |S| at w_pc <= Ms.
                if (g.margin > 1.0) CHECK(g.margin >= pk.ms / (pk.ms - 1.0) * (1.0 - 1e-9));
                CHECK(std::abs(1.0 / (1.0 + lw)) <= pk.ms * (1.0 + 1e-12));
            }
            // Ms is a maximum: no random frequency beats it.
            const double top = dt == 0.0 ? 1e4 : std::numbers::pi / dt;
            for (int i = 0; i < 200; ++i) {
                const double w = 1e-3 * std::pow(top / 1e-3, u(rng));
                CHECK(std::abs(1.0 / (1.0 + at(w))) <= pk.ms * (1.0 + 1e-12));
                const cd lw = at(w);
                CHECK(std::abs(lw / (1.0 + lw)) <= pk.mt * (1.0 + 1e-12));
            }
        }
    }
    INFO(crossovers << " gain crossovers; worst | |L| - 1 | " << worst_mag << ", worst |arg L + 180| " << worst_phase << " deg");
    CHECK(crossovers > 60);
}

TEST_CASE("a sampled first-order lag crosses -180 degrees exactly at pi/dt: GM = (1 + a)/(kp (1 - a))", "[frequency]") {
    // ZOH of 1/(s + 1): (1 - a)/(z - a), a = exp(-dt); at z = -1 it is
    // -(1 - a)/(1 + a), real and negative, and its phase reaches -180 only there.
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
    for (double dt : {0.1, 0.5, 2.0}) {
        const double a = std::exp(-dt), kp = 0.7;
        const auto m = margins(loop_of(p, make(kp)), dt);
        REQUIRE(m.gain_margins.size() == 1);
        CHECK(m.phase_crossover == std::numbers::pi / dt);
        CHECK(m.gain_margin == Approx((1.0 + a) / (kp * (1.0 - a))).epsilon(1e-13));
        CHECK_FALSE(m.has_phase_margin);  // abs(L) <= kp < 1
    }
}

TEST_CASE("a loop with every gain zero: no crossover, Ms = 1, no NaN", "[frequency]") {
    const auto l = loop_of(triple_lag(), make(0.0));
    const auto m = margins(l);
    CHECK_FALSE(m.has_gain_margin);
    CHECK_FALSE(m.has_phase_margin);
    CHECK_FALSE(m.has_delay_margin);
    const auto pk = sensitivity_peaks(l, 1e-3);
    CHECK(pk.ms == 1.0);
    CHECK(pk.mt == 0.0);
    CHECK(bandwidth(l) == std::numeric_limits<double>::infinity());
}

TEST_CASE("a saturating drive is analysed through small_signal_loop", "[frequency]") {
    const auto plant = sloop_test::paper_plant();
    const pid<double> c = sloop_test::table2_pi();
    const auto sat = closed_loop(step<double>{1e-6}, c,
                                 series(gain<double>{sloop_test::converter}, saturation<double>{0.0, 180.0}), plant);
    const auto lin = loop_of(plant, c, sloop_test::converter);
    const auto a = margins(small_signal_loop(sat), 1e-6);
    const auto b = margins(lin, 1e-6);
    REQUIRE(a.has_phase_margin);
    CHECK(a.phase_margin == Approx(b.phase_margin).epsilon(1e-8));
    CHECK(a.gain_margin == Approx(b.gain_margin).epsilon(1e-8));
    // the saturating loop itself is analysed by that small-signal gain
    const auto direct = margins(sat, 1e-6);
    CHECK(direct.phase_margin == a.phase_margin);
    CHECK(direct.gain_margin == a.gain_margin);
    CHECK(sensitivity_peaks(sat, 1e-6).ms == sensitivity_peaks(small_signal_loop(sat), 1e-6).ms);
}

TEST_CASE("margins: bad input names the argument", "[frequency]") {
    const auto l = loop_of(triple_lag(), make(2.0));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(margins(l, nan), Catch::Contains("margins: dt = nan"));
    CHECK_THROWS_WITH(margins(l, 0.0), Catch::Contains("margins: dt = 0"));
    CHECK_THROWS_WITH(sensitivity_peaks(l, -1.0), Catch::Contains("sensitivity_peaks: dt = -1"));
    CHECK_THROWS_WITH(bandwidth(l, std::numeric_limits<double>::infinity()), Catch::Contains("bandwidth: dt = inf"));
    const auto sat = closed_loop(step<double>{1.0}, make(2.0), series(gain<double>{1.0}, saturation<double>{-1.0, 1.0}),
                                 triple_lag());
    CHECK_THROWS_WITH(margins(sat, nan), Catch::Contains("margins: dt = nan"));
}

}  // namespace frequency_margins_test
