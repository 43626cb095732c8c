// state_space: the equations it evaluates and its scalar cast.
#include <sloop/blocks/state_space.hpp>

#include <catch2/catch.hpp>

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
