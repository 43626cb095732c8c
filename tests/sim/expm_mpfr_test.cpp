// Seeded randomized property test of expm and zoh against MPFR: 360
// matrices of sizes 2, 3 and 7 (expm 280, zoh 80) in four families (normal,
// stiff over 6+ decades, badly scaled, decayed to e^-100 .. e^-600), each
// compared entry by entry with the exponential of the same double matrix at
// 256 bits. The allowed error of an entry is set by how far that entry moves
// when the input is rounded, that is when the nonzero entries of the matrix
// move by one ulp (see one_ulp_sensitivity). An algorithm that works from a
// rounded input cannot promise less; one that loses relative accuracy (the
// former I + f squaring gave 0 for an entry of 1.9e-45, a relative error of
// 1) fails by many orders of magnitude. Each family prints its worst errors.
#include <sloop/blocks/state_space.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/sim/expm.hpp>

#include <catch2/catch.hpp>

#include <mpreal.h>
#include <unsupported/Eigen/MPRealSupport>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace sim_expm_mpfr_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

using mp = mpfr::mpreal;
using mp_matrix = Eigen::Matrix<mp, Eigen::Dynamic, Eigen::Dynamic>;

constexpr double eps = std::numeric_limits<double>::epsilon();

// exp(a) by a Taylor series on x = a / 2^s with ||x|| <= 1/64, to the degree
// where 64^-k / k! falls below 2^-(precision + 8), evaluated by
// Paterson-Stockmeyer (blocks of 6 powers: a third of the products of term
// by term), then s squarings. At 256 bits the squarings leave far more than
// double precision (checked against 512 bits on every family while this test
// was written: agreement to 1e-66).
mp_matrix mp_expm(const mp_matrix& a) {
    const Eigen::Index n = a.rows();
    mp norm = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
        mp col = 0;
        for (Eigen::Index i = 0; i < n; ++i) col += mpfr::abs(a(i, j));
        norm = mpfr::max(norm, col);
    }
    long s = 0;
    if (norm > 0) {
        long e = 0;
        mpfr_get_d_2exp(&e, norm.mpfr_srcptr(), MPFR_RNDN);
        s = std::max(0L, e + 6);
    }
    const mp_matrix x = a / mpfr::pow(mp(2), static_cast<int>(s));
    // degree: the first k with 64^-k / k! < 2^-(precision + 8)
    const double target = (static_cast<double>(mp::get_default_prec()) + 8.0) * std::log(2.0);
    int degree = 1;
    for (double lg = std::log(64.0); lg < target; lg += std::log(64.0) + std::log(degree + 1.0)) ++degree;
    constexpr int block = 6;
    std::vector<mp_matrix> power(block + 1);  // x^0 .. x^block
    power[0] = mp_matrix::Identity(n, n);
    for (int j = 1; j <= block; ++j) power[static_cast<std::size_t>(j)] = power[static_cast<std::size_t>(j) - 1] * x;
    // sum_k x^k / k! = sum_b x^(6b) q_b(x), Horner over the blocks b
    const int blocks = degree / block + 1;
    mp_matrix sum = mp_matrix::Zero(n, n);
    for (int b = blocks - 1; b >= 0; --b) {
        mp_matrix q = mp_matrix::Zero(n, n);
        mp coeff = 1;
        for (int k = 1; k <= block * b; ++k) coeff /= k;  // 1 / (6b)!
        for (int j = 0; j < block && block * b + j <= degree; ++j) {
            if (j > 0) coeff /= block * b + j;
            q += coeff * power[static_cast<std::size_t>(j)];
        }
        sum = b == blocks - 1 ? q : (sum * power[block] + q).eval();
    }
    for (long i = 0; i < s; ++i) sum = (sum * sum).eval();
    return sum;
}

template <class Derived>
mp_matrix to_mp(const Eigen::MatrixBase<Derived>& m) {
    mp_matrix out(m.rows(), m.cols());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = mp(m(i, j));
    return out;
}

// Portable draws: std::normal_distribution is not the same on every standard
// library, mt19937_64's raw output is.
struct rng {
    std::mt19937_64 g;
    explicit rng(std::uint64_t seed) : g(seed) {}
    double uniform() { return static_cast<double>(g() >> 11) * 0x1p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double normal() {
        const double u1 = 1.0 - uniform(), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }
    bool coin() { return (g() >> 63) != 0; }
};

// How far each entry of exp(a) moves, relative to itself, when the nonzero
// entries of a move by one ulp (2^-52 relative; exact zeros are structure and
// stay). Up to 3x3 this is the first-order worst case over the signs,
// sum_kl |d exp(a)_ij / d a_kl| |a_kl| 2^-52, each derivative by a difference
// quotient with step 2^-80. For 7x7 (49 more exponentials per case would cost
// seconds) it is sampled: a (1 + ~u), which moves every eigenvalue by its own
// relative amount, and two random-sign draws, the largest change kept. The
// moved exponentials are computed at 160 bits: their rounding (below 2^-120
// after the squarings) is 2^-40 of the differences measured.
mp_matrix one_ulp_sensitivity(const Eigen::MatrixXd& a, const mp_matrix& ref, rng& r) {
    struct precision_scope {
        mpfr_prec_t saved = mp::get_default_prec();
        precision_scope() { mp::set_default_prec(160); }
        ~precision_scope() { mp::set_default_prec(saved); }
    } scope;
    const Eigen::Index n = a.rows();
    mp_matrix sens = mp_matrix::Zero(n, n);
    auto add = [&](const mp_matrix& moved, const mp& scale) {
        for (Eigen::Index k = 0; k < ref.size(); ++k)
            if (ref.data()[k] != 0)
                sens.data()[k] += mpfr::abs((moved.data()[k] - ref.data()[k]) / ref.data()[k]) * scale;
    };
    if (n <= 3) {
        const mp h = mpfr::pow(mp(2), -80);
        const mp_matrix base = to_mp(a);
        for (Eigen::Index k = 0; k < a.size(); ++k) {
            if (a.data()[k] == 0.0) continue;  // exact zeros stay zero: structure is not rounded
            mp_matrix moved = base;
            moved.data()[k] *= 1 + h;
            add(mp_expm(moved), mpfr::pow(mp(2), -52) / h);
        }
        return sens;
    }
    for (int draw = 0; draw < 3; ++draw) {
        Eigen::MatrixXd p = a;
        for (Eigen::Index k = 0; k < p.size(); ++k) {
            const double away = p.data()[k] > 0.0 ? 1e300 : -1e300;
            if (p.data()[k] != 0.0) p.data()[k] = std::nextafter(p.data()[k], draw == 0 || r.coin() ? away : -away);
        }
        mp_matrix one = mp_matrix::Zero(n, n);
        std::swap(one, sens);
        add(mp_expm(to_mp(p)), mp(1));
        for (Eigen::Index k = 0; k < sens.size(); ++k) sens.data()[k] = mpfr::max(sens.data()[k], one.data()[k]);
    }
    return sens;
}

struct tally {
    double entrywise = 0.0;  // max |got - ref| / |ref| over entries
    double normwise = 0.0;   // max |got - ref| / max |ref|
    double ratio = 0.0;      // max error / (sensitivity + eps), entrywise
    double sensitivity = 0.0;
    int cases = 0;
};

// Entrywise check of got against ref with the one-ulp sensitivity as the
// yardstick. Entries below DBL_MIN are measured against DBL_MIN: subnormals
// have only absolute accuracy.
template <class Derived>
void compare(const Eigen::MatrixBase<Derived>& got, const mp_matrix& ref, const mp_matrix& sens, tally& t,
             double allowed_ratio) {
    const double floor = std::numeric_limits<double>::min();
    mp big = 0;
    for (Eigen::Index k = 0; k < ref.size(); ++k) big = mpfr::max(big, mpfr::abs(ref.data()[k]));
    for (Eigen::Index i = 0; i < ref.rows(); ++i)
        for (Eigen::Index j = 0; j < ref.cols(); ++j) {
            const mp diff = mpfr::abs(mp(got(i, j)) - ref(i, j));
            const double rel = (diff / mpfr::max(mpfr::abs(ref(i, j)), mp(floor))).toDouble();
            const double s = sens(i, j).toDouble();
            const double ratio = rel / (s + eps);
            t.entrywise = std::max(t.entrywise, rel);
            t.normwise = std::max(t.normwise, (diff / mpfr::max(big, mp(floor))).toDouble());
            t.ratio = std::max(t.ratio, ratio);
            t.sensitivity = std::max(t.sensitivity, s);
            INFO("entry (" << i << ", " << j << "): got " << got(i, j) << ", exact " << ref(i, j).toDouble()
                           << ", relative error " << rel << ", one-ulp sensitivity " << s);
            CHECK(ratio <= allowed_ratio);
        }
    ++t.cases;
}

enum class family { normal, stiff, badly_scaled, decayed };

const char* name(family f) {
    switch (f) {
        case family::normal: return "normal";
        case family::stiff: return "stiff";
        case family::badly_scaled: return "badly scaled";
        case family::decayed: return "decayed";
    }
    return "";
}

// An upper (quasi-)triangular matrix with the given real parts on the
// diagonal, a complex pair in the leading 2x2 block when asked, couplings of
// the size of the neighbouring eigenvalues.
template <int N>
matrix<double, N, N> triangular(const vector<double, N>& re, bool pair, rng& r) {
    matrix<double, N, N> t = matrix<double, N, N>::Zero();
    for (int i = 0; i < N; ++i) t(i, i) = re(i);
    for (int i = 0; i < N; ++i)
        for (int j = i + 1; j < N; ++j) t(i, j) = r.normal() * std::sqrt(std::abs(re(i) * re(j)));
    if (pair && N >= 2) {
        const double w = std::abs(re(0)) * r.uniform(0.1, 2.0);
        t(1, 1) = t(0, 0);
        t(0, 1) = w;
        t(1, 0) = -w;
    }
    return t;
}

template <int N>
matrix<double, N, N> similarity(const matrix<double, N, N>& t, rng& r) {
    matrix<double, N, N> v;
    for (int k = 0; k < N * N; ++k) v.data()[k] = r.normal();
    v += 2.0 * matrix<double, N, N>::Identity();  // keeps the eigenvector basis moderately conditioned
    return v * t * v.inverse();
}

template <int N>
matrix<double, N, N> draw(family f, rng& r) {
    using M = matrix<double, N, N>;
    M a;
    switch (f) {
        case family::normal: {
            const double scale = std::pow(10.0, r.uniform(-2.0, 1.0));
            for (int k = 0; k < N * N; ++k) a.data()[k] = scale * r.normal();
            break;
        }
        case family::stiff: {
            // real parts from -10^lo to -10^(lo + 6..7), log-spaced; half the
            // cases keep the triangular structure (decoupled modes), half are
            // full (modes mixed by a similarity).
            vector<double, N> re;
            const double lo = r.uniform(-1.0, 1.0), span = r.uniform(6.0, 7.0);
            for (int i = 0; i < N; ++i) re(i) = -std::pow(10.0, lo + span * (N == 1 ? 0.0 : double(i) / (N - 1)));
            if (r.coin()) re.reverseInPlace();
            const M t = triangular<N>(re, r.coin(), r);
            a = r.coin() ? t : similarity<N>(t, r);
            break;
        }
        case family::badly_scaled: {
            M m;
            const double scale = std::pow(10.0, r.uniform(-1.0, 1.0));
            for (int k = 0; k < N * N; ++k) m.data()[k] = scale * r.normal();
            vector<double, N> d;
            for (int i = 0; i < N; ++i) d(i) = std::pow(10.0, r.uniform(-4.0, 4.0));
            a = d.asDiagonal() * m * d.cwiseInverse().asDiagonal();  // entries from 1e-8 to 1e8
            break;
        }
        case family::decayed: {
            // every mode decayed to e^-100 .. e^-600 (entries stay above DBL_MIN)
            const double shift = r.uniform(100.0, 600.0);
            if (r.coin()) {
                for (int k = 0; k < N * N; ++k) a.data()[k] = 3.0 * r.normal();
                a -= shift * M::Identity();
            } else {
                vector<double, N> re;
                for (int i = 0; i < N; ++i) re(i) = -shift * std::pow(10.0, r.uniform(0.0, 2.0));
                re(0) = -shift;
                const M t = triangular<N>(re, r.coin(), r);
                a = r.coin() ? t : similarity<N>(t, r);
            }
            break;
        }
    }
    return a;
}

// Allowed error over the one-ulp sensitivity. For 7x7 the sensitivity is a
// lower estimate of the componentwise condition (sampled signs where the
// worst case lines every sign up, a factor up to about the square root of
// the entry count, 7 for 7x7); up to 3x3 it is the first-order worst case,
// but the algorithm's own rounding adds a few ulps of its own where the
// problem is perfectly conditioned, and scaling and squaring is normwise, not
// componentwise, backward stable: on full stiff matrices its rounding grows
// like 2^s ulps while a one-ulp change of a large entry can move a slow
// entry less. The worst ratio measured over these families is 36 (zoh, 7x7,
// decayed, where the sensitivity is sampled; at most 11 where it is exact);
// 128 leaves a margin, while the former I + f squaring failed 745 of these
// checks, by ratios up to 2e14.
constexpr double allowed_ratio = 128.0;

template <int N>
void sweep_expm(family f, int cases, std::uint64_t seed) {
    rng r(seed);
    tally t;
    for (int c = 0; c < cases; ++c) {
        const matrix<double, N, N> a = draw<N>(f, r);
        const mp_matrix ref = mp_expm(to_mp(a));
        const mp_matrix sens = one_ulp_sensitivity(Eigen::MatrixXd(a), ref, r);
        INFO(name(f) << " case " << c << ", a =\n" << a);
        compare(expm(a), ref, sens, t, allowed_ratio);
    }
    // The sweep's summary (docs/loop.md's table): printed with the assertion under -s.
    INFO("expm " << N << "x" << N << " " << name(f) << ": " << t.cases << " cases, max entrywise relative error "
                 << t.entrywise << ", max error / norm " << t.normwise << ", max one-ulp sensitivity "
                 << t.sensitivity << ", max error / (sensitivity + eps) " << t.ratio);
    CHECK(t.ratio <= allowed_ratio);
}

// zoh: Ad and Bd are blocks of exp([A B; 0 0] dt); the reference takes the
// same double products A dt, B dt that zoh forms.
template <int Nx>
void sweep_zoh(family f, int cases, std::uint64_t seed) {
    rng r(seed);
    tally t;
    for (int c = 0; c < cases; ++c) {
        state_space<double, Nx, 1, 1> p;
        p.A = draw<Nx>(f, r);
        for (int i = 0; i < Nx; ++i) p.B(i) = r.normal() * std::pow(10.0, r.uniform(-3.0, 3.0));
        p.C.setOnes();
        const double dt = std::pow(10.0, r.uniform(-1.0, 0.5));
        matrix<double, Nx + 1, Nx + 1> m = matrix<double, Nx + 1, Nx + 1>::Zero();
        m.template topLeftCorner<Nx, Nx>() = p.A * dt;
        m.template topRightCorner<Nx, 1>() = p.B * dt;
        const mp_matrix ref = mp_expm(to_mp(m));
        const mp_matrix sens = one_ulp_sensitivity(Eigen::MatrixXd(m), ref, r);
        const auto d = zoh(p, dt);
        INFO(name(f) << " case " << c << ", dt = " << dt << ", A =\n" << p.A << "\nB = " << p.B.transpose());
        matrix<double, Nx + 1, Nx + 1> got = matrix<double, Nx + 1, Nx + 1>::Identity();
        got.template topLeftCorner<Nx, Nx>() = d.A;
        got.template topRightCorner<Nx, 1>() = d.B;
        got.template bottomLeftCorner<1, Nx>().setZero();
        compare(got, ref, sens, t, allowed_ratio);
    }
    INFO("zoh Nx = " << Nx << " " << name(f) << ": " << t.cases << " cases, max entrywise relative error "
                     << t.entrywise << ", max error / norm " << t.normwise << ", max error / (sensitivity + eps) "
                     << t.ratio);
    CHECK(t.ratio <= allowed_ratio);
}

constexpr family families[] = {family::normal, family::stiff, family::badly_scaled, family::decayed};

}  // namespace

TEST_CASE("expm against MPFR over random normal, stiff, badly scaled and decayed matrices", "[expm][mpfr][random]") {
    mp::set_default_prec(256);
    std::uint64_t seed = 14;
    for (family f : families) {
        sweep_expm<2>(f, 30, ++seed);
        sweep_expm<3>(f, 30, ++seed);
        sweep_expm<7>(f, 10, ++seed);
    }
}

TEST_CASE("zoh against MPFR over random plants and sample times", "[zoh][mpfr][random]") {
    mp::set_default_prec(256);
    std::uint64_t seed = 1400;
    for (family f : families) {
        sweep_zoh<2>(f, 15, ++seed);
        sweep_zoh<6>(f, 5, ++seed);
    }
}
}  // namespace sim_expm_mpfr_test
