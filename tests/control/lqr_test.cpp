// LQR, discrete LQR and the steady-state Kalman gain (issue 12, item 2),
// against closed forms (scalar Riccati equations), scipy.linalg's
// solve_continuous_are / solve_discrete_are (values recorded below,
// printed by /usr/bin/python3 with scipy 1.10), and seeded random systems
// (normal, stiff, badly scaled) checked by their Riccati residual and the
// stability of the closed loop.
#include <sloop/control/lqr.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

namespace control_lqr_test {  // the names of this file stay its own in a unity build

using namespace sloop;

TEST_CASE("scalar Riccati equations against their closed forms", "[control][lqr]") {
    for (const double a : {-3.0, -0.1, 0.0, 0.5, 2.0}) {
        for (const double b : {0.3, 1.0, 4.0}) {
            const double q = 2.0, r = 0.7;
            // continuous: 2 a x - b^2 x^2 / r + q = 0, the positive root.
            const double xc = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
            const auto c = lqr<1, 1>(matrix<double, 1, 1>::Constant(a), matrix<double, 1, 1>::Constant(b),
                                     matrix<double, 1, 1>::Constant(q), matrix<double, 1, 1>::Constant(r));
            CHECK(c.X(0, 0) == Approx(xc).epsilon(1e-12));
            CHECK(c.K(0, 0) == Approx(b * xc / r).epsilon(1e-12));
            // discrete: b^2 x^2 + (r - a^2 r - q b^2) x - q r = 0, the positive root.
            const double p1 = r - a * a * r - q * b * b;
            const double xd = (-p1 + std::sqrt(p1 * p1 + 4.0 * b * b * q * r)) / (2.0 * b * b);
            const auto d = dlqr<1, 1>(matrix<double, 1, 1>::Constant(a), matrix<double, 1, 1>::Constant(b),
                                      matrix<double, 1, 1>::Constant(q), matrix<double, 1, 1>::Constant(r));
            CHECK(d.X(0, 0) == Approx(xd).epsilon(1e-12));
            CHECK(d.K(0, 0) == Approx(a * b * xd / (r + b * b * xd)).epsilon(1e-12));
        }
    }
}

TEST_CASE("lqr and dlqr agree with scipy on a 3-state, 2-input system", "[control][lqr]") {
    matrix<double, 3, 3> A, Ad, Q;
    matrix<double, 3, 2> B, Bd;
    matrix<double, 2, 2> R;
    A << 0, 1, 0, 0, 0, 1, -2, -3, -1.5;
    B << 0, 0, 1, 0, 0, 1;
    Q = vector<double, 3>(10.0, 1.0, 0.1).asDiagonal();
    R << 1, 0.2, 0.2, 2;
    Ad << 1.1, 0.2, 0, 0, 0.9, 0.3, 0.05, 0, 0.7;
    Bd << 0.1, 0, 0, 0.2, 0.05, 0.1;
    const auto c = lqr<3, 2>(A, B, Q, R);
    const double xc[9] = {7.9873024560105748, 2.7695541460254542, 0.58228973328828437, 2.7695541460254542, 1.9015217345072171,
                          0.48626581650048128, 0.58228973328828437, 0.48626581650048128, 0.27341469468055962};
    const double kc[6] = {2.7666583394863529, 1.8907093396501724, 0.46829015003308705, 0.014479032695506912,
                          0.054061974285223392, 0.089878332336971109};
    const auto d = dlqr<3, 2>(Ad, Bd, Q, R);
    const double xd[9] = {46.799445641238307, 14.829290197183493, 3.96666658404523, 14.829290197183493, 11.282173378042549,
                          4.7729320148138434, 3.96666658404523, 4.7729320148138434, 3.5189744146858941};
    const double kd[6] = {3.2932868463698615, 1.3184465461822132, 0.38192354343034157, 0.66592248974557755,
                          0.87387713266720413, 0.56207670084860173};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            CHECK(c.X(i, j) == Approx(xc[3 * i + j]).epsilon(1e-11));
            CHECK(d.X(i, j) == Approx(xd[3 * i + j]).epsilon(1e-11));
        }
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j) {
            CHECK(c.K(i, j) == Approx(kc[3 * i + j]).epsilon(1e-11));
            CHECK(d.K(i, j) == Approx(kd[3 * i + j]).epsilon(1e-11));
        }
    CHECK(c.residual < 1e-14);
    CHECK(d.residual < 1e-14);
}

TEST_CASE("random systems: the Riccati equation holds and the closed loop is stable", "[control][lqr][property]") {
    std::mt19937 rng(1212);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_c = 0.0, worst_d = 0.0;
    for (int trial = 0; trial < 150; ++trial) {
        const int kind = trial % 3;  // normal, stiff (modes 1e-2 .. 1e3), badly scaled (states 1e-4 .. 1e4)
        matrix<double, 4, 4> A, T = matrix<double, 4, 4>::Identity();
        matrix<double, 4, 2> B;
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) A(i, j) = g(rng);
            for (int j = 0; j < 2; ++j) B(i, j) = g(rng);
        }
        if (kind == 1) {
            const vector<double, 4> s(1e-2, 1.0, 30.0, 1e3);
            A = s.asDiagonal() * A;
        }
        matrix<double, 4, 4> L = matrix<double, 4, 4>::Zero();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j <= i; ++j) L(i, j) = g(rng);
        matrix<double, 4, 4> Q = L * L.transpose() + 0.1 * matrix<double, 4, 4>::Identity();
        matrix<double, 4, 4> X0;
        if (kind == 2) {
            // States in units 1e-4 .. 1e4 apart: x = T x0, the same problem in
            // other units. Its solution is T^-T X0 T^-1 (a second route).
            for (int i = 0; i < 4; ++i) T(i, i) = std::pow(10.0, 4.0 * u(rng));
            matrix<double, 2, 2> R0;
            R0 << 1.5, 0.1, 0.1, 1.0;
            X0 = lqr<4, 2>(A, B, Q, R0).X;
            const matrix<double, 4, 4> Ti = T.inverse();
            A = T * A * Ti;
            B = T * B;
            Q = Ti.transpose() * Q * Ti;
            const auto scaled = lqr<4, 2>(A, B, Q, R0);
            const matrix<double, 4, 4> want = Ti.transpose() * X0 * Ti;
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j)
                    CHECK(scaled.X(i, j) == Approx(want(i, j)).epsilon(1e-8).margin(1e-12 * want.cwiseAbs().maxCoeff()));
        }
        matrix<double, 2, 2> R;
        R << 1.0 + std::abs(g(rng)), 0.1, 0.1, 0.5 + std::abs(g(rng));
        const auto c = lqr<4, 2>(A, B, Q, R);
        worst_c = std::max(worst_c, c.residual);
        const Eigen::EigenSolver<matrix<double, 4, 4>> ec(A - B * c.K, false);
        CHECK(ec.eigenvalues().real().maxCoeff() < 0.0);
        // The same plant sampled (first order, dt small against the modes) for dlqr.
        const double dt = kind == 1 ? 1e-4 : 1e-2;
        const matrix<double, 4, 4> Ad = matrix<double, 4, 4>::Identity() + dt * A;
        const auto d = dlqr<4, 2>(Ad, matrix<double, 4, 2>(dt * B), Q, R);
        worst_d = std::max(worst_d, d.residual);
        const Eigen::EigenSolver<matrix<double, 4, 4>> ed(Ad - dt * B * d.K, false);
        CHECK(ed.eigenvalues().cwiseAbs().maxCoeff() < 1.0);
        INFO("trial " << trial << " kind " << kind);
        CHECK(c.residual < 1e-9);
        CHECK(d.residual < 1e-9);
    }
    INFO("worst residuals: lqr " << worst_c << ", dlqr " << worst_d);
    CHECK(worst_c < 1e-9);
}

TEST_CASE("kalman_gain is the dual of dlqr and makes the predictor stable", "[control][lqr][kalman]") {
    matrix<double, 2, 2> A, W;
    matrix<double, 1, 2> C;
    matrix<double, 1, 1> V;
    A << 1.0, 0.01, -0.5, 0.98;
    C << 1.0, 0.0;
    W << 1e-4, 0.0, 0.0, 1e-3;
    V << 1e-2;
    const auto k = kalman_gain<2, 1>(A, C, W, V);
    // P = A P A' - A P C'(C P C' + V)^-1 C P A' + W, with L = A P C'(C P C' + V)^-1.
    const matrix<double, 2, 2> P = k.P;
    const matrix<double, 2, 1> Lw = A * P * C.transpose() / (C * P * C.transpose() + V)(0, 0);
    CHECK((k.L - Lw).cwiseAbs().maxCoeff() < 1e-14 * Lw.cwiseAbs().maxCoeff());
    const matrix<double, 2, 2> rhs = A * P * A.transpose() - Lw * (C * P * A.transpose()) + W;
    CHECK((rhs - P).cwiseAbs().maxCoeff() < 1e-12 * P.cwiseAbs().maxCoeff());
    const Eigen::EigenSolver<matrix<double, 2, 2>> e(A - k.L * C, false);
    CHECK(e.eigenvalues().cwiseAbs().maxCoeff() < 1.0);
}

TEST_CASE("bad weights and unstabilizable systems are refused with a sentence", "[control][lqr][errors]") {
    const matrix<double, 1, 1> one = matrix<double, 1, 1>::Ones(), zero = matrix<double, 1, 1>::Zero();
    CHECK_THROWS_WITH((lqr<1, 1>(one, one, one, zero)), Catch::Contains("lqr: R must be positive definite"));
    CHECK_THROWS_WITH((dlqr<1, 1>(one, one, -one, one)), Catch::Contains("dlqr: Q must be positive semidefinite"));
    CHECK_THROWS_WITH((lqr<1, 1>(matrix<double, 1, 1>::Constant(std::nan("")), one, one, one)),
                      Catch::Contains("lqr: A(0) = nan, expected a finite entry"));
    // An unstable mode no input reaches: no stabilizing solution.
    matrix<double, 2, 2> A;
    A << 2.0, 0.0, 0.0, -1.0;
    const matrix<double, 2, 1> B(0.0, 1.0);
    CHECK_THROWS_AS((lqr<2, 1>(A, B, matrix<double, 2, 2>::Identity(), one)), std::domain_error);
    matrix<double, 2, 2> Ad;
    Ad << 1.5, 0.0, 0.0, 0.5;
    CHECK_THROWS_WITH((dlqr<2, 1>(Ad, B, matrix<double, 2, 2>::Identity(), one)),
                      Catch::Contains("dlqr: the Riccati equation has no stabilizing solution"));
}

}  // namespace control_lqr_test
