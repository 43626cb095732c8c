// Zero-order hold and Tustin against closed forms and a 256-bit reference.
#include <sloop/blocks/state_space.hpp>
#include <sloop/sim/discretize.hpp>

#include <catch2/catch.hpp>
#include <mp_reference.hpp>
#include <paper_fixture.hpp>

#include <cmath>
#include <limits>

namespace sim_discretize_test {  // the names of this file stay its own in a unity build

using namespace sloop;

using sloop_test::paper_plant;

TEST_CASE("zoh of a first-order lag is the textbook recursion", "[zoh]") {
    state_space<double, 1, 1, 1> p;
    const double a = -3.0, b = 2.0, dt = 0.01;
    p.A << a;
    p.B << b;
    p.C << 1.0;
    const auto d = zoh(p, dt);
    CHECK(d.A(0, 0) == Approx(std::exp(a * dt)).epsilon(1e-15));
    CHECK(d.B(0, 0) == Approx(b * std::expm1(a * dt) / a).epsilon(1e-14));
    CHECK(d.dt == dt);
}

TEST_CASE("zoh of the paper's plant against a 256-bit reference", "[zoh][stiff]") {
    sloop_test::use_mp_precision();
    const auto p = paper_plant();
    for (double dt : {1e-6, 1e-5}) {
        const auto d = zoh(p, dt);
        sloop_test::mp_matrix m = sloop_test::mp_matrix::Zero(3, 3);
        m.topLeftCorner(2, 2) = sloop_test::to_mp(p.A) * sloop_test::mp(dt);
        m.topRightCorner(2, 1) = sloop_test::to_mp(p.B) * sloop_test::mp(dt);
        const auto ref = sloop_test::mp_expm(m);
        INFO("dt = " << dt);
        CHECK(sloop_test::max_rel_error(d.A, ref.topLeftCorner(2, 2)) < 1e-12);
        CHECK(sloop_test::max_rel_error(d.B, ref.topRightCorner(2, 1)) < 1e-12);
    }
}

TEST_CASE("zoh of the paper's plant at long sample times, where Ad has decayed", "[zoh][stiff][decayed]") {
    // Issue 14: at dt = 0.1 s the slow pole has decayed to e^-34 and the fast
    // one to nothing; at dt = 1.05 s every entry of Ad is below 1e-156. The
    // former squaring of exp - I held these entries only to ulps of 1:
    // errors 4e-9 and 100 %. One-ulp changes of the input move them by at
    // most 3e-14 and 2e-13 (measured at 256 bits); allowance 1e-12.
    sloop_test::use_mp_precision();
    const auto p = paper_plant();
    for (double dt : {0.1, 1.05}) {
        const auto d = zoh(p, dt);
        sloop_test::mp_matrix m = sloop_test::mp_matrix::Zero(3, 3);
        m.topLeftCorner(2, 2) = sloop_test::to_mp(matrix<double, 2, 2>(p.A * dt));
        m.topRightCorner(2, 1) = sloop_test::to_mp(vector<double, 2>(p.B * dt));
        const auto ref = sloop_test::mp_expm(m);
        INFO("dt = " << dt << ", Ad =\n" << d.A);
        CHECK(sloop_test::max_rel_error(d.A, ref.topLeftCorner(2, 2)) < 1e-12);
        CHECK(sloop_test::max_rel_error(d.B, ref.topRightCorner(2, 1)) < 1e-12);
    }
}

TEST_CASE("zoh keeps the DC gain of a stable plant", "[zoh]") {
    const auto p = paper_plant();
    const auto d = zoh(p, 1e-6);
    const double dc_c = (-p.C * p.A.inverse() * p.B)(0, 0);
    const double dc_d = (d.C * (matrix<double, 2, 2>::Identity() - d.A).inverse() * d.B)(0, 0);
    CHECK(dc_d == Approx(dc_c).epsilon(1e-9));
}

TEST_CASE("tustin of a first-order lag is the bilinear recursion", "[tustin]") {
    state_space<double, 1, 1, 1> p;
    const double a = -3.0, b = 2.0, dt = 0.01;
    p.A << a;
    p.B << b;
    p.C << 1.0;
    const auto d = tustin(p, dt);
    // H(z) = b dt/2 (z + 1) / ((1 - a dt/2) z - (1 + a dt/2))
    const double pole = (1 + a * dt / 2) / (1 - a * dt / 2);
    CHECK(d.A(0, 0) == Approx(pole).epsilon(1e-15));
    const double hz1 = (d.C * (matrix<double, 1, 1>::Identity() - d.A).inverse() * d.B + d.D)(0, 0);
    CHECK(hz1 == Approx(-b / a).epsilon(1e-13));  // z = 1 maps to s = 0
    const double hzm1 = (d.C * (-matrix<double, 1, 1>::Identity() - d.A).inverse() * d.B + d.D)(0, 0);
    CHECK(std::abs(hzm1) < 1e-14);  // z = -1 maps to s = infinity
}

TEST_CASE("discretization rejects bad sample times and singular Tustin", "[errors]") {
    const auto p = paper_plant();
    CHECK_THROWS_WITH(zoh(p, 0.0), Catch::Contains("sample time"));
    CHECK_THROWS_AS(zoh(p, -1e-6), std::invalid_argument);
    CHECK_THROWS_AS(zoh(p, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    state_space<double, 1, 1, 1> q;
    q.A << 200.0;  // pole at s = 2/dt for dt = 0.01
    CHECK_THROWS_WITH(tustin(q, 0.01), Catch::Contains("singular"));
}
}  // namespace sim_discretize_test
