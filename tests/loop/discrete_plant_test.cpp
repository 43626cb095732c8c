// A discrete plant in a closed loop (issue 16, item 3): what identification
// returns (discrete_state_space) and a user's own nonlinear recursion are
// advanced exactly, one next() per controller sample, at their own dt. The
// loop's samples are compared with the recursion written out by hand here,
// and a loop sampled at another dt is refused with a sentence.
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/simulate.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/tune/tune.hpp>
#include <sloop/optim/nelder_mead.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"

#include <cmath>
#include <random>
#include <string>

namespace loop_discrete_plant_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

// x[k+1] = a x + b tanh(u), y = x: a saturating actuator in a recursion.
struct tanh_plant {
    using scalar_type = double;
    using state_type = vector<double, 1>;
    static constexpr int states = 1, inputs = 1, outputs = 1;
    double a = 0.9, b = 0.2, dt = 1e-3;
    state_type initial_state() const { return state_type::Zero(); }
    state_type next(const state_type& x, const vector<double, 1>& u) const {
        return state_type(a * x(0) + b * std::tanh(u(0)));
    }
    vector<double, 1> output(const state_type& x, const vector<double, 1>&) const { return x; }
};

// The loop of loop/run.hpp written out for a SISO discrete plant and a PI
// controller (no derivative, no saturation): u = kp e + z, z += ki dt e.
template <class Next, class Out>
double hand_ise(Next next, Out out, double kp, double ki, double dt, long n, double r) {
    double x0 = 0.0, x1 = 0.0, z = 0.0, v = 0.0, sum = 0.0;
    for (long k = 0; k < n; ++k) {
        const double e = r - out(x0, x1, v);
        sum += e * e;
        v = kp * e + z;
        z += ki * dt * e;
        next(x0, x1, v);
    }
    return sum * dt;
}

// A nonlinear continuous plant, so that the integrator is the one used.
struct cubic {
    using scalar_type = double;
    using state_type = vector<double, 1>;
    static constexpr int states = 1, inputs = 1, outputs = 1;
    state_type initial_state() const { return state_type::Zero(); }
    state_type derivative(const state_type& x, const vector<double, 1>& u) const {
        return state_type(-x(0) * x(0) * x(0) + u(0));
    }
    vector<double, 1> output(const state_type& x, const vector<double, 1>&) const { return x; }
};

}  // namespace

TEST_CASE("a discrete_state_space plant runs at its own dt, exactly its recursion", "[loop][discrete]") {
    std::mt19937 rng(16);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        // A stable 2-state model with random poles inside the unit circle.
        discrete_state_space<double, 2, 1, 1> m;
        const double r1 = 0.3 + 0.6 * unit(rng), r2 = -0.5 + unit(rng);
        m.A << r1, 0.1 * unit(rng), 0.0, r2;
        m.B << unit(rng), 0.5 + unit(rng);
        m.C << 1.0, 0.3 * unit(rng);
        m.D << (trial % 2 == 0 ? 0.0 : 0.1 * unit(rng));
        m.dt = 1e-3;
        const double kp = 0.2 * unit(rng), ki = 50.0 * unit(rng);
        const auto loop = closed_loop(step<double>{.amplitude = 1.0}, pid<double>{.kp = kp, .ki = ki}, m);
        const horizon<double> h{.dt = m.dt, .duration = 0.2};
        const double by_hand = hand_ise(
            [&](double& a, double& b, double v) {
                const double a1 = m.A(0, 0) * a + m.A(0, 1) * b + m.B(0) * v;
                b = m.A(1, 0) * a + m.A(1, 1) * b + m.B(1) * v;
                a = a1;
            },
            [&](double a, double b, double v) { return m.C(0) * a + m.C(1) * b + m.D(0) * v; }, kp, ki, m.dt,
            h.steps(), 1.0);
        CHECK(ise(loop, h) == Approx(by_hand).epsilon(1e-12));
    }
}

TEST_CASE("the ZOH of a continuous plant as a discrete plant gives the continuous loop's samples", "[loop][discrete]") {
    // Two routes to the same samples: the loop discretizes the continuous
    // plant itself, or is given zoh(plant, dt) as a discrete plant.
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -400.0, -8.0;
    p.B << 0, 400.0;
    p.C << 1, 0;
    const double dt = 1e-3;
    const auto c = pid<double>{.kp = 0.5, .ki = 40.0, .kd = 1e-3, .filter_time = 2e-3};
    const auto continuous = closed_loop(pwm<double>{.frequency = 5.0, .duty = 0.5}, c, p);
    const auto discrete = closed_loop(pwm<double>{.frequency = 5.0, .duty = 0.5}, c, zoh(p, dt));
    const horizon<double> h{.dt = dt, .duration = 0.5};
    const auto a = simulate(continuous, h), b = simulate(discrete, h);
    REQUIRE(a.output.size() == b.output.size());
    for (std::size_t k = 0; k < a.output.size(); ++k) CHECK(b.output[k](0) == a.output[k](0));
}

TEST_CASE("the sampled analysis takes an identified model at its own dt", "[loop][discrete][analysis]") {
    // The spectral radius of the loop around zoh(p, dt) is the one of the
    // loop around p sampled at dt: the same matrix, formed by two routes.
    const auto p = sloop_test::paper_plant();
    const gain<double> drive{sloop_test::converter};
    const double dt = 1e-5;
    for (const double ki : {1e3, 1e4, 2e5}) {
        const auto c = pid<double>{.kp = 0.01, .ki = ki};
        const auto cont = closed_loop(step<double>{}, c, drive, p);
        const auto disc = closed_loop(step<double>{}, c, drive, zoh(p, dt));
        CHECK(sampled_spectral_radius(disc, dt) == sampled_spectral_radius(cont, dt));
        CHECK(sampled_stable(disc, dt) == sampled_stable(cont, dt));
        CHECK_THROWS_WITH(sampled_stable(disc, 2e-5), Catch::Contains("own sample time"));
    }
    // One of them is unstable, so the comparison is not between two "stable"s.
    const auto fast = closed_loop(step<double>{}, pid<double>{.kp = 0.01, .ki = 2e5}, drive, zoh(p, dt));
    CHECK_FALSE(sampled_stable(fast, dt));
}

TEST_CASE("a user's nonlinear discrete plant plugs in", "[loop][discrete][concept]") {
    STATIC_REQUIRE(DiscretePlant<tanh_plant>);
    STATIC_REQUIRE_FALSE(Plant<tanh_plant>);
    STATIC_REQUIRE_FALSE(LinearDiscretePlant<tanh_plant>);
    STATIC_REQUIRE(LinearDiscretePlant<discrete_state_space<double, 3, 2, 1>>);
    const tanh_plant q;
    const double kp = 2.0, ki = 30.0;
    const auto loop = closed_loop(step<double>{.amplitude = 0.5}, pid<double>{.kp = kp, .ki = ki}, q);
    const horizon<double> h{.dt = q.dt, .duration = 0.3};
    const double by_hand = hand_ise([&](double& x, double&, double v) { x = q.a * x + q.b * std::tanh(v); },
                                    [](double x, double, double) { return x; }, kp, ki, q.dt, h.steps(), 0.5);
    CHECK(ise(loop, h) == Approx(by_hand).epsilon(1e-12));
}

TEST_CASE("tuning a PI on an identified (discrete) model", "[loop][discrete][tune]") {
    // The model of 1/(s+1) sampled at 10 ms, tuned on the sampled ISE: the
    // result must equal the tuning of the continuous plant it came from,
    // since both loops run the same samples.
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
    const double dt = 1e-2;
    const horizon<double> h{.dt = dt, .duration = 5.0};
    const auto c = pid<double>{.kp = 1.0, .ki = 1.0};
    const vector<double, 3> lo(0.0, 0.0, 0.0), hi(20.0, 20.0, 0.0);
    const auto from_model = tune(closed_loop(step<double>{}, c, zoh(p, dt)), h, nelder_mead{}, lo, hi);
    const auto from_plant = tune(closed_loop(step<double>{}, c, p), h, nelder_mead{}, lo, hi);
    CHECK(from_model.cost == from_plant.cost);
    CHECK(from_model.cost < ise(closed_loop(step<double>{}, c, p), h));
}

TEST_CASE("a discrete plant sampled at another dt is refused with a sentence", "[loop][discrete][errors]") {
    discrete_state_space<double, 1, 1, 1> m;
    m.A << 0.5;
    m.B << 1.0;
    m.C << 1.0;
    m.dt = 1e-3;
    const auto loop = closed_loop(step<double>{}, pid<double>{.kp = 0.1}, m);
    CHECK_THROWS_WITH(ise(loop, horizon<double>{.dt = 2e-3, .duration = 0.1}),
                      Catch::Contains("run: dt = 0.002") && Catch::Contains("own sample time, dt = 0.001"));
    CHECK(std::isfinite(ise(loop, horizon<double>{.dt = 1e-3, .duration = 0.1})));
    m.dt = -1.0;
    CHECK_THROWS_WITH(closed_loop(step<double>{}, pid<double>{.kp = 0.1}, m),
                      Catch::Contains("discrete_state_space: dt = -1"));
}

TEST_CASE("run refuses zero RK4 steps per sample, as response() does", "[loop][errors]") {
    const auto loop = closed_loop(step<double>{}, pid<double>{.kp = 1.0}, cubic{});
    const horizon<double> h{.dt = 1e-2, .duration = 0.1};
    CHECK_THROWS_WITH(ise(loop, h, {.integrator = {.substeps = 0}}), Catch::Contains("run: integrator.substeps = 0"));
    // One RK4 step per sample of 10 ms already agrees with 64 on this slow loop.
    CHECK(ise(loop, h, {.integrator = {.substeps = 1}}) == Approx(ise(loop, h, {.integrator = {.substeps = 64}})).epsilon(1e-6));
}

}  // namespace loop_discrete_plant_test
