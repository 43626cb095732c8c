// expm against closed forms, a Taylor series at tiny norms, and a 256-bit
// reference on stiff and badly scaled matrices (the paper's plant).
#include <sloop/sim/expm.hpp>

#include <catch2/catch.hpp>
#include <mp_reference.hpp>

#include <cmath>
#include <limits>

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
    matrix<double, 2, 2> a;
    a << 0, 1, -1.9512e7, -57018;  // poles -344 and -56674 rad/s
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
    }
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
