// The steppers of sim/stepper.hpp on float, double and dual<double, 2>
// (genericity over the scalar is an invariant of sloop): zoh_stepper on a
// first-order lag against its closed-form step response, on the paper's
// plant against the double stepper, and rk4_stepper on a logistic plant
// against its closed-form solution. On dual numbers the partial derivatives
// (with respect to the input, and for RK4 to the plant's parameters) are
// checked against closed forms. A linear plant stays on double under a dual
// stepper: zoh's expm runs on double (and float) only, so a state_space of
// dual does not compile (make_stepper<dual>(state_space<dual, ...>)).
#include <sloop/blocks/state_space.hpp>
#include <sloop/sim/stepper.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"
#include "scalar_types.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace sim_stepper_scalar_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace sloop_test::scalars;

namespace {

// x' = rate x (1 - x) + u, y = x: not linear, so make_stepper picks RK4.
// With u = 0, x(t) = 1 / (1 + q), q = (1 / x0 - 1) exp(-rate t).
template <class S>
struct logistic {
    using scalar_type = S;
    using state_type = vector<S, 1>;
    static constexpr int states = 1, inputs = 1, outputs = 1;
    S rate;
    S x0;
    [[nodiscard]] state_type initial_state() const { return state_type::Constant(x0); }
    [[nodiscard]] state_type derivative(const state_type& x, const vector<S, 1>& u) const {
        return state_type::Constant(rate * x(0) * (S(1) - x(0)) + u(0));
    }
    [[nodiscard]] vector<S, 1> output(const state_type& x, const vector<S, 1>&) const { return x; }
};

}  // namespace

TEMPLATE_TEST_CASE("zoh_stepper: a lag's step response in closed form on every scalar", "[stepper][zoh][scalar]", float,
                   double, dual2) {
    using T = TestType;
    // b / (s + a) held at u: x(t) = (b u / a) (1 - exp(-a t)); on dual, u is
    // the seed 1 and the plant is a double one.
    using P = std::conditional_t<is_dual_v<T>, double, T>;
    const double a = 40.0, b = 3.0, u = 0.8, dt = 1e-3;
    state_space<P, 1, 1, 1> p;
    p.A << P(-a);
    p.B << P(b);
    p.C << P(1);
    const auto st = make_stepper<T>(p, dt);
    auto x = st.initial_state();
    const vector<T, 1> v = vector<T, 1>::Constant(seeded<T>(u, 1));
    for (int n = 1; n <= 100; ++n) {
        st.advance(x, v);
        const double t = n * dt, decay = std::exp(-a * t), x_t = b * u / a * (1 - decay);
        INFO("t = " << t);
        CHECK(value_of(st.output(x, v)(0)) == approx<T>(x_t));
        if constexpr (is_dual_v<T>) CHECK(x(0).derivative(1) == approx<T>(b / a * (1 - decay)));
    }
}

TEMPLATE_TEST_CASE("zoh_stepper on the paper's stiff plant follows the double stepper", "[stepper][zoh][scalar]", float,
                   dual2) {
    using T = TestType;
    // float: the plant cast to float, discretized in float. dual: the double
    // plant under a dual stepper, driven by s u(t) with s the seed 0 at 1:
    // from rest x is linear in s, so dx/ds is x itself.
    const auto p64 = sloop_test::paper_plant();
    const double dt = 1e-5;
    const auto st = [&] {
        if constexpr (is_dual_v<T>)
            return make_stepper<T>(p64, dt);
        else
            return make_stepper<T>(p64.template cast<T>(), dt);
    }();
    const auto ref = make_stepper<double>(p64, dt);
    const T s = seeded<T>(1.0, 0);
    auto x = st.initial_state();
    auto xr = ref.initial_state();
    double scale = 0.0;
    for (int n = 0; n < 400; ++n) {
        const double u = n < 200 ? 50.0 : 120.0;  // volts
        st.advance(x, vector<T, 1>::Constant(s * T(u)));
        ref.advance(xr, vector<double, 1>::Constant(u));
        scale = std::max(scale, std::abs(xr(0)));
        INFO("n = " << n);
        // compared on the largest output so far: the first samples are tiny next to it
        CHECK(value_of(x(0)) == approx<T>(xr(0), scale));
        if constexpr (is_dual_v<T>) CHECK(x(0).derivative(0) == approx<T>(xr(0), scale));
    }
}

TEMPLATE_TEST_CASE("rk4_stepper: the logistic equation in closed form on every scalar", "[stepper][rk4][scalar]", float,
                   double, dual2) {
    using T = TestType;
    // rate is seed 0, x0 seed 1. RK4 at 8 substeps of 1.25e-3 with rate 3:
    // local error ~(rate h)^5 / 120 ~ 6e-16, ~1e-13 over 400 substeps.
    const double rate = 3.0, x0 = 0.05, dt = 1e-2;
    const logistic<T> p{seeded<T>(rate, 0), seeded<T>(x0, 1)};
    const auto st = make_stepper<T>(p, dt);
    auto x = st.initial_state();
    const vector<T, 1> zero = vector<T, 1>::Zero();
    for (int n = 1; n <= 50; ++n) {
        st.advance(x, zero);
        const double t = n * dt, q = (1 / x0 - 1) * std::exp(-rate * t), x_t = 1 / (1 + q);
        INFO("t = " << t);
        CHECK(value_of(x(0)) == approx<T>(x_t).epsilon(std::max(rel_tol<T>(), 1e-11)));
        if constexpr (is_dual_v<T>) {
            // dx/drate = t q / (1 + q)^2 and dx/dx0 = exp(-rate t) / (x0 (1 + q))^2
            CHECK(x(0).derivative(0) == Approx(t * q / ((1 + q) * (1 + q))).epsilon(1e-9));
            CHECK(x(0).derivative(1) == Approx(std::exp(-rate * t) / (x0 * x0 * (1 + q) * (1 + q))).epsilon(1e-9));
        }
    }
}
}  // namespace sim_stepper_scalar_test
