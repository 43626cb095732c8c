// Tunable controllers (issue 12, item 1): tune takes any controller that
// exposes its parameters (core/tunable.hpp), not only a PID. Each tuning
// here is checked against a second method: the same loop parametrized
// differently and tuned as a pid, a golden-section search over the one
// parameter, and a central-difference gradient for the dual-number one.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/scalar_search.hpp>
#include <sloop/core/tunable.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/tune/tune.hpp>

#include <catch2/catch.hpp>

#include <cmath>

namespace tune_tunable_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

// A PI in time-constant form, u = kp (e + (1/Ti) integral e): parameters
// (kp, Ti). With ki = kp / Ti it is the pid's recursion, sample for sample.
template <class S>
struct pi_time_constant {
    using scalar_type = S;
    static constexpr int inputs = 1, outputs = 1;
    static constexpr int parameter_count = 2;
    S kp = S(1);
    S ti = S(1);  // integral time, s
    struct state_type {
        S integral = S(0);
    };
    state_type initial_state() const { return {}; }
    vector<S, 1> step(state_type& s, const vector<S, 1>& r, const vector<S, 1>& y, S dt, const limits<S, 1>&) const {
        const S e = r(0) - y(0);
        const S u = kp * e + s.integral;
        s.integral += (kp / ti) * dt * e;
        return vector<S, 1>::Constant(u);
    }
    vector<S, 2> parameters() const { return vector<S, 2>(kp, ti); }
    template <class T>
    pi_time_constant<T> with_parameters(const vector<T, 2>& p) const {
        return {p(0), p(1)};
    }
};

// A proportional controller: one parameter.
template <class S>
struct proportional {
    using scalar_type = S;
    static constexpr int inputs = 1, outputs = 1;
    static constexpr int parameter_count = 1;
    S k = S(1);
    struct state_type {};
    state_type initial_state() const { return {}; }
    vector<S, 1> step(state_type&, const vector<S, 1>& r, const vector<S, 1>& y, S, const limits<S, 1>&) const {
        return vector<S, 1>::Constant(k * (r(0) - y(0)));
    }
    vector<S, 1> parameters() const { return vector<S, 1>::Constant(k); }
    template <class T>
    proportional<T> with_parameters(const vector<T, 1>& p) const {
        return {p(0)};
    }
};

// A controller without with_parameters is a Controller, not Tunable.
struct fixed_gain {
    using scalar_type = double;
    static constexpr int inputs = 1, outputs = 1;
    static constexpr int parameter_count = 1;
    struct state_type {};
    state_type initial_state() const { return {}; }
    vector<double, 1> step(state_type&, const vector<double, 1>& r, const vector<double, 1>& y, double,
                           const limits<double, 1>&) const {
        return r - y;
    }
    vector<double, 1> parameters() const { return vector<double, 1>::Constant(1.0); }
};

// A second-order plant with a lightly damped pair and a pure-P steady-state
// error, so that both parameters of each controller matter.
state_space<double, 2, 1, 1> lag_plant() {
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -4.0, -1.2;
    p.B << 0, 4.0;
    p.C << 1, 0;
    return p;
}

const horizon<double> h{.dt = 1e-2, .duration = 8.0};

}  // namespace

TEST_CASE("the concept: pid and user controllers model Tunable", "[tune][concept]") {
    STATIC_REQUIRE(Tunable<pid<double>>);
    STATIC_REQUIRE(parameter_count_v<pid<double>> == 3);
    STATIC_REQUIRE(Tunable<pi_time_constant<double>>);
    STATIC_REQUIRE(Tunable<proportional<double>>);
    STATIC_REQUIRE(Controller<fixed_gain>);
    STATIC_REQUIRE_FALSE(Tunable<fixed_gain>);
    const pid<double> c{.kp = 2.0, .ki = 3.0, .kd = 0.5, .filter_time = 1e-3, .windup = anti_windup::back_calculation};
    CHECK(c.parameters() == vector<double, 3>(2.0, 3.0, 0.5));
    const auto d = c.with_parameters(vector<dual<double, 3>, 3>(dual<double, 3>(7.0), dual<double, 3>(8.0), dual<double, 3>(9.0)));
    STATIC_REQUIRE(std::is_same_v<std::remove_cvref_t<decltype(d)>, pid<dual<double, 3>>>);
    CHECK(d.kd.value() == 9.0);
    CHECK(d.filter_time.value() == 1e-3);  // what is not a parameter is kept
    CHECK(d.windup == anti_windup::back_calculation);
}

TEST_CASE("a PI in time-constant form tunes to the pid's optimum", "[tune][tunable]") {
    // Both searches cover the same loops (ki = kp / Ti), so they must reach
    // the same least ISE; the optimum lies inside both boxes.
    const auto plant = lag_plant();
    const auto user = closed_loop(step<double>{}, pi_time_constant<double>{.kp = 0.5, .ti = 2.0}, plant);
    const auto as_pid = closed_loop(step<double>{}, pid<double>{.kp = 0.5, .ki = 0.25}, plant);
    const nelder_mead nm{.tol_x = 1e-10, .tol_f = 1e-12};
    const auto tu = tune(user, h, nm, vector<double, 2>(0.05, 0.05), vector<double, 2>(20.0, 50.0));
    const auto tp = tune(as_pid, h, nm, vector<double, 3>(0.05, 0.001, 0.0), vector<double, 3>(20.0, 400.0, 0.0));
    STATIC_REQUIRE(std::is_same_v<decltype(tu.controller), pi_time_constant<double>>);
    REQUIRE(std::isfinite(tu.cost));
    CHECK(tu.cost < tu.start_cost);
    CHECK(tu.cost == Approx(tp.cost).epsilon(1e-6));
    CHECK(tu.controller.kp == Approx(tp.controller.kp).epsilon(1e-3));
    CHECK(tu.controller.kp / tu.controller.ti == Approx(tp.controller.ki).epsilon(1e-3));
    // The result is the controller the cost was measured on.
    CHECK(ise(user.with_controller(tu.controller), h) == tu.cost);
}

TEST_CASE("a user's controller is tuned by gradient, on exact dual-number gradients", "[tune][tunable][gradient]") {
    const auto plant = lag_plant();
    const auto user = closed_loop(step<double>{}, pi_time_constant<double>{.kp = 0.5, .ti = 2.0}, plant);
    // The gradient the policy sees: the cost on dual numbers through the
    // user's with_parameters, against central differences.
    const vector<double, 2> p0(0.8, 1.5);
    using d2 = dual<double, 2>;
    const vector<d2, 2> pd = seed(p0);
    const d2 j = ise(user.with_controller(user.controller.with_parameters(pd)), h);
    for (int i = 0; i < 2; ++i) {
        const double step_i = 1e-6 * p0(i);
        vector<double, 2> a = p0, b = p0;
        a(i) += step_i;
        b(i) -= step_i;
        const double fd = (ise(user.with_controller(user.controller.with_parameters(a)), h) -
                           ise(user.with_controller(user.controller.with_parameters(b)), h)) /
                          (2.0 * step_i);
        CHECK(j.derivative(i) == Approx(fd).epsilon(1e-6));
    }
    const vector<double, 2> lo(0.05, 0.05), hi(20.0, 50.0);
    const auto by_gradient = tune(user, h, bfgs{}, lo, hi);
    const auto by_simplex = tune(user, h, nelder_mead{.tol_x = 1e-10, .tol_f = 1e-12}, lo, hi);
    CHECK(by_gradient.cost == Approx(by_simplex.cost).epsilon(1e-6));
}

TEST_CASE("a one-parameter controller tunes to the golden-section optimum", "[tune][tunable]") {
    const auto plant = lag_plant();
    const auto loop = closed_loop(step<double>{}, proportional<double>{.k = 0.2}, plant);
    const auto cost = [&](double k) { return ise(loop.with_controller(proportional<double>{.k = k}), h); };
    const auto t = tune(loop, h, nelder_mead{.tol_x = 1e-10, .tol_f = 1e-14}, vector<double, 1>::Constant(0.01),
                        vector<double, 1>::Constant(5.0));
    // Independent: golden section on the same cost over the same interval
    // (unimodal there: the ISE of a P loop falls with k until the overshoot grows).
    const double k_star = detail::golden_max([&](double k) { return -cost(k); }, 0.01, 5.0);
    CHECK(t.controller.k == Approx(k_star).epsilon(1e-4));
    CHECK(t.cost == Approx(cost(k_star)).epsilon(1e-8));
    CHECK(t.cost <= cost(k_star) * (1.0 + 1e-8));
}

TEST_CASE("the bounds' type follows the controller", "[tune][tunable]") {
    // Bounds of another size are a compile-time sentence
    // (tests/compile_fail/tune_bounds_size.cpp).
    using user_loop = decltype(closed_loop(step<double>{}, pi_time_constant<double>{}, lag_plant()));
    STATIC_REQUIRE(std::is_same_v<parameter_vector<user_loop>, vector<double, 2>>);
    using pid_loop = decltype(closed_loop(step<double>{}, pid<double>{}, lag_plant()));
    STATIC_REQUIRE(std::is_same_v<parameter_vector<pid_loop>, vector<double, 3>>);
}

}  // namespace tune_tunable_test
