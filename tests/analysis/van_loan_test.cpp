// van_loan_gramian (cost/van_loan.hpp), the finite-horizon Gramian
// W(h) = integral_0^h exp(A't) c'c exp(At) dt and F = exp(A h) that the exact
// ISE walks with (issue 16, item 5). Checked against the scalar closed form
// and, on seeded random matrices (normal, stiff, badly scaled), against the
// identity A'W + W A = F' c'c F - c'c, which holds for every A and h and
// shares no code with Van Loan's block exponential.
#include <sloop/cost/van_loan.hpp>
#include <sloop/sim/expm.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace analysis_van_loan_test {  // the names of this file stay its own in a unity build

using namespace sloop;

TEST_CASE("the scalar Gramian is c^2 (exp(2 a h) - 1) / (2 a)", "[cost][van_loan]") {
    for (const double a : {-3e3, -2.0, -1e-3, 0.5, 4.0}) {
        for (const double h : {1e-6, 1e-3, 0.3, 2.0}) {
            const double c = 1.7;
            const auto g = van_loan_gramian<1>(matrix<double, 1, 1>::Constant(a), matrix<double, 1, 1>::Constant(c), h);
            const double want = c * c * std::expm1(2.0 * a * h) / (2.0 * a);
            CHECK(g.W(0, 0) == Approx(want).epsilon(1e-13));
            CHECK(g.F(0, 0) == Approx(std::exp(a * h)).epsilon(1e-14));
        }
    }
    // a = 0: the integral of c^2 over h.
    const auto z = van_loan_gramian<1>(matrix<double, 1, 1>::Zero(), matrix<double, 1, 1>::Constant(2.0), 0.25);
    CHECK(z.W(0, 0) == Approx(1.0).epsilon(1e-15));
    CHECK_THROWS_WITH(van_loan_gramian<1>(matrix<double, 1, 1>::Zero(), matrix<double, 1, 1>::Ones(), -1.0),
                      Catch::Contains("van_loan_gramian: h"));
}

TEST_CASE("random matrices: A'W + WA = F'c'cF - c'c, F = expm(A h), W symmetric", "[cost][van_loan][property]") {
    std::mt19937 rng(1605);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 120; ++trial) {
        const int kind = trial % 3;  // normal, stiff (rates 1 .. 1e4), badly scaled (similarity 1e-3 .. 1e3)
        matrix<double, 4, 4> A;
        matrix<double, 1, 4> c;
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) A(i, j) = g(rng);
            c(i) = g(rng);
        }
        A -= 2.5 * matrix<double, 4, 4>::Identity();  // mostly stable, some not
        if (kind == 1) A = vector<double, 4>(1.0, 30.0, 1e3, 1e4).asDiagonal() * A;
        if (kind == 2) {
            const vector<double, 4> t(std::pow(10.0, 3.0 * u(rng)), std::pow(10.0, 3.0 * u(rng)), 1.0,
                                      std::pow(10.0, 3.0 * u(rng)));
            A = t.asDiagonal() * A * t.cwiseInverse().asDiagonal();
            c = c * t.cwiseInverse().asDiagonal();
        }
        const double h = kind == 1 ? 1e-3 : std::pow(10.0, 2.0 * u(rng) - 1.0);
        const auto gm = van_loan_gramian<4>(A, c, h);
        const matrix<double, 4, 4> cc = c.transpose() * c;
        const matrix<double, 4, 4> lhs = A.transpose() * gm.W + gm.W * A;
        const matrix<double, 4, 4> rhs = gm.F.transpose() * cc * gm.F - cc;
        const double scale = (A.cwiseAbs() * gm.W.cwiseAbs()).maxCoeff() + (gm.F.transpose() * cc * gm.F).cwiseAbs().maxCoeff() +
                             cc.cwiseAbs().maxCoeff();
        INFO("trial " << trial << " kind " << kind << " h " << h);
        CHECK((lhs - rhs).cwiseAbs().maxCoeff() <= 1e-11 * scale);
        CHECK((gm.W - gm.W.transpose()).cwiseAbs().maxCoeff() <= 1e-14 * gm.W.cwiseAbs().maxCoeff());
        // F from Van Loan's doubling against sim/expm.hpp: two approximations
        // of exp(A h), equal to the conditioning of the badly scaled cases
        // (measured worst 1.1e-11 of the largest entry), with a floor for the
        // cases where every mode has decayed below 1e-300.
        const matrix<double, 4, 4> e = expm(matrix<double, 4, 4>(A * h));
        CHECK((gm.F - e).cwiseAbs().maxCoeff() <= 1e-9 * e.cwiseAbs().maxCoeff() + 1e-300);
    }
}

}  // namespace analysis_van_loan_test
