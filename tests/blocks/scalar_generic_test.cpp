// The blocks on float, double and dual<double, 2> (genericity over the
// scalar is an invariant of sloop): state_space, gain, saturation and series
// against the same equations written out by hand in double, and on dual
// numbers the partial derivatives against their closed forms.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "paper_fixture.hpp"
#include "scalar_types.hpp"

namespace blocks_scalar_generic_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using namespace sloop_test::scalars;

TEMPLATE_TEST_CASE("state_space evaluates its equations on every scalar", "[blocks][scalar]", float, double, dual2) {
    using T = TestType;
    // The paper's plant, with a feedthrough so that D is read too.
    auto p64 = sloop_test::paper_plant();
    p64.D << 2e-9;
    const state_space<T, 2, 1, 1> p = p64.template cast<T>();
    // x1 and u are the seeded variables on dual: d/dx1 is A's and C's first
    // column, d/du is B and D.
    const double x1 = 1.2e-6, x2 = -3.5e-3, u = 4.0;
    const vector<T, 2> x(seeded<T>(x1, 0), T(x2));
    const vector<T, 1> v = vector<T, 1>::Constant(seeded<T>(u, 1));
    const vector<T, 2> dx = p.derivative(x, v);
    const vector<T, 1> y = p.output(x, v);
    // By hand: x1' = x2 + b1 u, x2' = a21 x1 + a22 x2 + b2 u, y = x1 + d u.
    const double b1 = p64.B(0), b2 = p64.B(1), a21 = p64.A(1, 0), a22 = p64.A(1, 1), d = p64.D(0, 0);
    const double dx1 = x2 + b1 * u, dx2 = a21 * x1 + a22 * x2 + b2 * u, y1 = x1 + d * u;
    // Terms of either sign: the tolerance is taken on the largest term.
    CHECK(value_of(dx(0)) == approx<T>(dx1, std::abs(x2)));
    CHECK(value_of(dx(1)) == approx<T>(dx2, std::abs(b2 * u)));
    CHECK(value_of(y(0)) == approx<T>(y1));
    CHECK(value_of(p.initial_state()(0)) == 0.0);
    if constexpr (is_dual_v<T>) {
        CHECK(dx(0).derivative(0) == 0.0);
        CHECK(dx(1).derivative(0) == a21);
        CHECK(dx(0).derivative(1) == b1);
        CHECK(dx(1).derivative(1) == b2);
        CHECK(y(0).derivative(0) == 1.0);
        CHECK(y(0).derivative(1) == d);
    }
}

TEMPLATE_TEST_CASE("gain, saturation and series on every scalar", "[blocks][scalar]", float, double, dual2) {
    using T = TestType;
    using v1 = vector<T, 1>;
    // The converter's factor is the seed 0, the command the seed 1.
    const double k = sloop_test::converter;
    const gain<T> g{seeded<T>(k, 0)};
    const saturation<T> s{T(0.0), T(180.0)};
    const auto drive = series(g, s);
    for (const double u : {1e-6, 2.5e-5, 1e-3, -1e-6}) {
        INFO("u = " << u);
        const T cu = seeded<T>(u, 1);
        const T gu = g(v1::Constant(cu))(0);
        const T su = s(v1::Constant(T(k * u)))(0);
        const T du = drive(v1::Constant(cu))(0);
        const double by_hand = std::clamp(k * u, 0.0, 180.0);
        CHECK(value_of(gu) == approx<T>(k * u));
        CHECK(value_of(su) == approx<T>(by_hand, 1.0));
        CHECK(value_of(du) == approx<T>(by_hand, 1.0));
        if constexpr (is_dual_v<T>) {
            // gain: d(k u)/dk = u, d(k u)/du = k; through the rails: the same
            // inside, 0 where the output is clamped
            CHECK(gu.derivative(0) == approx<T>(u));
            CHECK(gu.derivative(1) == approx<T>(k));
            const bool inside = k * u > 0.0 && k * u < 180.0;
            CHECK(du.derivative(0) == approx<T>(inside ? u : 0.0));
            CHECK(du.derivative(1) == approx<T>(inside ? k : 0.0));
        }
    }
    // The rails pulled back through the gain: [0, 180 / k] m, and on dual
    // d(180 / k)/dk = -180 / k^2.
    const auto lim = drive.input_limits();
    CHECK(value_of(lim.lower(0)) == 0.0);
    CHECK(value_of(lim.upper(0)) == approx<T>(180.0 / k));
    if constexpr (is_dual_v<T>) CHECK(lim.upper(0).derivative(0) == approx<T>(-180.0 / (k * k)));
    // A negative gain swaps them: [-1, 4] through -2 is [-2, 0.5].
    const auto neg = series(gain<T>{T(-2.0)}, saturation<T>{T(-1.0), T(4.0)}).input_limits();
    CHECK(value_of(neg.lower(0)) == -2.0);
    CHECK(value_of(neg.upper(0)) == 0.5);
    // identity passes the command through, derivative included.
    const T w = identity<T>{}(v1::Constant(seeded<T>(0.75, 1)))(0);
    CHECK(value_of(w) == 0.75);
    if constexpr (is_dual_v<T>) CHECK(w.derivative(1) == 1.0);
}
}  // namespace blocks_scalar_generic_test
