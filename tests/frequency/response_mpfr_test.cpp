// The frequency response against 256-bit MPFR references: the stiff Table 1
// plant continuous and ZOH-sampled up to pi/dt, and random 4- and 6-state
// plants through the Hessenberg path (a dense solve in MPFR is the reference).
#include <sloop/frequency/response.hpp>

#include "mp_reference.hpp"
#include "paper_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

namespace frequency_response_mpfr_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using cd = std::complex<double>;
using sloop_test::mp;
using sloop_test::mp_matrix;

namespace {

double rel(cd got, cd want) { return std::abs(got - want) / std::abs(want); }

// Complex arithmetic on 256-bit reals: just enough for a dense solve.
struct mpc {
    mp re, im;
};
mpc operator+(const mpc& a, const mpc& b) { return {a.re + b.re, a.im + b.im}; }
mpc operator-(const mpc& a, const mpc& b) { return {a.re - b.re, a.im - b.im}; }
mpc operator*(const mpc& a, const mpc& b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
mpc operator/(const mpc& a, const mpc& b) {
    const mp d = b.re * b.re + b.im * b.im;
    return {(a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d};
}
mp mabs(const mpc& a) { return mpfr::sqrt(a.re * a.re + a.im * a.im); }

// c (x I - a)^{-1} b + d by dense Gaussian elimination with partial
// pivoting in MPFR: a different algorithm, at 256 bits.
cd mp_transfer(const mp_matrix& a, const mp_matrix& b, const mp_matrix& c, const mp& d, const mpc& x) {
    const Eigen::Index n = a.rows();
    std::vector<std::vector<mpc>> m(static_cast<std::size_t>(n), std::vector<mpc>(static_cast<std::size_t>(n + 1)));
    for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = 0; j < n; ++j) m[i][j] = {-a(i, j), mp(0)};
        m[i][i] = m[i][i] + x;
        m[i][n] = {b(i, 0), mp(0)};
    }
    for (Eigen::Index k = 0; k < n; ++k) {
        Eigen::Index p = k;
        for (Eigen::Index i = k + 1; i < n; ++i)
            if (mabs(m[i][k]) > mabs(m[p][k])) p = i;
        std::swap(m[k], m[p]);
        for (Eigen::Index i = k + 1; i < n; ++i) {
            const mpc l = m[i][k] / m[k][k];
            for (Eigen::Index j = k; j <= n; ++j) m[i][j] = m[i][j] - l * m[k][j];
        }
    }
    std::vector<mpc> v(static_cast<std::size_t>(n));
    for (Eigen::Index i = n - 1; i >= 0; --i) {
        mpc acc = m[i][n];
        for (Eigen::Index j = i + 1; j < n; ++j) acc = acc - m[i][j] * v[j];
        v[i] = acc / m[i][i];
    }
    mpc y{d, mp(0)};
    for (Eigen::Index i = 0; i < n; ++i) y = y + mpc{c(0, i), mp(0)} * v[i];
    return {y.re.toDouble(), y.im.toDouble()};
}

// The MPFR response of a plant, continuous (dt = 0) or ZOH-sampled at dt.
template <int N>
cd mp_plant(const state_space<double, N, 1, 1>& p, double w, double dt = 0.0) {
    sloop_test::use_mp_precision(256);
    const mp_matrix a = sloop_test::to_mp(p.A), b = sloop_test::to_mp(p.B), c = sloop_test::to_mp(p.C);
    if (dt == 0.0) return mp_transfer(a, b, c, mp(p.D(0, 0)), {mp(0), mp(w)});
    mp_matrix aug = mp_matrix::Zero(N + 1, N + 1);
    aug.topLeftCorner(N, N) = a * mp(dt);
    aug.topRightCorner(N, 1) = b * mp(dt);
    const mp_matrix e = sloop_test::mp_expm(aug);
    const mp th = mp(w) * mp(dt);
    const mpc z{mpfr::cos(th), mpfr::sin(th)};
    const mpc d = mpc{mp(p.D(0, 0)), mp(0)} / z;  // the loop reads D one sample late
    const cd core = mp_transfer(e.topLeftCorner(N, N), e.topRightCorner(N, 1), c, mp(0), z);
    return core + cd(d.re.toDouble(), d.im.toDouble());
}

}  // namespace

TEST_CASE("the Table 1 plant: continuous and ZOH responses against 256-bit MPFR", "[frequency][mpfr]") {
    const auto p = sloop_test::paper_plant();
    double worst_c = 0.0, worst_d = 0.0, worst_e = 0.0;
    for (double w = 1.0; w < 1e9; w *= 3.7) worst_c = std::max(worst_c, rel(plant_transfer(p, w), mp_plant(p, w)));
    for (double dt : {1e-5, 1e-6, 1e-7}) {
        const double top = std::numbers::pi / dt;
        for (double w = 1.0; w < top; w *= 2.9) worst_d = std::max(worst_d, rel(plant_transfer(p, w, dt), mp_plant(p, w, dt)));
        worst_d = std::max(worst_d, rel(plant_transfer(p, top, dt), mp_plant(p, top, dt)));
        // The evaluation alone, on the double ZOH model it is given.
        const auto d = zoh(p, dt);
        for (double w = 1.0; w < top; w *= 2.9) {
            const double th = w * dt;
            const cd ref = mp_transfer(sloop_test::to_mp(d.A), sloop_test::to_mp(d.B), sloop_test::to_mp(d.C), mp(0),
                                       {mpfr::cos(mp(th)), mpfr::sin(mp(th))});
            worst_e = std::max(worst_e, rel(plant_transfer(p, w, dt), ref));
        }
    }
    INFO("continuous worst " << worst_c << ", sampled worst " << worst_d << ", evaluation of the ZOH model " << worst_e);
    CHECK(worst_c < 1e-14);
    // The ZOH model itself (double expm of a stiff matrix) sets this floor.
    CHECK(worst_d < 1e-10);
    // Also a floor: z and the ZOH poles of a slow mode both sit near 1, and
    // z I - Ad cancels their leading digits (3.4e-5 apart at dt = 1e-7).
    CHECK(worst_e < 2e-12);
}

TEST_CASE("Hessenberg path: random 4- and 6-state plants against MPFR dense solves", "[frequency][mpfr]") {
    std::mt19937_64 rng(20261218);
    std::normal_distribution<double> g(0.0, 1.0);
    double worst = 0.0, worst_d = 0.0;
    const auto run = [&](auto p) {
        p.A.setZero();
        for (int i = 0; i < p.A.rows(); ++i)
            for (int j = 0; j < p.A.cols(); ++j) p.A(i, j) = g(rng);
        p.A.diagonal().array() -= 3.0;
        for (int i = 0; i < p.B.rows(); ++i) p.B(i) = g(rng);
        for (int i = 0; i < p.C.cols(); ++i) p.C(i) = g(rng);
        p.D(0, 0) = 0.25 * g(rng);
        for (double w : {0.01, 0.5, 2.0, 30.0, 1e4}) {
            worst = std::max(worst, rel(plant_transfer(p, w), mp_plant(p, w)));
            if (w <= std::numbers::pi / 0.01) worst_d = std::max(worst_d, rel(plant_transfer(p, w, 0.01), mp_plant(p, w, 0.01)));
        }
    };
    for (int k = 0; k < 5; ++k) {
        run(state_space<double, 4, 1, 1>{});
        run(state_space<double, 6, 1, 1>{});
    }
    INFO("continuous worst " << worst << ", sampled worst " << worst_d);
    CHECK(worst < 1e-14);
    // The double expm of the ZOH model sets the sampled floor.
    CHECK(worst_d < 1e-11);
}

}  // namespace frequency_response_mpfr_test
