// expm against closed forms, a Taylor series at tiny norms, and a 256-bit
// reference on stiff and badly scaled matrices (the paper's plant).
#include <sloop/sim/expm.hpp>

#include <catch2/catch.hpp>
#include <mp_reference.hpp>
#include <paper_fixture.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace sim_expm_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using sloop_test::max_rel_error;
using sloop_test::mp_expm;
using sloop_test::to_mp;

namespace {
constexpr double eps = std::numeric_limits<double>::epsilon();

template <int N>
matrix<double, N, N> taylor(const matrix<double, N, N>& a) {
    matrix<double, N, N> sum = matrix<double, N, N>::Identity();
    matrix<double, N, N> term = sum;
    for (int k = 1; k < 30; ++k) {
        term = (term * a / k).eval();
        sum += term;
    }
    return sum;
}
}  // namespace

TEST_CASE("expm matches the Taylor series at tiny norms", "[expm]") {
    for (double scale : {1e-9, 1e-6, 1e-3, 1e-2}) {
        matrix<double, 4, 4> a;
        a << 0.3, -0.7, 0.1, 0.9, 0.5, 0.2, -0.4, 0.6, -0.8, 0.1, 0.7, -0.2, 0.4, 0.3, -0.5, 0.1;
        a *= scale;
        // At these norms 30 Taylor terms are exact to rounding: a tight, independent answer.
        const auto e = expm(a);
        CHECK((e - taylor<4>(a)).norm() <= 8 * eps);
    }
}

TEST_CASE("expm of a rotation generator is the rotation", "[expm]") {
    for (double w : {0.5, 3.0, 40.0, 1000.0}) {
        matrix<double, 2, 2> a;
        a << 0, w, -w, 0;
        matrix<double, 2, 2> expected;
        expected << std::cos(w), std::sin(w), -std::sin(w), std::cos(w);
        // squaring s times amplifies rounding by about 2^s = w / 5.4
        CHECK((expm(a) - expected).norm() <= 50 * eps * std::max(1.0, w));
    }
}

TEST_CASE("expm of a nilpotent matrix is its finite series", "[expm]") {
    matrix<double, 3, 3> n;
    n << 0, 2, -3, 0, 0, 5, 0, 0, 0;
    const matrix<double, 3, 3> expected = matrix<double, 3, 3>::Identity() + n + n * n / 2.0;
    CHECK((expm(n) - expected).norm() <= 16 * eps * expected.norm());
}

TEST_CASE("expm of a diagonalizable matrix follows its eigenvalues", "[expm]") {
    matrix<double, 3, 3> v;
    v << 1, 1, 0, 0, 1, 1, 1, 0, 1;  // exact inverse below
    matrix<double, 3, 3> vinv;
    vinv << 0.5, -0.5, 0.5, 0.5, 0.5, -0.5, -0.5, 0.5, 0.5;
    REQUIRE((v * vinv - matrix<double, 3, 3>::Identity()).norm() == 0.0);
    const vector<double, 3> lambda(-1.0, -20.0, 2.5);
    const matrix<double, 3, 3> a = v * lambda.asDiagonal() * vinv;
    const matrix<double, 3, 3> expected = v * lambda.array().exp().matrix().asDiagonal() * vinv;
    CHECK((expm(a) - expected).norm() <= 200 * eps * expected.norm());
}

TEST_CASE("expm on the paper's stiff plant against a 256-bit reference", "[expm][stiff]") {
    sloop_test::use_mp_precision();
    const matrix<double, 2, 2> a = sloop_test::paper_plant().A;  // poles -344 and -56674 rad/s
    for (double dt : {1e-7, 1e-6, 1e-5, 1e-4, 1e-3}) {
        const matrix<double, 2, 2> m = a * dt;
        const auto got = expm(m);
        const double err = max_rel_error(got, mp_expm(to_mp(m)));
        INFO("dt = " << dt << ", worst elementwise relative error " << err);
        CHECK(err < 1e-13);
    }
}

TEST_CASE("expm stays accurate on much stiffer, badly scaled matrices", "[expm][stiff]") {
    sloop_test::use_mp_precision();
    // Companion form of poles -1 and -1e9 (entries from 1 to 1e9), and a
    // 3x3 with a fast mode at -1e10 coupled to slow ones.
    matrix<double, 2, 2> a;
    a << 0, 1, -1e9, -1e9 - 1;
    matrix<double, 3, 3> b;
    b << -1, 1e3, 0, 0, -2, 1e-3, 5e9, 0, -1e10;
    for (double t : {1e-10, 1e-8, 1e-6, 1e-3, 1e-2}) {
        const matrix<double, 2, 2> ma = a * t;
        const matrix<double, 3, 3> mb = b * t;
        const double ea = max_rel_error(expm(ma), mp_expm(to_mp(ma)), 1e-6);
        const double eb = max_rel_error(expm(mb), mp_expm(to_mp(mb)), 1e-6);
        INFO("t = " << t << ": errors " << ea << ", " << eb);
        // Entries below 1e-6 of the largest are held to an absolute error of a
        // few ulps of the largest; the others to a few ulps of themselves.
        // Squaring exp(a) - I rather than exp(a) is what keeps the slow modes
        // near rounding: plain squaring loses 2^s ulps (1e-8 at t = 1e-2).
        CHECK(ea < 5e-14);
        CHECK(eb < 1e-14);
        // Every entry, the small ones too (1e-9 of the largest here), to a few
        // hundred ulps of itself: these entries are as well conditioned as the
        // large ones (a one-ulp change of the input moves them by < 6e-16).
        // The former squaring of exp(a) - I held them only to ulps of the
        // largest entry (errors 7e-11 and 4e-9 relative).
        const double fa = max_rel_error(expm(ma), mp_expm(to_mp(ma)));
        const double fb = max_rel_error(expm(mb), mp_expm(to_mp(mb)));
        INFO("every entry: " << fa << ", " << fb);
        CHECK(fa < 5e-14);
        CHECK(fb < 5e-14);
    }
}

// The cases of issue 14: every mode decayed, so that every entry of exp(a) is
// tiny. exp(a) - I is then -I plus rounding, and squaring it (the former code)
// gave 0 or wrong leading digits for the off-diagonal entries.
TEST_CASE("expm keeps relative accuracy when every mode has decayed", "[expm][decayed]") {
    SECTION("upper triangular, eigenvalues -100 and -120: closed form") {
        matrix<double, 2, 2> a;
        a << -100, 1, 0, -120;
        const auto e = expm(a);
        // (e^-100 - e^-120) / 20 = -e^-100 expm1(-20) / 20, each factor to an ulp
        const double e01 = -std::exp(-100.0) * std::expm1(-20.0) / 20.0;
        REQUIRE(e01 == Approx(1.860037984176594e-45).epsilon(1e-14));
        // The relative condition of e^x is |x| (120 ulps here); an error of
        // eight times that is the allowance. The former code gave e01 = 0.
        const double tol = 8 * 120 * eps;
        CHECK(std::abs(e(0, 1) - e01) <= tol * e01);
        CHECK(std::abs(e(0, 0) - std::exp(-100.0)) <= tol * std::exp(-100.0));
        CHECK(std::abs(e(1, 1) - std::exp(-120.0)) <= tol * std::exp(-120.0));
        CHECK(e(1, 0) == 0.0);
    }
    SECTION("eigenvalues -110 +- 10j, normal and non-normal: closed form") {
        matrix<double, 2, 2> r;
        r << -110, 10, -10, -110;  // exp = e^-110 [cos 10, sin 10; -sin 10, cos 10]
        const double c = std::exp(-110.0) * std::cos(10.0), s = std::exp(-110.0) * std::sin(10.0);
        matrix<double, 2, 2> expected;
        expected << c, s, -s, c;
        // V r V^-1 with V = [1 1; 0 1] is exact in doubles: [-120 20; -10 -100]
        matrix<double, 2, 2> n;
        n << -120, 20, -10, -100;
        matrix<double, 2, 2> expected_n;
        expected_n << c - s, 2 * s, -s, c + s;
        // Conditions: 110 ulps from the decay, |10 tan 10| = 6.5 and
        // |10 / tan 10| = 15 ulps from the angle, 2.9 from c - s; allowance
        // eight times 130 ulps. The former code: 68 % and 100 % errors.
        const double tol = 8 * 130 * eps;
        const auto e = expm(r), en = expm(n);
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
                CAPTURE(i, j, e(i, j), expected(i, j), en(i, j), expected_n(i, j));
                CHECK(std::abs(e(i, j) - expected(i, j)) <= tol * std::abs(expected(i, j)));
                CHECK(std::abs(en(i, j) - expected_n(i, j)) <= tol * std::abs(expected_n(i, j)));
            }
    }
}

namespace {
// A 7x7 with real eigenvalues -71 .. -1.8e6 (log-spaced) and couplings of
// the size of the neighbouring eigenvalues, upper triangular.
matrix<double, 7, 7> spread_triangular() {
    matrix<double, 7, 7> t = matrix<double, 7, 7>::Zero();
    for (int i = 0; i < 7; ++i) t(i, i) = -71.0 * std::pow(1.8e6 / 71.0, i / 6.0);
    for (int i = 0; i < 7; ++i)
        for (int j = i + 1; j < 7; ++j) t(i, j) = std::sin(7.0 * i + j) * std::sqrt(t(i, i) * t(j, j));
    return t;
}
}  // namespace

TEST_CASE("expm of a 7x7 with eigenvalues from -71 to -1.8e6 against a 256-bit reference", "[expm][decayed][stiff]") {
    sloop_test::use_mp_precision();
    const matrix<double, 7, 7> t = spread_triangular();
    // Triangular, the modes stay decoupled: one-ulp changes of the nonzero
    // entries move the entries of exp by 1e-16 to 2.3e-10 relative (sampled
    // at 256 bits), the slow ones least; entries below 1e-250 of the largest
    // (the fast modes, e^-1.8e6) are held absolutely. Observed 8.4e-14, the
    // former code 100 %.
    const double et = max_rel_error(expm(t), mp_expm(to_mp(t)), 1e-250);
    // Full: the same modes mixed by a similarity (condition 12). Now a
    // one-ulp change of the input moves the entries by up to 1.9e-10, so no
    // method can promise much more; observed 1.6e-10 (SciPy on the issue's
    // 7x7: 6.9e-10), the former code 124 %.
    matrix<double, 7, 7> v;
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j) v(i, j) = (i == j ? 2.0 : 0.0) + std::cos(1.0 + i + 3.0 * j);
    const matrix<double, 7, 7> full = v * t * v.inverse();
    const double ef = max_rel_error(expm(full), mp_expm(to_mp(full)));
    INFO("triangular " << et << ", full " << ef);
    CHECK(et < 1e-12);
    CHECK(ef < 1e-9);
}

TEST_CASE("expm in float follows the double result", "[expm]") {
    matrix<float, 2, 2> a;
    a << -1.0f, 0.5f, 0.25f, -2.0f;
    const matrix<double, 2, 2> ref = expm(a.cast<double>().eval());
    const matrix<float, 2, 2> got = expm(a);
    CHECK((got.cast<double>() - ref).norm() <= 4 * std::numeric_limits<float>::epsilon() * ref.norm());
}

TEST_CASE("expm rejects non-finite input", "[expm][errors]") {
    matrix<double, 2, 2> a = matrix<double, 2, 2>::Zero();
    a(0, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(expm(a), Catch::Contains("non-finite"));
    a(0, 1) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(expm(a), std::domain_error);
}

TEST_CASE("expm of a dynamic-size matrix (fixed maximum) agrees with the fixed-size one", "[expm][dynamic]") {
    // The Van Loan blocks of exact_ise run on Matrix<double, Dynamic,
    // Dynamic, 0, 34, 34>, whose products and LU are plain loops rather than
    // Eigen's kernels. Both paths are compared with the 256-bit reference on
    // random normal and graded matrices, and with each other: the same
    // algorithm in a different summation order may differ by rounding only.
    sloop_test::use_mp_precision();
    using dyn = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 34, 34>;
    std::mt19937_64 g(2024);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int compared = 0;
    for (int c = 0; c < 40; ++c) {
        matrix<double, 5, 5> a;
        for (int i = 0; i < 5; ++i)
            for (int j = 0; j < 5; ++j) a(i, j) = u(g);
        if (c % 2 == 1) {  // graded: entries over eight decades, eigenvalues to about -1e4
            for (int i = 0; i < 5; ++i) {
                a.row(i) *= std::pow(10.0, 2.0 * i - 4.0);
                a(i, i) -= std::pow(10.0, i);
            }
        }
        const matrix<double, 5, 5> fixed = expm(a);
        const dyn d = expm(dyn(a));
        REQUIRE(d.rows() == 5);
        REQUIRE(d.cols() == 5);
        const auto ref = mp_expm(to_mp(a));
        const double ef = max_rel_error(fixed, ref, 1e-12), ed = max_rel_error(d, ref, 1e-12);
        INFO("case " << c << ": fixed " << ef << ", dynamic " << ed);
        CHECK(ed <= 4.0 * ef + 64.0 * eps);  // no worse than the fixed path beyond rounding
        CHECK(ed < 1e-11);
        ++compared;
    }
    CHECK(compared == 40);
    // and a 2x2 inside the same 34x34 maximum
    matrix<double, 2, 2> s = sloop_test::paper_plant().A;
    s.row(1) *= 1e-4;
    const dyn ds = expm(dyn(s));
    CHECK(max_rel_error(ds, mp_expm(to_mp(s))) < 1e-13);
    CHECK_THROWS_AS(expm(dyn(2, 3)), std::invalid_argument);
}
}  // namespace sim_expm_test
