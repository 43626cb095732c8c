// Seeded randomized property test of exact_ise (issue 14): steps and PWM
// with random duty, frequency and horizon, on normal, stiff and badly scaled
// 1- and 2-state plants under P, PI, PD and PID control (ideal and filtered
// derivative), against an independent 192-bit MPFR computation.
//
// The reference shares nothing with sloop but the parameters: the closed
// loop is assembled here from the plant and gains in the textbook
// coordinates (x, z, w), the pieces of the reference are laid out by index
// from the exact values of duty and frequency (high for d_k / f seconds of
// period k, then low), and each piece is integrated through the Lyapunov
// identity d/dt (x' P x) = -(c x)^2:
//   int_0^h e^2 = es^2 h + 2 es c A^-1 (F d - d) + d' P d - (F d)' P (F d),
// with F = exp(A h) by a Taylor series with scaling and squaring and P from
// a Kronecker solve of A' P + P A + c' c = 0.
#include <catch2/catch.hpp>

#include <sloop/cost/exact_ise.hpp>
#include <sloop/loop/closed_loop.hpp>

#include <mpreal.h>
#include <unsupported/Eigen/MPRealSupport>
#include <Eigen/LU>

#include "mp_reference.hpp"
#include "paper_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace analysis_exact_ise_property_test {  // the names of this file stay its own in a unity build

namespace {

using mp = mpfr::mpreal;
using mmat = Eigen::Matrix<mp, Eigen::Dynamic, Eigen::Dynamic>;
using mvec = Eigen::Matrix<mp, Eigen::Dynamic, 1>;
constexpr double inf = std::numeric_limits<double>::infinity();

struct plant_data {
    int n = 1;
    double a[2][2] = {{0, 0}, {0, 0}};
    double b[2] = {0, 0};  // drive gain included
    double c[2] = {0, 0};
};

struct gains {
    double kp = 0, ki = 0, kd = 0, tf = 0;
};

// The closed loop at high precision: xi' = A xi + B r, e = c xi + r, and a
// state jump J dr at a reference jump (the ideal derivative's impulse).
struct mp_loop {
    mmat A;
    mvec B, J;
    mmat c;  // 1 x n
};

mp_loop assemble(const plant_data& p, const gains& g) {
    const int np = p.n;
    const bool integ = g.ki != 0.0, filt = g.kd != 0.0 && g.tf > 0.0, ideal = g.kd != 0.0 && g.tf == 0.0;
    const int n = np + int(integ) + int(filt);
    const int zi = np, wi = np + int(integ);
    mmat ap(np, np);
    mvec bp(np);
    mmat cp(1, np);
    for (int i = 0; i < np; ++i) {
        bp(i) = p.b[i];
        cp(0, i) = p.c[i];
        for (int j = 0; j < np; ++j) ap(i, j) = p.a[i][j];
    }
    // u = ku xi + lu r
    mmat ku = mmat::Zero(1, n);
    mp lu = 0;
    const mp kp = g.kp, ki = g.ki, kd = g.kd;
    mp_loop L;
    L.J = mvec::Zero(n);
    if (ideal) {
        // u = kp e + ki z + kd e', e' = -cp (ap x + bp u) between jumps
        const mp den = 1 + kd * (cp * bp)(0, 0);
        const mmat cpa = cp * ap;
        for (int j = 0; j < np; ++j) ku(0, j) = -(kp * cp(0, j) + kd * cpa(0, j)) / den;
        if (integ) ku(0, zi) = ki / den;
        lu = kp / den;
        L.J.head(np) = bp * (kd / den);
    } else {
        const mp kdf = filt ? kd / mp(g.tf) : mp(0);
        for (int j = 0; j < np; ++j) ku(0, j) = -(kp + kdf) * cp(0, j);
        if (integ) ku(0, zi) = ki;
        if (filt) ku(0, wi) = -kdf;
        lu = kp + kdf;
    }
    L.A = mmat::Zero(n, n);
    L.B = mvec::Zero(n);
    L.A.topLeftCorner(np, np) = ap;
    L.A.topRows(np) += bp * ku;
    L.B.head(np) = bp * lu;
    L.c = mmat::Zero(1, n);
    L.c.leftCols(np) = -cp;
    if (integ) {
        L.A.row(zi) = L.c;
        L.B(zi) = 1;
    }
    if (filt) {  // tf w' = e - w
        const mp tf = g.tf;
        L.A.row(wi) = L.c / tf;
        L.A(wi, wi) -= 1 / tf;
        L.B(wi) = 1 / tf;
    }
    return L;
}

// Routh's first column on the characteristic polynomial (Faddeev-LeVerrier).
bool hurwitz(const mmat& a) {
    const int n = static_cast<int>(a.rows());
    std::vector<mp> c(static_cast<std::size_t>(n + 1));
    c[0] = 1;
    mmat m = mmat::Identity(n, n);
    for (int k = 1; k <= n; ++k) {
        const mmat am = a * m;
        c[static_cast<std::size_t>(k)] = -am.trace() / k;
        m = am + c[static_cast<std::size_t>(k)] * mmat::Identity(n, n);
    }
    std::vector<std::vector<mp>> rows(2);
    for (int k = 0; k <= n; ++k) rows[static_cast<std::size_t>(k % 2)].push_back(c[static_cast<std::size_t>(k)]);
    for (int r = 2; r <= n; ++r) {
        const auto& p2 = rows[static_cast<std::size_t>(r - 2)];
        const auto& p1 = rows[static_cast<std::size_t>(r - 1)];
        if (!(p1[0] > 0)) return false;
        std::vector<mp> next;
        for (std::size_t j = 0; j + 1 < p2.size(); ++j) {
            const mp b = j + 1 < p1.size() ? p1[j + 1] : mp(0);
            next.push_back((p1[0] * p2[j + 1] - p2[0] * b) / p1[0]);
        }
        if (next.empty()) next.push_back(0);
        rows.push_back(next);
    }
    for (const auto& r : rows)
        if (!(r[0] > 0)) return false;
    return true;
}

// One constant piece: the reference is r for h seconds (h < 0: forever).
struct piece {
    mp r, h;
    bool forever = false;
};

// The ISE of the loop over the pieces, from rest; +inf (as a flag) when an
// infinite tail keeps a steady error.
struct mp_result {
    double value;
    bool infinite;
};

mp_result reference_ise(const mp_loop& L, const std::vector<piece>& pieces) {
    const mmat ainv = L.A.fullPivLu().inverse();
    const mmat P = sloop_test::mp_lyap(L.A, L.c.transpose() * L.c);
    std::vector<std::pair<mp, mmat>> cache;  // exp(A h) by duration: PWM repeats a few
    auto F = [&](const mp& h) -> const mmat& {
        for (const auto& e : cache)
            if (e.first == h) return e.second;
        cache.emplace_back(h, sloop_test::mp_expm(L.A * h));
        return cache.back().second;
    };
    mvec x = mvec::Zero(L.A.rows());
    mp r_prev = 0, sum = 0;
    for (const auto& pc : pieces) {
        x += L.J * (pc.r - r_prev);
        r_prev = pc.r;
        const mvec xss = -(ainv * L.B) * pc.r;
        const mp es = (L.c * xss)(0, 0) + pc.r;
        const mvec d = x - xss;
        if (pc.forever) {
            if (mpfr::abs(es) > mp("1e-40") * (mpfr::abs(pc.r) + 1)) return {inf, true};
            sum += (d.transpose() * P * d)(0, 0);
            break;
        }
        const mvec dh = F(pc.h) * d;
        sum += es * es * pc.h + 2 * es * (L.c * ainv * (dh - d))(0, 0) + (d.transpose() * P * d)(0, 0) -
               (dh.transpose() * P * dh)(0, 0);
        x = xss + dh;
    }
    return {sum.toDouble(), false};
}

// The pieces of a pwm over [0, T), by index from the exact duty and frequency
// (empty pieces of a duty 0 or 1 skipped; equal neighbours need no merging).
std::vector<piece> pwm_pieces(const sloop::pwm<double>& p, double T) {
    std::vector<piece> out;
    const mp f = p.frequency, hi = mp(p.offset) + mp(p.amplitude), lo = p.offset, horizon = T;
    for (long long k = 0;; ++k) {
        const mp d = p.duty_of_period(k);
        const mp t0 = mp(static_cast<double>(k)) / f, t1 = (mp(static_cast<double>(k)) + d) / f,
                 t2 = mp(static_cast<double>(k + 1)) / f;
        if (t1 > t0) out.push_back({hi, mpfr::min(t1, horizon) - t0});
        if (t1 >= horizon) break;
        if (t2 > t1) out.push_back({lo, mpfr::min(t2, horizon) - t1});
        if (t2 >= horizon) break;
    }
    return out;
}

std::vector<piece> step_pieces(const sloop::step<double>& s, double T) {
    const bool forever = std::isinf(T);
    const mp hi = mp(s.offset) + mp(s.amplitude);
    std::vector<piece> out;
    if (s.time > 0.0) {
        if (!forever && s.time >= T) return {{mp(s.offset), mp(T)}};
        out.push_back({mp(s.offset), mp(s.time)});
    }
    out.push_back({hi, forever ? mp(0) : mp(T) - mp(std::max(s.time, 0.0)), forever});
    return out;
}

template <int Np>
sloop::state_space<double, Np, 1, 1> to_plant(const plant_data& p) {
    sloop::state_space<double, Np, 1, 1> s;
    for (int i = 0; i < Np; ++i) {
        s.B(i, 0) = p.b[i];
        s.C(0, i) = p.c[i];
        for (int j = 0; j < Np; ++j) s.A(i, j) = p.a[i][j];
    }
    s.D << 0;
    return s;
}

// One random case: a plant, gains and a reference with its horizon.
struct random_case {
    int family = 0;  // 0 normal, 1 stiff, 2 badly scaled
    plant_data p;
    gains g;
    bool is_step = true;
    sloop::step<double> s;
    sloop::pwm<double> w;
    double T = 0;
};

random_case make_case(std::mt19937_64& rng, int c) {
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    auto logu = [&](double lo, double hi) { return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u01(rng)); };
    auto pick = [&](int n) { return static_cast<int>(u01(rng) * n) % n; };
    random_case rc;
    rc.family = c % 3;
    const int family = rc.family;
    plant_data& p = rc.p;
    gains& g = rc.g;
    const bool second = pick(2) == 1;
    double slow = 1.0;  // a time scale of the loop, for the horizon
    if (family == 1 && second) {
        // the paper's plant and converter, gains around its two tunings, a fast filter
        const auto pp = sloop_test::paper_plant();
        p.n = 2;
        for (int i = 0; i < 2; ++i) {
            p.b[i] = pp.B(i, 0) * sloop_test::converter;
            p.c[i] = pp.C(0, i);
            for (int j = 0; j < 2; ++j) p.a[i][j] = pp.A(i, j);
        }
        const bool nominal = pick(2) == 0;
        g.kp = (nominal ? 2.0 : sloop_test::table2_kp) * logu(0.8, 1.25);
        g.ki = (nominal ? 8.0 : sloop_test::table2_ki) * logu(0.8, 1.25);
        g.kd = (nominal ? 5.0 : sloop_test::table2_kd) * logu(0.8, 1.25);
        g.tf = pick(4) == 0 ? 0.0 : logu(1e-10, 1e-5);
        slow = nominal ? 0.3 : 2e-3;
    } else if (family == 1) {
        // a fast first-order plant under a PID with a tiny filter
        p.n = 1;
        const double a = logu(1e3, 1e6);
        p.a[0][0] = -a;
        p.b[0] = a * logu(0.5, 2.0);
        p.c[0] = 1.0;
        g.kp = logu(0.1, 10.0);
        g.ki = a * logu(0.01, 1.0);
        g.kd = logu(1e-4, 1e-1) / a * 100.0;
        g.tf = pick(3) == 0 ? 0.0 : logu(1e-3, 1e-1) / a;
        slow = 1.0 / g.ki;
    } else {
        // normal (family 0) or badly scaled (family 2: output in micrometres, huge drive gain)
        const double scale = family == 2 ? logu(1e-7, 1e-5) : 1.0;
        if (second) {
            p.n = 2;
            const double w = logu(1.0, 100.0), z = logu(0.05, 2.0);
            p.a[0][1] = 1.0;
            p.a[1][0] = -w * w;
            p.a[1][1] = -2 * z * w;
            p.b[1] = w * w * logu(0.5, 2.0) * scale;
            p.c[0] = 1.0 / scale;
            slow = 1.0 / (z * w);
        } else {
            const double a = logu(0.1, 10.0);
            p.a[0][0] = -a;
            p.b[0] = a * logu(0.5, 2.0) / scale;
            p.c[0] = scale;
            slow = 1.0 / a;
        }
        const int form = pick(5);  // P, PI, PD ideal, PID ideal, PID filtered
        g.kp = logu(0.1, 10.0);
        g.ki = (form == 1 || form >= 3) ? logu(0.1, 10.0) / slow : 0.0;
        g.kd = form >= 2 ? logu(0.01, 1.0) * slow : 0.0;
        g.tf = form == 4 ? logu(1e-3, 1e-1) * slow : 0.0;
    }
    const double amp = (pick(2) ? 1.0 : -1.0) * (family == 2 ? logu(1e-7, 1e-5) : logu(0.1, 10.0));
    const double off = pick(3) == 0 ? amp * (u01(rng) - 0.5) : 0.0;
    if (pick(2) == 0) {
        // step: often an infinite horizon (+inf without an integrator: a steady error), else finite
        rc.s = {.amplitude = amp, .time = pick(3) == 0 ? slow * u01(rng) : 0.0, .offset = off};
        rc.T = pick(5) < (g.ki != 0.0 ? 3 : 1) ? inf : slow * logu(0.2, 5.0);
    } else {
        // pwm: duties as decimals (not binary fractions) or uniform, sometimes a sequence with 0 and 1
        rc.is_step = false;
        rc.w = {.amplitude = amp, .frequency = 1.0, .offset = off};
        const double periods = 1.0 + 24.0 * u01(rng);
        rc.w.frequency = periods / (slow * logu(0.5, 4.0));
        auto duty = [&] {
            const int kind = pick(4);
            if (kind == 0) return std::round(100.0 * u01(rng)) / 100.0;
            if (kind == 1) return std::round(u01(rng));
            return u01(rng);
        };
        if (pick(3) == 0)
            for (int i = 0, len = 2 + pick(3); i < len; ++i) rc.w.duty_sequence.push_back(duty());
        else
            rc.w.duty = duty();
        // half the horizons end on a period boundary, half inside a piece
        rc.T = pick(2) == 0 ? std::floor(periods) / rc.w.frequency : periods / rc.w.frequency;
    }
    return rc;
}

std::string describe(const random_case& rc) {
    std::ostringstream os;
    os.precision(17);
    os << (rc.is_step ? "step" : "pwm") << " family " << rc.family << " plant n " << rc.p.n << " a " << rc.p.a[0][0]
       << ' ' << rc.p.a[0][1] << ' ' << rc.p.a[1][0] << ' ' << rc.p.a[1][1] << " b " << rc.p.b[0] << ' ' << rc.p.b[1]
       << " c " << rc.p.c[0] << ' ' << rc.p.c[1] << " gains " << rc.g.kp << ' ' << rc.g.ki << ' ' << rc.g.kd << " tf "
       << rc.g.tf << " T " << rc.T;
    if (rc.is_step) {
        os << " amplitude " << rc.s.amplitude << " time " << rc.s.time << " offset " << rc.s.offset;
    } else {
        os << " amplitude " << rc.w.amplitude << " offset " << rc.w.offset << " f " << rc.w.frequency << " duty "
           << rc.w.duty << " sequence";
        for (double d : rc.w.duty_sequence) os << ' ' << d;
    }
    return os.str();
}

struct outcome {
    bool stable = false;
    double got = 0, want = 0;
    bool infinite = false;  // the reference says +inf (a steady error over an infinite horizon)
    double slack = 0;       // absolute allowance for the edges' rounding (below)
};

template <int Np, class R>
outcome evaluate(const random_case& rc, const R& ref) {
    outcome o;
    const mp_loop L = assemble(rc.p, rc.g);
    o.stable = hurwitz(L.A);
    if (!o.stable) return o;  // the property is about stable loops; +inf is tested in exact_ise_test
    std::vector<piece> pieces;
    if constexpr (std::is_same_v<R, sloop::pwm<double>>)
        pieces = pwm_pieces(ref, rc.T);
    else
        pieces = step_pieces(ref, rc.T);
    const mp_result want = reference_ise(L, pieces);
    o.want = want.value;
    o.infinite = want.infinite;
    const auto loop = sloop::closed_loop(ref, sloop_test::make_pid(rc.g.kp, rc.g.ki, rc.g.kd, rc.g.tf), to_plant<Np>(rc.p));
    o.got = std::isinf(rc.T) ? sloop::exact_ise(loop) : sloop::exact_ise(loop, rc.T);
    // sloop's edges (k + d) / f and its horizon are the doubles nearest the
    // exact ones, off by up to 1.5 ulp of t (two roundings). Moving an edge
    // by dt moves the ISE by |e_-^2 - e_+^2| dt = |dr| |2 e_- + dr| dt, at
    // most 3 swing^2 dt while the error stays within the reference's swing
    // (these loops are damped; a factor 2 over that for overshoot). On the
    // paper's tightly tracking loop at kHz rates this is the conditioning:
    // 1e-8 of the ISE per ulp of an edge.
    const double swing = rc.is_step ? std::abs(rc.s.amplitude) + std::abs(rc.s.offset)
                                    : std::abs(rc.w.amplitude) + std::abs(rc.w.offset);
    const double tmax = std::isinf(rc.T) ? std::max(rc.s.time, 0.0) : rc.T;
    o.slack = 9.0 * swing * swing * std::numeric_limits<double>::epsilon() * tmax * static_cast<double>(pieces.size());
    return o;
}

outcome evaluate(const random_case& rc) {
    if (rc.p.n == 1) return rc.is_step ? evaluate<1>(rc, rc.s) : evaluate<1>(rc, rc.w);
    return rc.is_step ? evaluate<2>(rc, rc.s) : evaluate<2>(rc, rc.w);
}

// How far one-ulp changes of the inputs move the truth, relative: the
// accuracy the data allows. Each input that sloop reads is nudged up by an
// ulp in turn (the plant, the gains, the reference), the largest move kept.
double ulp_sensitivity(const random_case& rc, double want) {
    auto up = [](double& x) { x = x == 0.0 ? 0.0 : std::nextafter(x, 2.0 * x); };
    auto inward = [](double& d) { d = std::nextafter(d, 0.5); };  // a duty stays in [0, 1]
    std::vector<void (*)(random_case&)> nudges = {
        [](random_case& q) { q.g.kp = std::nextafter(q.g.kp, 2.0 * q.g.kp); },
        [](random_case& q) { q.g.ki = q.g.ki == 0.0 ? 0.0 : std::nextafter(q.g.ki, 2.0 * q.g.ki); },
        [](random_case& q) { q.g.kd = q.g.kd == 0.0 ? 0.0 : std::nextafter(q.g.kd, 2.0 * q.g.kd); },
        [](random_case& q) { q.g.tf = q.g.tf == 0.0 ? 0.0 : std::nextafter(q.g.tf, 2.0 * q.g.tf); },
    };
    double worst = 0.0;
    auto consider = [&](const random_case& q) {
        const outcome o = evaluate(q);
        if (o.stable && !o.infinite) worst = std::max(worst, std::abs(o.want - want) / want);
    };
    for (auto nudge : nudges) {
        random_case q = rc;
        nudge(q);
        consider(q);
    }
    for (int i = 0; i < rc.p.n; ++i) {
        for (int j = 0; j < rc.p.n; ++j) {
            random_case q = rc;
            up(q.p.a[i][j]);
            consider(q);
        }
        random_case qb = rc, qc = rc;
        up(qb.p.b[i]);
        up(qc.p.c[i]);
        consider(qb);
        consider(qc);
    }
    random_case qa = rc, qo = rc;
    up(rc.is_step ? qa.s.amplitude : qa.w.amplitude);
    up(rc.is_step ? qo.s.offset : qo.w.offset);
    consider(qa);
    consider(qo);
    if (rc.is_step) {
        random_case q = rc;
        up(q.s.time);
        consider(q);
    } else {
        random_case qf = rc, qd = rc;
        up(qf.w.frequency);
        inward(qd.w.duty);
        consider(qf);
        consider(qd);
        for (std::size_t k = 0; k < rc.w.duty_sequence.size(); ++k) {
            random_case q = rc;
            inward(q.w.duty_sequence[k]);
            consider(q);
        }
    }
    return worst;
}

}  // namespace

TEST_CASE("exact_ise against an independent MPFR computation over random loops and references",
          "[exact_ise][mpfr][property]") {
    mp::set_default_prec(192);
    std::mt19937_64 rng(0x5100714);
    // Tolerance: 1e-9 relative, the accuracy goal, wherever the data allow
    // it. Measured: below 7e-15 on the normal and badly scaled loops, below
    // 1.5e-10 on the stiff ones (the paper's plant with filter poles to
    // -4e14 rad/s). A case beyond 1e-9 must be ill-conditioned: then the
    // error may be up to 10 times what one-ulp changes of the inputs do to
    // the truth (one PWM case at 5.9 kHz on the paper's loop moves by 1.4e-8
    // under one ulp of a gain; sloop is off by 2.7e-9 there). A misclassified
    // segment (>= 1e-4 of the ISE) or a lost stiff mode (1e-6 before) fails
    // either way.
    const double tol = 1e-9;
    int cases = 0, infinite = 0, zero = 0, conditioned = 0, edge_limited = 0;
    double worst[3] = {0, 0, 0};  // normal, stiff, badly scaled: where the edges allow 1e-9
    for (int c = 0; c < 300; ++c) {
        const random_case rc = make_case(rng, c);
        const outcome o = evaluate(rc);
        if (!o.stable) continue;
        ++cases;
        INFO("case " << c << ": " << describe(rc) << " got " << o.got << " want " << o.want);
        if (o.infinite) {
            ++infinite;
            CHECK(std::isinf(o.got));
            continue;
        }
        zero += o.want == 0.0;
        const double err = std::abs(o.got - o.want);
        if (o.slack > tol * o.want)
            ++edge_limited;
        else
            worst[rc.family] = std::max(worst[rc.family], err / o.want);
        if (err <= tol * o.want + o.slack) continue;
        ++conditioned;
        const double sens = ulp_sensitivity(rc, o.want);
        INFO("relative error " << err / o.want << ", one-ulp sensitivity of the truth " << sens);
        CHECK(err <= 10.0 * sens * o.want + o.slack);
    }
    // Measured 6.9e-15 and 2.2e-15 on the normal and badly scaled loops (and
    // 7.9e-11 on the stiff ones): a margin of 100 for another CPU's rounding.
    CHECK(worst[0] < 1e-12);
    CHECK(worst[2] < 1e-12);
    // the sweep reaches its special cases: a steady error and a zero reference
    CHECK(infinite > 0);
    CHECK(zero > 0);
    CHECK(cases > 200);
    CHECK(conditioned <= 3);  // ill-conditioned cases stay the exception
}
}  // namespace analysis_exact_ise_property_test
