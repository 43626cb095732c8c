// box<N>: its validation, projection, and the two-way transform that the
// gradient policies search in. The transform is checked against its closed
// form (x = l + (h - l)(1 + sin u) / 2 for two bounds, l - 1 + sqrt(u^2 + 1)
// for a lower one) with its derivative from dual numbers against the
// closed-form derivative, over seeded random points of each kind of bound.

#include <sloop/core/dual.hpp>
#include <sloop/optim/bounds.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace optim_box_test {  // the names of this file stay its own in a unity build

using namespace sloop;
constexpr double inf = std::numeric_limits<double>::infinity();

box<4> mixed() {
    box<4> b;  // two bounds, lower only, upper only, none
    b.lower << -2.0, 1.0, -inf, -inf;
    b.upper << 3.0, inf, 5.0, inf;
    return b;
}

TEST_CASE("box: to_external is the closed form and lands in the box for any u", "[optim][box]") {
    const box<4> b = mixed();
    std::mt19937_64 rng(41);
    std::normal_distribution<double> g(0.0, 30.0);
    for (int k = 0; k < 2000; ++k) {
        vector<double, 4> u;
        for (int i = 0; i < 4; ++i) u(i) = g(rng);
        const vector<double, 4> x = b.to_external(u);
        CHECK(b.contains(x));
        CHECK(x(0) == Approx(-2.0 + 5.0 * (1.0 + std::sin(u(0))) / 2.0).margin(1e-15));
        CHECK(x(1) == Approx(1.0 - 1.0 + std::sqrt(u(1) * u(1) + 1.0)).epsilon(1e-15));
        CHECK(x(2) == Approx(5.0 + 1.0 - std::sqrt(u(2) * u(2) + 1.0)).epsilon(1e-15));
        CHECK(x(3) == u(3));
        // the derivative a gradient policy sees, through dual numbers
        const auto xd = b.to_external<dual<double, 4>>(seed(u));
        CHECK(xd(0).derivative(0) == Approx(2.5 * std::cos(u(0))).margin(1e-14));
        CHECK(xd(1).derivative(1) == Approx(u(1) / std::sqrt(u(1) * u(1) + 1.0)).margin(1e-15));
        CHECK(xd(2).derivative(2) == Approx(-u(2) / std::sqrt(u(2) * u(2) + 1.0)).margin(1e-15));
        CHECK(xd(3).derivative(3) == 1.0);
        CHECK(xd(0).derivative(1) == 0.0);
    }
}

TEST_CASE("box: to_internal inverts to_external inside the box, nudges points off a two-sided bound", "[optim][box]") {
    const box<4> b = mixed();
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> t(0.01, 0.99);
    for (int k = 0; k < 2000; ++k) {
        // interior points, at least 1 % of the range from a two-sided bound
        vector<double, 4> x;
        x << -2.0 + 5.0 * t(rng), 1.0 + 10.0 * t(rng), 5.0 - 10.0 * t(rng), 40.0 * t(rng) - 20.0;
        const vector<double, 4> back = b.to_external(b.to_internal(x));
        for (int i = 0; i < 4; ++i) CHECK(back(i) == Approx(x(i)).epsilon(1e-12).margin(1e-12));
    }
    // on the bound: moved inside by the margin (1e-3 of the range), where the gradient is not zero
    vector<double, 4> edge;
    edge << 3.0, 1.0, 5.0, 0.0;
    const vector<double, 4> u = b.to_internal(edge);
    const vector<double, 4> x = b.to_external(u);
    CHECK(x(0) < 3.0);
    CHECK(x(0) == Approx(3.0 - 5.0 * 1e-3).epsilon(1e-14));  // sin u = 1 - 2 m: x = h - (h - l) m
    CHECK(std::abs(std::cos(u(0))) > 0.0);
    CHECK(x(1) > 1.0);
    CHECK(x(2) < 5.0);
    // a point outside is projected first
    vector<double, 4> out;
    out << 10.0, -5.0, 9.0, 1.0;
    const vector<double, 4> p = b.project(out);
    CHECK(p(0) == 3.0);
    CHECK(p(1) == 1.0);
    CHECK(p(2) == 5.0);
    CHECK(p(3) == 1.0);
    CHECK(b.contains(b.to_external(b.to_internal(out))));
}

TEST_CASE("box: bad bounds are named", "[optim][box]") {
    box<2> b;
    b.lower << 0.0, std::nan("");
    CHECK_THROWS_WITH(b.validate(), "box: a bound is NaN");
    b.lower << 2.0, 0.0;
    b.upper << 1.0, 1.0;
    CHECK_THROWS_WITH(b.validate(), "box: a lower bound exceeds its upper bound");
    b.lower << inf, 0.0;
    b.upper << inf, 1.0;
    CHECK_THROWS_WITH(b.validate(), "box: a lower bound of +inf or an upper bound of -inf leaves no room");
    CHECK(box<2>::unbounded().is_unbounded());
    box<2> fixed;  // a coordinate with equal bounds stays at its value
    fixed.lower << 1.5, 0.0;
    fixed.upper << 1.5, 1.0;
    fixed.validate();
    vector<double, 2> x(1.5, 0.5);
    CHECK(fixed.to_external(fixed.to_internal(x))(0) == 1.5);
}

}  // namespace optim_box_test
