// tune on scenario B (sampled, saturated) and scenario A (continuous, exact
// ISE): bounds respected, the start beaten, unstable candidates never
// returned, user costs, constraints and policies plugged in.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/tune/tune.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace tune_tune_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
using sloop_test::paper_plant;
pid<double> nominal(double tf) { return sloop_test::make_pid(2, 8, 5, tf); }  // clamping, the default
auto scenario_b() { return sloop_test::scenario_b_loop(); }
const horizon<double> h_b = sloop_test::scenario_b_horizon;
const Eigen::Vector3d lo_b = sloop_test::scenario_b_lower, hi_b = sloop_test::scenario_b_upper;

// Wall time of f(), measured around the call.
template <class F>
auto timed(F f, double& seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = f();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

template <class R>
void check_inside(const R& t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    CHECK(t.controller.kp >= lo(0));
    CHECK(t.controller.kp <= hi(0));
    CHECK(t.controller.ki >= lo(1));
    CHECK(t.controller.ki <= hi(1));
    CHECK(t.controller.kd >= lo(2));
    CHECK(t.controller.kd <= hi(2));
}

struct random_search {  // a user policy: 300 uniform samples in the box
    template <class F, int N>
    optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        return minimize(f, x0, box<N>{x0.array() - 1.0, x0.array() + 1.0});
    }
    template <class F, int N>
    optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        std::mt19937 gen(3);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        optimization_result<N> r;
        r.x = x0;
        r.value = static_cast<double>(f(x0));
        for (int k = 0; k < 300; ++k) {
            vector<double, N> x;
            for (int i = 0; i < N; ++i) x(i) = b.lower(i) + u(gen) * (b.upper(i) - b.lower(i));
            const double v = static_cast<double>(f(x));
            if (v < r.value) r.x = x, r.value = v;
        }
        r.evaluations = 301;
        r.reason = stop_reason::max_evaluations;
        return r;
    }
};
}  // namespace

TEST_CASE("scenario B: both policies beat the start inside the bounds", "[tune]") {
    const auto loop = scenario_b();
    double outside1 = 0.0, outside2 = 0.0;
    const auto t1 = timed([&] { return tune(loop, h_b, nelder_mead{}, lo_b, hi_b); }, outside1);
    const auto t2 = timed([&] { return tune(loop, h_b, bfgs{}, lo_b, hi_b); }, outside2);
    for (const auto& [t, outside] : {std::pair{&t1, outside1}, std::pair{&t2, outside2}}) {
        check_inside(*t, lo_b, hi_b);
        CHECK(std::isfinite(t->cost));
        CHECK(t->cost < t->start_cost);
        // The reported wall time, in seconds, lies within the time measured
        // around the call (a unit slip or an unset field would leave it).
        CHECK(t->seconds > 0.0);
        CHECK(t->seconds <= outside);
        CHECK(t->evaluations > 1);
        // The reported cost is the kernel's cost of the returned controller.
        CHECK(t->cost == Approx(ise(loop.with_controller(t->controller), h_b)).epsilon(1e-12));
        // The start is the loop's gains clamped into the box (kd 5 -> 1e-3); its
        // sampled loop is unstable (it limit-cycles on the rails at a finite
        // ISE), so its cost is +inf and tune starts from shrunk gains instead.
        pid<double> start = loop.controller;
        start.kd = 1e-3;
        CHECK(sampled_spectral_radius(small_signal_loop(loop.with_controller(start)), h_b.dt) > 1.0);
        CHECK(std::isinf(t->start_cost));
        // Independent check of stability: without the saturation the tuned
        // loop's error energy over 0.18..0.2 s is tiny next to its first 20 ms.
        const auto linear = closed_loop(loop.reference, t->controller, gain<double>{sloop_test::converter}, loop.plant);
        const double j10 = ise(linear, horizon<double>{1e-5, 0.2});
        const double j9 = ise(linear, horizon<double>{1e-5, 0.18});
        REQUIRE(std::isfinite(j10));
        CHECK(j10 - j9 < 2.0 * ise(linear, h_b));
        CHECK(t->cost < 0.1 * ise(loop.with_controller(start), h_b));
        // The parts of the controller tune does not vary are kept.
        CHECK(t->controller.filter_time == loop.controller.filter_time);
        CHECK(t->controller.windup == loop.controller.windup);
    }
    // The gains, costs and evaluations of both policies are benchmarks/tune/bench_tune.cpp's counters.
    // Both policies land in the same basin, which Octave's fminsearch also
    // finds (kp 4.57, ki 2e4, kd 0, ISE 1.103e-15; benchmarks/peers): within 5 %.
    CHECK(t1.cost == Approx(1.103e-15).epsilon(0.05));
    CHECK(t2.cost == Approx(1.103e-15).epsilon(0.05));
}

TEST_CASE("an unstable controller is never returned", "[tune][stability]") {
    // Without the saturation the loop's ISE over 20 ms blows up for large gains:
    // the upper bounds include gains whose sampled loop diverges.
    const auto loop = closed_loop(sloop_test::paper_pwm(), nominal(5e-5), gain<double>{sloop_test::converter}, paper_plant())
                          .with_controller([] {
                              pid<double> c = nominal(5e-5);
                              c.kd = 0.0;
                              return c;
                          }());
    const Eigen::Vector3d hi(200, 2e5, 1e-2);
    for (int which = 0; which < 2; ++which) {
        const auto t = which == 0 ? tune(loop, h_b, nelder_mead{}, lo_b, hi) : tune(loop, h_b, bfgs{}, lo_b, hi);
        check_inside(t, lo_b, hi);
        REQUIRE(std::isfinite(t.cost));
        // Independent check: run ten times longer; a stable loop keeps a bounded,
        // periodic error, so the last 20 ms cost about what the first 20 ms cost.
        const auto tuned = loop.with_controller(t.controller);
        const double j10 = ise(tuned, horizon<double>{1e-5, 0.2});
        const double j9 = ise(tuned, horizon<double>{1e-5, 0.18});
        REQUIRE(std::isfinite(j10));
        CHECK(j10 - j9 < 2.0 * t.cost);
    }
    // The corner of the box is divergent, which is what makes the test bite.
    pid<double> corner = loop.controller;
    corner.kp = 200;
    corner.ki = 2e5;
    corner.kd = 1e-2;
    CHECK(std::isinf(ise(loop.with_controller(corner), horizon<double>{1e-5, 0.2})));
}

TEST_CASE("a user constraint (a stability test) restricts the search", "[tune]") {
    const auto loop = scenario_b();
    const auto at_most_5 = [](const auto& l) { return l.controller.kp <= 5.0; };
    const auto t = tune(loop, h_b, nelder_mead{}, lo_b, hi_b, tune_options{}, at_most_5);
    CHECK(t.controller.kp <= 5.0);
    CHECK(t.cost < t.start_cost);
    const auto never = [](const auto&) { return false; };
    CHECK_THROWS_AS(tune(loop, h_b, nelder_mead{}, lo_b, hi_b, tune_options{}, never), std::domain_error);
}

TEST_CASE("a user policy and a user cost plug in", "[tune]") {
    const auto loop = scenario_b();
    const auto t = tune(loop, h_b, random_search{}, lo_b, hi_b);
    check_inside(t, lo_b, hi_b);
    CHECK(t.cost < t.start_cost);
    // IAE instead of ISE, through the generic-cost overload.
    const auto by_iae = [](const auto& l) { return iae(l, horizon<double>{1e-5, 0.02}); };
    const auto a = tune(loop, by_iae, nelder_mead{}, lo_b, hi_b);
    CHECK(a.cost == Approx(iae(loop.with_controller(a.controller), h_b)).epsilon(1e-12));
    CHECK(a.cost < a.start_cost);
}

TEST_CASE("scenario A: exact ISE of the continuous loop as a value-only cost", "[tune][exact]") {
    const auto loop = closed_loop(step<double>{1.5e-6}, nominal(0.0), gain<double>{sloop_test::converter}, paper_plant());
    const Eigen::Vector3d lo(0.1, 1.0, 0.1), hi(20, 1e4, 5);  // contain nominal and paper gains
    const auto cost = value_only([](const auto& l) { return exact_ise(l, 0.02); });
    const auto t = tune(loop, cost, nelder_mead{}, lo, hi);
    check_inside(t, lo, hi);
    CHECK(t.cost < t.start_cost);
    CHECK(t.cost == Approx(exact_ise(loop.with_controller(t.controller), 0.02)).epsilon(1e-12));
    // A gradient policy needs finite differences on a value-only cost: bfgs{}
    // refuses it at compile time (compile_fail/bfgs_not_differentiable.cpp).
    const auto f = tune(loop, cost, finite_difference_bfgs{}, lo, hi);
    CHECK(f.cost < f.start_cost);
    // The start loop is checked once: a start gain that is not finite names itself.
    auto bad = nominal(0.0);
    bad.ki = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(tune(loop.with_controller(bad), cost, nelder_mead{}, lo, hi), Catch::Contains("pid: ki = nan"));
    CHECK_THROWS_WITH(tune(loop, cost, nelder_mead{}, Eigen::Vector3d(0.1, 1.0, -std::numeric_limits<double>::infinity()), hi),
                      Catch::Contains("tune: lower[2] = -inf"));
}

TEST_CASE("gains are searched in a scaled space", "[tune][scaling]") {
    const gain_map<3> m(Eigen::Vector3d(0, 1, 1e-4), Eigen::Vector3d(20, 1e4, 2e-4), gain_scaling::automatic);
    CHECK_FALSE(m.logarithmic(0));  // lower bound 0: affine
    CHECK(m.logarithmic(1));        // four decades: log10
    CHECK_FALSE(m.logarithmic(2));  // a factor 2: affine
    const Eigen::Vector3d g(5, 100, 1.5e-4);
    const Eigen::Vector3d z = m.to_scaled(g);
    CHECK(z(0) == Approx(0.25));
    CHECK(z(1) == Approx(2.0));
    CHECK(z(2) == Approx(0.5));
    CHECK((m.to_gains(z) - g).cwiseAbs().maxCoeff() < 1e-12 * 100);
    CHECK_THROWS_AS(gain_map<3>(Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1, 2, 3), gain_scaling::logarithmic),
                    std::invalid_argument);
    // bad bounds name the bound, its index and its value
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(gain_map<3>(Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1, 2, 3), gain_scaling::logarithmic),
                      Catch::Contains("tune: lower[0] = 0, expected a bound > 0"));
    CHECK_THROWS_WITH(gain_map<3>(Eigen::Vector3d(0, nan, 1), Eigen::Vector3d(1, 2, 3), gain_scaling::automatic),
                      Catch::Contains("tune: lower[1] = nan"));
    CHECK_THROWS_WITH(gain_map<3>(Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1, 2, inf), gain_scaling::affine),
                      Catch::Contains("tune: upper[2] = inf"));
    CHECK_THROWS_WITH(gain_map<3>(Eigen::Vector3d(0, 3, 1), Eigen::Vector3d(1, 2, 3), gain_scaling::affine),
                      Catch::Contains("tune: lower[1] = 3, expected a bound <= upper[1] = 2"));
}
}  // namespace tune_tune_test
