// Routh-Hurwitz and Jury against textbook examples with known root counts,
// against the numeric roots (companion-matrix eigenvalues), and the cases of
// issues 14 and 17 (special cases, scaling, hand-built bad polynomials).
// routh_property_test.cpp holds the randomized sweep.
#include <catch2/catch.hpp>

#include "roots_to_coefficients.hpp"

#include <sloop/analysis/jury.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>

#include <Eigen/Eigenvalues>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace analysis_routh_hurwitz_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

struct counts {
    int rhp = 0, on_axis = 0, inside = 0;
};

// Roots of a polynomial (highest first) from its companion matrix.
template <std::size_t M>
counts numeric_counts(const std::array<double, M>& c) {
    const int n = static_cast<int>(M) - 1;
    Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
    for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
    for (int i = 0; i < n; ++i) comp(i, n - 1) = -c[M - 1 - static_cast<std::size_t>(i)] / c[0];
    const Eigen::VectorXcd r = comp.eigenvalues();
    counts k;
    for (int i = 0; i < n; ++i) {
        const double scale = std::max(1.0, std::abs(r(i)));
        if (r(i).real() > 1e-7 * scale) ++k.rhp;
        else if (std::abs(r(i).real()) <= 1e-7 * scale) ++k.on_axis;
        if (std::abs(r(i)) < 1.0 - 1e-9) ++k.inside;
    }
    return k;
}

// Coefficients of prod (s - r_i), highest first.
template <std::size_t M>
std::array<double, M> from_roots(const std::vector<std::complex<double>>& roots) {
    const auto c = sloop_test::coefficients_of_roots(roots);
    std::array<double, M> out{};
    for (std::size_t i = 0; i < M; ++i) out[i] = c[i].real();
    return out;
}

}  // namespace

TEST_CASE("Routh-Hurwitz: zero in the first column (epsilon method)", "[routh]") {
    // Ogata / Nise: s^5 + 2s^4 + 2s^3 + 4s^2 + 11s + 10, two roots in the RHP.
    const std::array<double, 6> p{1, 2, 2, 4, 11, 10};
    const auto r = routh_hurwitz(p);
    CHECK(r.epsilon_used);
    CHECK(r.rhp == 2);
    CHECK(r.on_axis == 0);
    CHECK(numeric_counts(p).rhp == 2);
}

TEST_CASE("Routh-Hurwitz: row of zeros (auxiliary polynomial)", "[routh]") {
    // Nise, ex. 6.5: s^5 + 7s^4 + 6s^3 + 42s^2 + 8s + 56 = (s + 7)(s^2 + 2)(s^2 + 4):
    // four roots on the axis, none in the RHP.
    const std::array<double, 6> p{1, 7, 6, 42, 8, 56};
    const auto r = routh_hurwitz(p);
    CHECK(r.auxiliary_used);
    CHECK(r.rhp == 0);
    CHECK(r.on_axis == 4);
    CHECK_FALSE(r.stable);
    // s^4 + 1: zero row at once, roots at 45 degrees: 2 RHP, 0 on axis.
    const auto q = routh_hurwitz(std::array<double, 5>{1, 0, 0, 0, 1});
    CHECK(q.rhp == 2);
    CHECK(q.on_axis == 0);
    // (s^2 + 1)(s - 1)(s + 2): aux row and one RHP root.
    const auto pr = from_roots<5>({{0, 1}, {0, -1}, {1, 0}, {-2, 0}});
    const auto rr = routh_hurwitz(pr);
    CHECK(rr.rhp == 1);
    CHECK(rr.on_axis == 2);
}

TEST_CASE("Routh-Hurwitz: negative leading coefficient, roots at zero, degree drop", "[routh]") {
    const auto a = routh_hurwitz(std::array<double, 4>{-1, -6, -11, -6});  // -(s+1)(s+2)(s+3)
    CHECK(a.stable);
    const auto b = routh_hurwitz(std::array<double, 4>{1, 1, 0, 0});  // s^2 (s + 1)
    CHECK(b.on_axis == 2);
    CHECK(b.rhp == 0);
    CHECK_FALSE(b.stable);
    const auto c = routh_hurwitz(std::array<double, 4>{0, 1, 3, 2});  // leading zero dropped
    CHECK(c.degree == 2);
    CHECK(c.stable);
    // Table entries of s^3 + 2s^2 + 3s + 4 (hand computed): row s^1 = (2*3 - 4)/2 = 1.
    const auto d = routh_hurwitz(std::array<double, 4>{1, 2, 3, 4});
    CHECK(d.table[2][0] == Approx(1.0));
    CHECK(d.table[3][0] == Approx(4.0));
    CHECK(d.stable);
}

TEST_CASE("Routh-Hurwitz agrees with numeric roots on polynomials built from roots", "[routh]") {
    using c = std::complex<double>;
    const std::vector<std::vector<c>> sets = {
        {{-1, 0}, {-2, 3}, {-2, -3}, {-0.5, 0}, {-7, 0}},
        {{0.3, 0}, {-2, 3}, {-2, -3}, {-0.5, 0}, {-7, 0}},
        {{-1, 0}, {0.2, 5}, {0.2, -5}, {-4, 0}, {3, 0}},
        {{-1e3, 0}, {-2, 0}, {-9e4, 0}, {-50, 400}, {-50, -400}},
        {{1, 1}, {1, -1}, {2, 2}, {2, -2}, {-1, 0}},
    };
    for (const auto& s : sets) {
        const auto p = from_roots<6>(s);
        const auto r = routh_hurwitz(p);
        const auto n = numeric_counts(p);
        CHECK(r.rhp == n.rhp);
        CHECK(r.on_axis == n.on_axis);
        CHECK(r.stable == (n.rhp == 0 && n.on_axis == 0));
    }
}

TEST_CASE("Jury agrees with numeric roots", "[jury]") {
    using c = std::complex<double>;
    const std::vector<std::vector<c>> sets = {
        {{0.5, 0}, {-0.3, 0.4}, {-0.3, -0.4}, {0.99, 0}},
        {{0.5, 0}, {-0.3, 0.4}, {-0.3, -0.4}, {1.01, 0}},
        {{0.9, 0.43}, {0.9, -0.43}, {0.0, 0}, {-0.2, 0}},
        {{0.999999, 0}, {0.1, 0}, {0.2, 0.1}, {0.2, -0.1}},
    };
    for (const auto& s : sets) {
        const auto p = from_roots<5>(s);
        bool inside = true;
        for (auto z : s) inside = inside && std::abs(z) < 1.0;
        CHECK(jury(p).stable == inside);
        CHECK((numeric_counts(p).inside == 4) == jury(p).stable);
    }
    CHECK_FALSE(jury(std::array<double, 3>{1, 0, 1}).stable);  // roots +-j on the circle
}

TEST_CASE("Routh-Hurwitz counts on the special cases of issue 14 (item 4)", "[routh]") {
    // Each gave wrong counts from the epsilon method (a tiny epsilon cancels
    // later, or a row that should be zero is not): truth by construction.
    const auto a = routh_hurwitz(std::array<double, 6>{1, 0, 0, 2, 0, 1});  // s^5 + 2 s^2 + 1
    CHECK(a.rhp == 2);
    CHECK(a.on_axis == 0);
    CHECK(a.epsilon_used);
    CHECK(numeric_counts(std::array<double, 6>{1, 0, 0, 2, 0, 1}).rhp == 2);
    const std::array<double, 7> b6{1, 4, 1, 4, 3, 3, 1};
    const auto b = routh_hurwitz(b6);
    CHECK(b.rhp == 2);
    CHECK(b.on_axis == 0);
    CHECK(numeric_counts(b6).rhp == 2);
    // (s + 1)^2 (s^2 + 4)(s^2 + 9)(s^4 + s^3 + 2 s^2 + 2 s + 3): four roots on
    // the axis, the quartic's two in the right half-plane (it alone: (2, 0)).
    std::vector<double> p{1};
    auto times = [&p](std::vector<double> f) {
        std::vector<double> r(p.size() + f.size() - 1, 0.0);
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = 0; j < f.size(); ++j) r[i + j] += p[i] * f[j];
        p = r;
    };
    for (const auto& f : std::vector<std::vector<double>>{{1, 1}, {1, 1}, {1, 0, 4}, {1, 0, 9}, {1, 1, 2, 2, 3}}) times(f);
    std::array<double, 11> d10{};
    std::copy(p.begin(), p.end(), d10.begin());
    const auto c = routh_hurwitz(d10);
    CHECK(c.rhp == 2);
    CHECK(c.on_axis == 4);
    CHECK(c.auxiliary_used);
    CHECK_FALSE(c.stable);
    const auto q = routh_hurwitz(std::array<double, 5>{1, 1, 2, 2, 3});
    CHECK(q.rhp == 2);
    CHECK(q.on_axis == 0);
    // the display table shows the zero row replaced by the auxiliary derivative:
    // the row of s^4 (index 6) is 4 times the s^4 coefficients of the row above
    CHECK(c.table[7][0] == Approx(4.0 * c.table[6][0]));
}

TEST_CASE("Routh-Hurwitz is scale-free (issue 14 item 7)", "[routh]") {
    // 1e200 (s + 1)^3 overflowed the table and answered unstable.
    const auto a = routh_hurwitz(std::array<double, 4>{1e200, 3e200, 3e200, 1e200});
    CHECK(a.stable);
    CHECK(a.rhp == 0);
    const auto t = routh_hurwitz(std::array<double, 4>{1e-300, 3e-300, 3e-300, 1e-300});
    CHECK(t.stable);
    // the epsilon case scaled by 1e300 and 1e-300 keeps its two right roots
    for (double k : {1e300, 1e-300, 0x1p1000, 0x1p-1070}) {
        std::array<double, 6> e{1, 2, 2, 4, 11, 10};
        for (auto& v : e) v *= k;
        const auto r = routh_hurwitz(e);
        INFO("scale " << k);
        CHECK(r.rhp == 2);
        CHECK(r.on_axis == 0);
    }
    // table entries are in the caller's scale: row s^1 of s^3 + 2s^2 + 3s + 4 is 1
    const auto d = routh_hurwitz(std::array<double, 4>{0x1p600, 0x1p601, 3 * 0x1p600, 0x1p602});
    CHECK(d.table[2][0] == Approx(0x1p600));
}

TEST_CASE("Routh-Hurwitz and Jury reject bad hand-built polynomials (issue 17)", "[routh][jury][errors]") {
    // A degree past the capacity read and wrote past the table (ASan); -1 was "stable".
    polynomial<5> big;
    big.degree = 7;
    CHECK_THROWS_WITH(routh_hurwitz(big), Catch::Matchers::Contains("routh_hurwitz: degree = 7") &&
                                              Catch::Matchers::Contains("<= 5"));
    CHECK_THROWS_AS(jury(big), std::invalid_argument);
    polynomial<5> neg;
    neg.degree = -1;
    CHECK_THROWS_WITH(routh_hurwitz(neg), Catch::Matchers::Contains("degree = -1"));
    CHECK_THROWS_AS(jury(neg), std::invalid_argument);
    CHECK_THROWS_AS(neg.trim(), std::invalid_argument);
    // NaN compares false with everything: a table of NaN has no sign change
    polynomial<3> nan;
    nan.degree = 3;
    nan.c = {NAN, NAN, NAN, NAN};
    CHECK_THROWS_WITH(routh_hurwitz(nan), Catch::Matchers::Contains("c[0] = nan"));
    CHECK_THROWS_AS(jury(nan), std::invalid_argument);
    polynomial<3> inf;
    inf.degree = 3;
    inf.c = {1, 2, std::numeric_limits<double>::infinity(), 1};
    CHECK_THROWS_WITH(routh_hurwitz(inf), Catch::Matchers::Contains("c[2] = inf"));
    CHECK_THROWS_AS(routh_hurwitz(std::array<double, 3>{1, NAN, 1}), std::invalid_argument);
    // the zero polynomial: every z is a root, no verdict (jury answered "stable")
    CHECK_THROWS_AS(jury(std::array<double, 3>{0, 0, 0}), std::domain_error);
    CHECK_THROWS_AS(routh_hurwitz(std::array<double, 3>{0, 0, 0}), std::domain_error);
    polynomial<4> zero;
    zero.degree = 4;
    CHECK_THROWS_AS(jury(zero), std::domain_error);
    // a constant has no roots: stable, in both tests
    CHECK(jury(std::array<double, 1>{3.0}).stable);
    CHECK(routh_hurwitz(std::array<double, 1>{-2.0}).stable);
}

TEST_CASE("Jury is exact next to the unit circle", "[jury]") {
    // A root at 1 - m in a cluster (0.999, 0.998): the double recursion divides
    // by 1 - k^2 and called every m <= 1e-7 unstable. The coefficients round
    // (complex products), but a root 1e-10 inside stays inside: the cluster's
    // spacing 1e-3 keeps the rounding's effect on it near 1e-16 / 1e-6.
    using c = std::complex<double>;
    for (double m : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
        INFO("distance to the circle " << m);
        CHECK(jury(from_roots<5>({c{1 - m, 0}, c{0.999, 0}, c{0.998, 0}, c{-0.5, 0}})).stable);
        CHECK_FALSE(jury(from_roots<5>({c{1 + m, 0}, c{0.999, 0}, c{0.998, 0}, c{-0.5, 0}})).stable);
        CHECK_FALSE(jury(from_roots<5>({c{-1 - m, 0}, c{0.999, 0}, c{0.998, 0}, c{-0.5, 0}})).stable);
    }
    const auto r = jury(from_roots<4>({c{0.5, 0}, c{-0.3, 0.4}, c{-0.3, -0.4}}));
    // last / lead of z^3 - ... : the product of the roots (0.5 * 0.25) with the sign (-1)^3
    CHECK(r.reflection[0] == Approx(-0.125));
}
}  // namespace analysis_routh_hurwitz_test
