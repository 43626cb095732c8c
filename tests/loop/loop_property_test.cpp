// Seeded property tests of the loop (issue 17, item 4): random stable and
// unstable plants, random PID gains, random step and PWM references, and
// random parameters outside their domains. ise, exact_ise and simulate
// either return a finite non-negative cost, agreeing between the exact and
// the sampled path where both apply, or +inf (with the trace's diverged
// flag), or throw the documented std::invalid_argument naming the block and
// the parameter (docs/errors.md): never NaN, never a crash, never a hang.
//
// Plants of 1, 2 and 3 live states are padded to one fixed size (3) with
// decoupled, never excited modes, so that each kernel is instantiated once.
#include <sloop/analysis/poles.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/loop/simulate.hpp>

#include <catch2/catch.hpp>

#include "roots_to_coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace loop_loop_property_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

constexpr int Nx = 3;
using plant_t = state_space<double, Nx, 1, 1>;
using rail_t = series_block<gain<double>, saturation<double>>;
using step_loop = closed_loop_t<step<double>, pid<double>, gain<double>, plant_t>;
using pwm_loop = closed_loop_t<pwm<double>, pid<double>, gain<double>, plant_t>;
using rail_loop = closed_loop_t<step<double>, pid<double>, rail_t, plant_t>;

const double k_inf = std::numeric_limits<double>::infinity();
const double k_nan = std::numeric_limits<double>::quiet_NaN();

struct generator {
    std::mt19937 gen;
    explicit generator(unsigned seed) : gen(seed) {}
    double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
    bool chance(double p) { return uniform(0.0, 1.0) < p; }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(gen); }

    // A plant with n live states in controllable canonical form: random
    // poles (real or a complex pair) of 0.5..20 rad/s, unstable with
    // probability 0.3, and now and then one fast unstable pole (200..1000
    // rad/s) that overflows any horizon. The unused states are decoupled.
    plant_t plant(int& live) {
        live = 1 + pick(3);
        std::vector<std::complex<double>> poles;
        while (static_cast<int>(poles.size()) < live) {
            const double re = (chance(0.3) ? 1.0 : -1.0) * uniform(0.5, 20.0);
            if (live - static_cast<int>(poles.size()) >= 2 && chance(0.4)) {
                const double im = uniform(0.5, 20.0);
                poles.emplace_back(re, im);
                poles.emplace_back(re, -im);
            } else {
                poles.emplace_back(re, 0.0);
            }
        }
        if (chance(0.1)) poles[0] = uniform(200.0, 1000.0);
        // Characteristic polynomial s^n + a_{n-1} s^{n-1} + ... + a_0.
        const auto c = sloop_test::coefficients_of_roots(poles);
        plant_t pl;
        for (int i = 0; i + 1 < live; ++i) pl.A(i, i + 1) = 1.0;
        for (int j = 0; j < live; ++j) pl.A(live - 1, j) = -c[static_cast<std::size_t>(live - j)].real();
        pl.B(live - 1) = 1.0;
        // Numerator b_0 + b_1 s (+ b_2 s^2): relative degree >= 1, the DC gain
        // of either sign and spread over two decades.
        for (int j = 0; j < live; ++j)
            pl.C(j) = j == 0 || chance(0.5) ? uniform(-1.0, 1.0) * std::pow(10.0, uniform(0.0, 2.0)) : 0.0;
        if (chance(0.1)) pl.D(0, 0) = uniform(-0.5, 0.5);  // a feedthrough now and then
        const double padding[] = {-1.7, -3.1};
        for (int i = live; i < Nx; ++i) pl.A(i, i) = padding[i - live];
        return pl;
    }

    pid<double> controller() {
        pid<double> c;
        c.kp = chance(0.15) ? 0.0 : uniform(-2.0, 10.0);
        c.ki = chance(0.3) ? 0.0 : uniform(0.0, 20.0);
        c.kd = chance(0.4) ? 0.0 : uniform(0.0, 1.0);
        c.filter_time = chance(0.2) ? 0.0 : uniform(0.01, 0.1);
        c.windup = static_cast<anti_windup>(pick(3));
        c.derivative = chance(0.5) ? derivative_on::error : derivative_on::measurement;
        c.tracking_time = chance(0.5) ? 0.0 : uniform(0.01, 1.0);
        return c;
    }

    step<double> step_reference() {
        return {.amplitude = uniform(-2.0, 2.0), .time = chance(0.5) ? 0.0 : uniform(0.0, 0.5),
                .offset = chance(0.5) ? 0.0 : uniform(-1.0, 1.0)};
    }

    pwm<double> pwm_reference() {
        pwm<double> r;
        r.amplitude = uniform(-2.0, 2.0);
        r.frequency = uniform(0.5, 5.0);
        r.duty = chance(0.1) ? static_cast<double>(pick(2)) : uniform(0.0, 1.0);
        r.offset = chance(0.5) ? 0.0 : uniform(-1.0, 1.0);
        if (chance(0.2)) r.duty_sequence = {uniform(0.0, 1.0), uniform(0.0, 1.0), 1.0};
        return r;
    }
};

// A cost is either finite and non-negative or +inf: never NaN, never negative.
void check_cost(double j) {
    INFO("cost " << j);
    CHECK_FALSE(std::isnan(j));
    CHECK(j >= 0.0);  // -inf included
}

// A trace holds finite samples only; diverged means it stopped early.
template <class T>
void check_trace(const T& tr, long long steps, double j) {
    bool finite = true;
    for (std::size_t k = 0; k < tr.size(); ++k)
        finite = finite && std::isfinite(tr.error[k](0)) && std::isfinite(tr.output[k](0)) &&
                 std::isfinite(tr.reference[k](0));
    CHECK(finite);
    if (tr.diverged) {
        CHECK(static_cast<long long>(tr.size()) < steps);
        CHECK(std::isinf(j));
    } else {
        CHECK(static_cast<long long>(tr.size()) == steps);
    }
    // The sampled ISE is +inf only when the loop diverged, or when e^2
    // overflowed while e itself stayed finite (|e| > 1e154).
    if (std::isinf(j) && !tr.diverged) {
        double worst = 0.0;
        for (const auto& e : tr.error) worst = std::max(worst, std::abs(e(0)));
        CHECK(worst > 1e150);
    }
}

// Dependent on R, so that the check compiles away while step has no validate().
template <class R>
void check_step_validation(const plant_t& pl) {
    if constexpr (requires(const R& r) { r.validate(); }) {
        CHECK_THROWS_AS(closed_loop(R{.time = k_nan}, pid<double>{}, pl), std::invalid_argument);
        CHECK_THROWS_AS(closed_loop(R{.amplitude = k_inf}, pid<double>{}, pl), std::invalid_argument);
    }
}

}  // namespace

TEST_CASE("random loops in their domain: finite and non-negative, or +inf; never NaN", "[loop][property]") {
    generator g(20250117);
    const double T = 2.0;
    int diverged = 0, finite = 0, exact_inf = 0;
    for (int trial = 0; trial < 240; ++trial) {
        int live = 0;
        const plant_t pl = g.plant(live);
        const pid<double> c = g.controller();
        const double k = g.chance(0.2) ? g.uniform(-3.0, 3.0) : 1.0;
        const horizon<double> h{.dt = g.chance(0.5) ? 1e-3 : 5e-3, .duration = T};
        INFO("trial " << trial << " live " << live << " kp " << c.kp << " ki " << c.ki << " kd " << c.kd << " tf "
                      << c.filter_time << " k " << k << " A\n" << pl.A << "\nC " << pl.C << " D " << pl.D);
        const auto s = closed_loop(g.step_reference(), c, gain<double>{k}, pl);
        const auto p = closed_loop(g.pwm_reference(), c, gain<double>{k}, pl);
        const auto rail = closed_loop(s.reference, c, series(gain<double>{k}, saturation<double>{-1.0, 1.0}), pl);

        const double js = ise(s, h);
        check_cost(js);
        check_cost(ise(p, h));
        const double jr = ise(rail, h);
        check_cost(jr);
        check_trace(simulate(s, h), h.steps(), js);
        check_trace(simulate(rail, h), h.steps(), jr);
        if (std::isinf(js)) ++diverged; else ++finite;

        // The exact path: ill-posed loops (an ideal derivative against a
        // feedthrough, 1 + K D = 0) are std::domain_error, as documented.
        try {
            const double je_t = exact_ise(s, T);
            const double je = exact_ise(s);
            const double jp = exact_ise(p, T);
            check_cost(je_t);
            check_cost(je);
            check_cost(jp);
            // The infinite-horizon cost bounds the finite one (up to rounding).
            if (std::isfinite(je)) CHECK(je_t <= je * (1.0 + 1e-9) + 1e-300);
            if (std::isinf(je)) ++exact_inf;
            // +inf over [0, inf) exactly when the loop is unstable or keeps a
            // steady error (no integrator in the loop and a plant of type 0);
            // a stable loop has a finite cost whenever the error settles to 0.
            const double abscissa = closed_loop_poles(s).abscissa();
            if (abscissa > 1e-6) CHECK(std::isinf(je));
        } catch (const std::domain_error& e) {
            const std::string what = e.what();
            INFO(what);
            CHECK(what.find("linear loop") != std::string::npos);
            CHECK((pl.D(0, 0) != 0.0 || c.kd != 0.0));
        }
    }
    INFO("sampled finite " << finite << " diverged " << diverged << " exact +inf " << exact_inf);
    // The generator reaches every outcome.
    CHECK(finite > 60);
    CHECK(diverged > 10);
    CHECK(exact_inf > 20);
}

TEST_CASE("exact and sampled ISE agree on stable linear loops at first order in dt", "[loop][property]") {
    // Linear loop, no rail, step reference (its step time on the sample
    // grid), filtered (or no) derivative, the continuous loop stable. The
    // sampled ISE differs from the exact one at first order in dt:
    //  - the rectangle rule over [0, T) loses about dt/2 times the square of
    //    each reference jump;
    //  - the sample-and-hold controller acts as a delay of dt/2, which moves
    //    each closed-loop pole lambda by about lambda^2 dt / 2; the ISE of a
    //    mode goes as 1 / |Re lambda|, so it moves by a fraction of about
    //    omega dt / (2 zeta), omega the fastest pole and zeta the smallest
    //    damping |Re lambda| / |lambda| of the loop.
    // Hence the check |J(dt) - J| <= 1.5 (dt (sum of squared jumps) +
    // (omega dt / zeta) J), with dt = 0.01 / omega (at most 20000 steps):
    // over 5000 seeded loops of this generator the worst ratio was 0.6, so
    // 1.5 leaves a factor 2.5. And halving dt must halve the error (0.7
    // allows for the second-order remainder, plus 4 omega dt times the scale
    // for the loops whose first-order terms happen to cancel).
    generator g(917);
    const double T = 2.0;
    int compared = 0;
    double worst_ratio = 0.0;
    for (int trial = 0; trial < 1000 && compared < 100; ++trial) {
        int live = 0;
        const plant_t pl = g.plant(live);
        pid<double> c = g.controller();
        if (c.filter_time == 0.0) c.filter_time = 0.05;
        step<double> r = g.step_reference();
        // A feedthrough closes an algebraic loop that the sampled loop breaks
        // with a one-sample delay (u_k depends on u_{k-1} through D): not an
        // O(dt) difference, so it is left to the never-NaN test.
        if (pl.D(0, 0) != 0.0) continue;
        double abscissa = 0.0, omega = 1.0 / c.filter_time, zeta = 1.0;
        try {
            const auto poles = closed_loop_poles(closed_loop(r, c, gain<double>{1.0}, pl));
            abscissa = poles.abscissa();
            for (int i = 0; i < poles.n; ++i) {
                const auto p = poles.p[static_cast<std::size_t>(i)];
                omega = std::max(omega, std::abs(p));
                zeta = std::min(zeta, std::abs(p.real()) / std::abs(p));
            }
        } catch (const std::domain_error&) {
            continue;  // not well-posed: covered by the test above
        }
        if (!(abscissa < -0.05)) continue;
        const long long n = static_cast<long long>(std::ceil(T * omega / 0.01));
        if (n > 20000) continue;
        const double dt = T / static_cast<double>(n);
        r.time = std::round(r.time / dt) * dt;  // on both grids, dt and dt / 2
        const auto s = closed_loop(r, c, gain<double>{1.0}, pl);
        const double je = exact_ise(s, T);
        const double j1 = ise(s, horizon<double>{.dt = dt, .duration = T});
        const double j2 = ise(s, horizon<double>{.dt = dt / 2, .duration = T});
        INFO("trial " << trial << " omega " << omega << " zeta " << zeta << " dt " << dt << " exact " << je
                      << " sampled " << j1 << ", " << j2);
        REQUIRE(std::isfinite(je));
        REQUIRE(std::isfinite(j1));
        const double r0 = r.offset + (r.time == 0.0 ? r.amplitude : 0.0);
        const double jumps = r0 * r0 + (r.time > 0.0 ? r.amplitude * r.amplitude : 0.0);
        const double e1 = std::abs(j1 - je), e2 = std::abs(j2 - je);
        const double scale = dt * jumps + omega * dt / zeta * je;
        worst_ratio = std::max(worst_ratio, e1 / scale);
        CHECK(e1 <= 1.5 * scale + 1e-12);
        CHECK(e2 <= 0.7 * e1 + 4.0 * omega * dt * scale + 1e-12);
        ++compared;
    }
    INFO("worst |J(dt) - J| / (dt jumps + omega dt J / zeta): " << worst_ratio);
    CHECK(compared >= 100);
    CHECK(worst_ratio > 0.1);  // the bound is not vacuous: errors come within 15x of it
}

TEST_CASE("random parameters outside their domain throw std::invalid_argument naming them", "[loop][property][errors]") {
    // Each corruption breaks one parameter of an otherwise valid loop. The
    // loop's builder rejects it; a loop assembled by hand (closed_loop_t{...},
    // which skips the builder) is rejected by ise, simulate and exact_ise,
    // which check every block once before the first step.
    struct corruption {
        const char* message;  // what the exception must contain
        std::function<void(pid<double>&, gain<double>&, saturation<double>&, plant_t&, pwm<double>&, step<double>&)>
            apply;
    };
    const std::vector<corruption> corruptions = {
        {"pid: kp = inf", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.kp = k_inf; }},
        {"pid: kp = nan", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.kp = k_nan; }},
        {"pid: ki = -inf", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.ki = -k_inf; }},
        {"pid: kd = nan", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.kd = k_nan; }},
        {"pid: filter_time = -", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.filter_time = -1e-6; }},
        {"pid: filter_time = nan", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.filter_time = k_nan; }},
        {"pid: filter_time = inf", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.filter_time = k_inf; }},
        {"pid: tracking_time = nan", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.tracking_time = k_nan; }},
        {"pid: tracking_time = -", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.tracking_time = -0.5; }},
        {"pid: windup = 7", [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.windup = static_cast<anti_windup>(7); }},
        {"pid: derivative = 5",
         [](auto& c, auto&, auto&, auto&, auto&, auto&) { c.derivative = static_cast<derivative_on>(5); }},
        {"gain: factor = inf", [](auto&, auto& k, auto&, auto&, auto&, auto&) { k.factor = k_inf; }},
        {"gain: factor = nan", [](auto&, auto& k, auto&, auto&, auto&, auto&) { k.factor = k_nan; }},
        {"saturation: lower = 2", [](auto&, auto&, auto& sat, auto&, auto&, auto&) { sat.lower = 2.0; }},
        {"saturation: upper = nan", [](auto&, auto&, auto& sat, auto&, auto&, auto&) { sat.upper = k_nan; }},
        {"saturation: lower = inf", [](auto&, auto&, auto& sat, auto&, auto&, auto&) { sat.lower = k_inf; sat.upper = k_inf; }},
        {"state_space: A(", [](auto&, auto&, auto&, auto& p, auto&, auto&) { p.A(0, 0) = k_nan; }},
        {"state_space: B(", [](auto&, auto&, auto&, auto& p, auto&, auto&) { p.B(0) = k_inf; }},
        {"state_space: C(", [](auto&, auto&, auto&, auto& p, auto&, auto&) { p.C(0) = -k_inf; }},
        {"state_space: D(", [](auto&, auto&, auto&, auto& p, auto&, auto&) { p.D(0, 0) = k_nan; }},
        {"pwm", [](auto&, auto&, auto&, auto&, auto& r, auto&) { r.duty = 2.0; }},
        {"pwm", [](auto&, auto&, auto&, auto&, auto& r, auto&) { r.duty = k_nan; }},
        {"pwm", [](auto&, auto&, auto&, auto&, auto& r, auto&) { r.frequency = -100.0; }},
        {"pwm", [](auto&, auto&, auto&, auto&, auto& r, auto&) { r.frequency = k_nan; }},
        {"pwm", [](auto&, auto&, auto&, auto&, auto& r, auto&) { r.duty_sequence = {0.5, -0.1}; }},
        {"step: time = nan", [](auto&, auto&, auto&, auto&, auto&, auto& r) { r.time = k_nan; }},
        {"step: amplitude = inf", [](auto&, auto&, auto&, auto&, auto&, auto& r) { r.amplitude = k_inf; }},
        {"step: offset = -inf", [](auto&, auto&, auto&, auto&, auto&, auto& r) { r.offset = -k_inf; }},
    };
    generator g(4242);
    const horizon<double> h{.dt = 5e-3, .duration = 0.5};
    int cases = 0;
    for (int trial = 0; trial < 150; ++trial) {
        const auto& bad = corruptions[static_cast<std::size_t>(trial) % corruptions.size()];
        int live = 0;
        plant_t pl = g.plant(live);
        pid<double> c = g.controller();
        gain<double> k{g.uniform(0.5, 2.0)};
        saturation<double> sat{-1.0, 1.0};
        step<double> r = g.step_reference();
        pwm<double> w = g.pwm_reference();
        bad.apply(c, k, sat, pl, w, r);
        INFO("trial " << trial << " expects '" << bad.message << "'");
        const bool in_rail = std::string(bad.message).rfind("saturation", 0) == 0;
        const bool in_pwm = std::string(bad.message).rfind("pwm", 0) == 0;
        const auto matches = Catch::Contains(bad.message);
        if (in_rail) {
            CHECK_THROWS_WITH(closed_loop(r, c, series(k, sat), pl), matches);
            const rail_loop by_hand{r, c, series(k, sat), pl};
            CHECK_THROWS_WITH(ise(by_hand, h), matches);
            CHECK_THROWS_AS(simulate(by_hand, h), std::invalid_argument);
        } else if (in_pwm) {
            CHECK_THROWS_WITH(closed_loop(w, c, k, pl), matches);
            const pwm_loop by_hand{w, c, k, pl};
            CHECK_THROWS_AS(ise(by_hand, h), std::invalid_argument);
            CHECK_THROWS_AS(exact_ise(by_hand, 0.5), std::invalid_argument);
        } else {
            CHECK_THROWS_AS(closed_loop(r, c, k, pl), std::invalid_argument);
            CHECK_THROWS_WITH(closed_loop(r, c, k, pl), matches);
            CHECK_THROWS_WITH(closed_loop(r, c, series(k, sat), pl), matches);
            const step_loop by_hand{r, c, k, pl};
            CHECK_THROWS_WITH(ise(by_hand, h), matches);
            CHECK_THROWS_AS(simulate(by_hand, h), std::invalid_argument);
            CHECK_THROWS_WITH(exact_ise(by_hand, 0.5), matches);
            CHECK_THROWS_WITH(exact_ise(by_hand), matches);
            if (std::string(bad.message).rfind("pid", 0) == 0) {
                // with_controller (what tuning varies) skips the builder; the run checks.
                const auto valid = closed_loop(step<double>{}, pid<double>{.kp = 1.0}, gain<double>{1.0}, g.plant(live));
                CHECK_THROWS_WITH(ise(valid.with_controller(c), h), matches);
                CHECK_THROWS_WITH(exact_ise(valid.with_controller(c), 0.5), matches);
            }
        }
        ++cases;
    }
    CHECK(cases == 150);
}

TEST_CASE("a reference's own validate() is called when it has one", "[loop][errors]") {
    // step gains validate() in issue 17's reference work; until then this
    // case checks nothing for step, and pwm's checks are already in place.
    const plant_t pl = [] {
        plant_t p;
        p.A(0, 0) = -1.0;
        p.B(0) = 1.0;
        p.C(0) = 1.0;
        return p;
    }();
    check_step_validation<step<double>>(pl);
    CHECK_THROWS_WITH(closed_loop(pwm<double>{.duty = 2.0}, pid<double>{}, pl), Catch::Contains("pwm"));
    // A user's own reference without validate() is taken as it is.
    struct ramp {
        using scalar_type = double;
        [[nodiscard]] double value(double t) const { return t < 0.0 ? 0.0 : t; }
    };
    const auto loop = closed_loop(ramp{}, pid<double>{.kp = 1.0}, pl);
    check_cost(ise(loop, horizon<double>{.dt = 1e-3, .duration = 1.0}));
}
}  // namespace loop_loop_property_test
