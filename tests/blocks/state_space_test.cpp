// state_space: the equations it evaluates and its scalar cast.
#include <sloop/blocks/state_space.hpp>

#include <catch2/catch.hpp>

#include <limits>

namespace blocks_state_space_test {  // the names of this file stay its own in a unity build

using namespace sloop;

TEST_CASE("state_space evaluates A x + B u and C x + D u", "[blocks]") {
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -2, -3;
    p.B << 0, 1;
    p.C << 1, 0;
    p.D << 0.5;
    const vector<double, 2> x(1.0, 2.0);
    const vector<double, 1> u(4.0);
    CHECK(p.derivative(x, u) == vector<double, 2>(2.0, -2.0 - 6.0 + 4.0));
    CHECK(p.output(x, u)(0) == 1.0 + 2.0);
    CHECK(p.initial_state().isZero());
    const auto f = p.cast<float>();
    CHECK(f.A(1, 0) == -2.0f);
    CHECK(f.D(0, 0) == 0.5f);
}

TEST_CASE("state_space validates its matrices, naming the entry", "[blocks][errors]") {
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -2, -3;
    p.B << 0, 1;
    p.C << 1, 0;
    CHECK_NOTHROW(p.validate());
    auto q = p;
    q.A(1, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(q.validate(), "state_space: A(1, 0) = nan, expected a finite entry (the state matrix)");
    q = p;
    q.B(1) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(q.validate(), Catch::StartsWith("state_space: B(1) = inf"));
    q = p;
    q.D(0, 0) = -std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(q.validate(), Catch::StartsWith("state_space: D(0) = -inf"));
    discrete_state_space<double, 1, 1, 1> d;
    d.dt = 0.0;
    CHECK_THROWS_WITH(d.validate(), "discrete_state_space: dt = 0, expected a finite sample time > 0 (s)");
}
}  // namespace blocks_state_space_test
