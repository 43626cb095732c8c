// d2c as the inverse of exact ZOH: closed forms for diagonal models, round
// trips on the paper's stiff plant, and a clear error where no real log exists.

#include <catch2/catch.hpp>

#include <sloop/ident/convert.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>

namespace ident_convert_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
state_space<double, 2, 1, 1> paper_plant() {
    state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -1.9512e7, -57018;
    p.B << 0.00591, -333.55;
    p.C << 1, 0;
    return p;
}
}  // namespace

TEST_CASE("d2c of a diagonal model matches the scalar closed form", "[ident][d2c]") {
    discrete_state_space<double, 2, 1, 1> d;
    d.A << 0.9, 0, 0, 0.3;
    d.B << 0.2, -0.5;
    d.C << 1, 1;
    d.dt = 0.01;
    const auto c = d2c(d);
    // ZOH of a' = a x + b u: ad = e^(a dt), bd = b (ad - 1) / a
    for (int k = 0; k < 2; ++k) {
        const double a = std::log(d.A(k, k)) / d.dt;
        CHECK(c.A(k, k) == Approx(a).epsilon(1e-13));
        CHECK(c.B(k) == Approx(d.B(k) * a / (d.A(k, k) - 1.0)).epsilon(1e-13));
    }
    CHECK(std::abs(c.A(0, 1)) < 1e-12);
    CHECK(std::abs(c.A(1, 0)) < 1e-12);
}

TEST_CASE("d2c inverts zoh on the paper's plant (stiff, badly scaled)", "[ident][d2c]") {
    const auto p = paper_plant();
    for (double dt : {1e-6, 2e-6, 1e-5, 1e-4}) {
        CAPTURE(dt);
        const auto back = d2c(c2d(p, dt));
        // entries span 1e-3 .. 2e7; relative agreement per entry (observed ~1e-10)
        CHECK(back.A(0, 0) == Approx(0.0).margin(1e-6));
        CHECK(back.A(0, 1) == Approx(1.0).epsilon(1e-8));
        CHECK(back.A(1, 0) == Approx(-1.9512e7).epsilon(1e-8));
        CHECK(back.A(1, 1) == Approx(-57018).epsilon(1e-8));
        CHECK(back.B(0) == Approx(0.00591).epsilon(1e-8));
        CHECK(back.B(1) == Approx(-333.55).epsilon(1e-8));
        const auto again = c2d(back, dt);
        CHECK((again.A - c2d(p, dt).A).cwiseAbs().maxCoeff() < 1e-12);
    }
}

TEST_CASE("d2c of a rotation with complex poles round-trips", "[ident][d2c]") {
    state_space<double, 3, 2, 1> c;
    c.A << -1, 4, 0, -4, -1, 0, 0, 0, -0.5;
    c.B << 1, 0, 0, 1, 1, -1;
    c.C << 1, 2, 3;
    const auto back = d2c(c2d(c, 0.1));
    CHECK((back.A - c.A).cwiseAbs().maxCoeff() < 1e-11);
    CHECK((back.B - c.B).cwiseAbs().maxCoeff() < 1e-11);
}

TEST_CASE("d2c refuses a real pole at z <= 0", "[ident][d2c][errors]") {
    discrete_state_space<double, 2, 1, 1> d;
    d.A << 0.5, 0, 0, -0.4;
    d.B << 1, 1;
    d.C << 1, 1;
    d.dt = 1e-3;
    CHECK_THROWS_AS(d2c(d), std::domain_error);
    CHECK_THROWS_WITH(d2c(d), Catch::Contains("no real logarithm"));
    d.A(1, 1) = 0.0;
    CHECK_THROWS_AS(d2c(d), std::domain_error);
    d.A(1, 1) = 0.4;
    d.dt = 0.0;
    CHECK_THROWS_AS(d2c(d), std::invalid_argument);
}

TEST_CASE("d2c says why a mode that decayed below rounding cannot be recovered", "[ident][d2c][errors]") {
    // Issue 14: the paper's fast pole (-56674 rad/s) decays to e^-283 over
    // dt = 5 ms and to e^-567 over 10 ms. Ad then carries no trace of it; its
    // eigenvalue comes out as rounding noise of either sign. The former d2c
    // threw "no real logarithm" for a noise eigenvalue <= 0, returned NaN
    // poles at 5 ms and wrong ones (-311 and -4647 rad/s) at 10 ms.
    const auto p = paper_plant();
    for (double dt : {1e-3, 5e-3, 1e-2, 0.1}) {
        CAPTURE(dt);
        const auto d = c2d(p, dt);
        CHECK_THROWS_AS(d2c(d), std::domain_error);
        CHECK_THROWS_WITH(d2c(d), Catch::Contains("decayed below rounding") && Catch::Contains("shorter sample time"));
    }
    // A model given directly with the eigenvalue -1.9e-16 (what an unbalanced
    // eigensolver reported for such a mode): the same explanation, not "no
    // real logarithm", and the message names the eigenvalue.
    discrete_state_space<double, 2, 1, 1> d;
    d.A << 0.5, 1.0, 0.0, -1.9e-16;
    d.B << 1, 1;
    d.C << 1, 0;
    d.dt = 0.01;
    CHECK_THROWS_WITH(d2c(d), Catch::Contains("-1.9e-16") && Catch::Contains("decayed below rounding"));
}

TEST_CASE("d2c recovers a fast pole that decayed to 5e-13 but not below rounding", "[ident][d2c]") {
    // At dt = 0.5 ms the fast pole decays to e^-28 = 4.9e-13 per sample,
    // twenty times the rounding level of Ad (2.4e-14): still recoverable.
    // Rounding of a few ulps of ||Ad|| in that eigenvalue moves the logarithm
    // by eps ||Ad|| / z ~ 4e-4, a pole error of up to 4e-4 / dt ~ 0.9 rad/s to
    // first order; observed 1.5e-3 (fast) and 2.4e-3 rad/s (slow). The
    // allowance, 0.05 rad/s, is 20 times the observed error.
    const auto p = paper_plant();
    const auto back = d2c(c2d(p, 5e-4));
    const Eigen::EigenSolver<matrix<double, 2, 2>> truth(p.A, false), got(back.A, false);
    std::array<double, 2> t{truth.eigenvalues()(0).real(), truth.eigenvalues()(1).real()};
    std::array<double, 2> g{got.eigenvalues()(0).real(), got.eigenvalues()(1).real()};
    std::sort(t.begin(), t.end());
    std::sort(g.begin(), g.end());
    CHECK(g[0] == Approx(t[0]).margin(0.05));  // -56674 rad/s
    CHECK(g[1] == Approx(t[1]).margin(0.05));  // -344 rad/s
}

TEST_CASE("observable coordinates put the paper's plant back in its Table 1 form", "[ident][d2c]") {
    const auto p = paper_plant();
    state_space<double, 2, 1, 1> q = p;  // scramble the coordinates with T
    matrix<double, 2, 2> t;
    t << 2.0, 1e-4, -3.0, 5e-5;
    q.A = t * p.A * t.inverse();
    q.B = t * p.B;
    q.C = p.C * t.inverse();
    const auto r = observable_coordinates(q);
    CHECK(r.A(0, 1) == Approx(1.0).epsilon(1e-9));
    CHECK(r.A(1, 0) == Approx(-1.9512e7).epsilon(1e-9));
    CHECK(r.A(1, 1) == Approx(-57018).epsilon(1e-9));
    CHECK(r.B(0) == Approx(0.00591).epsilon(1e-9));
    CHECK(r.B(1) == Approx(-333.55).epsilon(1e-9));
    CHECK(r.C(0) == Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(r.C(1)) < 1e-12);
}
}  // namespace ident_convert_test
