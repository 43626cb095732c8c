// Seeded randomized property test of stable_interval (issue 14 item 5):
// random normal and stiff plants (3 and 5 states, poles over up to nine
// decades, with and without feedthrough) under PI and PID control, each of
// kp, ki, kd swept. The truth is the eigenvalues of the closed-loop matrix
// (linear_closed_loop, a path that never forms a polynomial) on a gain grid
// and inside every reported interval, and a bisection on the eigenvalues at
// every finite reported bound. Two fixed stiff loops of the kind the issue
// reports come first.
#include <catch2/catch.hpp>

#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <Eigen/LU>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace analysis_stable_interval_property_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

struct rng {
    std::mt19937_64 g;
    explicit rng(unsigned long long s) : g(s) {}
    double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
    double n() { return std::normal_distribution<double>(0.0, 1.0)(g); }
    int i(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
};

// Modal blocks (real poles, damped pairs, now and then a pole at 0) with
// magnitudes 10^[-1, 2] (normal) or 10^[-1, 8] (stiff), mixed by a random
// well-conditioned similarity so that A is dense.
template <int Nx>
state_space<double, Nx, 1, 1> random_plant(rng& r, bool stiff, bool with_d) {
    matrix<double, Nx, Nx> a0 = matrix<double, Nx, Nx>::Zero();
    const double hi = stiff ? 8.0 : 2.0;
    int k = 0;
    while (k < Nx) {
        const double mag = std::pow(10.0, r.u(-1.0, hi));
        if (k + 1 < Nx && r.u(0, 1) < 0.5) {
            const double z = r.u(0.02, 0.9);
            const double re = -z * mag, im = mag * std::sqrt(1 - z * z);
            a0(k, k) = re;
            a0(k + 1, k + 1) = re;
            a0(k, k + 1) = im;
            a0(k + 1, k) = -im;
            k += 2;
        } else {
            a0(k, k) = r.u(0, 1) < 0.1 ? 0.0 : -mag;
            ++k;
        }
    }
    matrix<double, Nx, Nx> t;
    for (int i = 0; i < Nx; ++i)
        for (int j = 0; j < Nx; ++j) t(i, j) = (i == j ? 1.0 : 0.0) + 0.5 * r.n();
    state_space<double, Nx, 1, 1> p;
    p.A = t * a0 * t.inverse();
    for (int i = 0; i < Nx; ++i) {
        p.B(i, 0) = r.n();
        p.C(0, i) = r.n();
    }
    if (stiff) p.B *= std::pow(10.0, r.u(0, 6));
    p.D(0, 0) = with_d ? r.n() : 0.0;
    return p;
}

// +1 stable, -1 unstable, 0 when the eigenvalues cannot tell: a real part
// within 1e-9 |lambda| + 1e-10 |A_balanced| of zero (a backward-stable
// eigensolver's error is about 1e-16 |A| times the eigenvalue's condition;
// 1e-10 leaves six decades for that condition), or no closed loop.
template <class L>
int eig_verdict(const L& loop, double pid<double>::*g, double v) {
    auto l = loop;
    l.controller.*g = v;
    try {
        const auto m = linear_closed_loop(l);
        constexpr int N = std::remove_cvref_t<decltype(m)>::max_states;
        matrix<double, N, N> a = m.A;
        detail::balance_in_place<double, N>(a);
        const double nrm = a.cwiseAbs().rowwise().sum().maxCoeff();
        const auto ps = model_poles(m);
        bool unstable = false, unclear = false;
        for (int i = 0; i < ps.n; ++i) {
            const double re = ps.p[static_cast<std::size_t>(i)].real();
            const double tol = 1e-9 * std::abs(ps.p[static_cast<std::size_t>(i)]) + 1e-10 * nrm;
            if (re > tol) unstable = true;
            else if (re > -tol) unclear = true;
        }
        if (unstable) return -1;
        return unclear ? 0 : 1;
    } catch (const std::domain_error&) {
        return 0;
    }
}

bool in_set(const stable_gain_set& s, double v) {
    for (const auto& iv : s.intervals)
        if (v > iv.lower && v < iv.upper) return true;
    return false;
}

struct sweep_stats {
    int sweeps = 0, improper = 0, wrong_sets = 0, points = 0, wrong_points = 0, unclear = 0, bounds = 0, wrong_bounds = 0;
    double worst_bound = 0.0;
};

std::string describe(const stable_gain_set& s) {
    std::ostringstream o;
    o.precision(12);
    for (const auto& iv : s.intervals) o << " (" << iv.lower << ", " << iv.upper << ")";
    return o.str();
}

// One sweep: the set against eigenvalue verdicts on a grid of both signs
// (1e-5 to 1e7, 3 per decade: beyond, the closed-loop matrix of a huge gain
// carries more rounding than the slow poles it decides), inside every
// reported interval, and by bisection at each finite bound.
template <class L>
void check_sweep(const L& loop, double pid<double>::*g, sweep_stats& st, const std::string& what) {
    ++st.sweeps;
    stable_gain_set set;
    try {
        set = stable_interval(loop, g);
    } catch (const std::domain_error&) {
        ++st.improper;  // kd with tf == 0 on a plant with feedthrough: no loop exists
        return;
    }
    INFO(what << ", gain " << detail::pid_gain_name(g) << ", set" << describe(set));
    const int wrong_before = st.wrong_points + st.wrong_bounds;
    struct count_wrong_set {
        sweep_stats& st;
        int before;
        ~count_wrong_set() { st.wrong_sets += st.wrong_points + st.wrong_bounds > before ? 1 : 0; }
    } counter{st, wrong_before};
    std::vector<double> probes;
    for (int k = -15; k <= 21; ++k) {
        const double v = std::pow(10.0, k / 3.0);
        probes.push_back(v);
        probes.push_back(-v);
    }
    std::vector<double> edges;
    for (const auto& iv : set.intervals) {
        edges.push_back(iv.lower);
        edges.push_back(iv.upper);
        const double a = std::isfinite(iv.lower) ? iv.lower : std::min(-1e7, iv.upper - 1e3 * std::abs(iv.upper));
        const double b = std::isfinite(iv.upper) ? iv.upper : std::max(1e7, a + 1e3 * std::abs(a));
        for (int k = 1; k < 6; ++k) probes.push_back(a + (b - a) * k / 6.0);
    }
    for (double v : probes) {
        if (v == 0.0) continue;  // the structure changes at 0
        const int e = eig_verdict(loop, g, v);
        if (e == 0) {
            ++st.unclear;
            continue;
        }
        ++st.points;
        const bool agree = (e > 0) == in_set(set, v);
        if (!agree) ++st.wrong_points;
        INFO("gain value " << v << ", eigenvalues say " << (e > 0 ? "stable" : "unstable"));
        CHECK(agree);
    }
    for (const auto& iv : set.intervals)
        for (int side = 0; side < 2; ++side) {
            const double b = side == 0 ? iv.lower : iv.upper;
            if (!std::isfinite(b) || b == 0.0) continue;
            const double inward = side == 0 ? 1.0 : -1.0;
            double w = 1e-4 * std::abs(b);
            for (double e : edges)
                if (e != b && std::isfinite(e)) w = std::min(w, 0.5 * std::abs(e - b));
            double in = b + inward * w, out = b - inward * w;
            if (in_set(set, out)) continue;  // a root touching the axis: stable on both sides
            const int ei = eig_verdict(loop, g, in), eo = eig_verdict(loop, g, out);
            if (ei == 0 || eo == 0) {
                ++st.unclear;
                continue;
            }
            ++st.bounds;
            INFO("bound " << b);
            CHECK(ei == 1);
            CHECK(eo == -1);
            if (ei != 1 || eo != -1) {
                ++st.wrong_bounds;
                continue;
            }
            // the sign of the abscissa changes between in and out: bisect it
            for (int it = 0; it < 40; ++it) {  // 2e-4 |b| / 2^40: below an ulp
                const double m = 0.5 * (in + out);
                auto l = loop;
                l.controller.*g = m;
                double ab = 0.0;
                try {
                    ab = closed_loop_poles(l).abscissa();
                } catch (const std::domain_error&) {
                    break;
                }
                (ab < 0.0 ? in : out) = m;
            }
            const double err = std::abs(0.5 * (in + out) - b) / std::abs(b);
            st.worst_bound = std::max(st.worst_bound, err);
            // 1e-6: the polynomial and the matrix round differently near a
            // crossing; measured worst 1e-10 (docs/analysis.md)
            CHECK(err <= 1e-6);
            if (err > 1e-6) ++st.wrong_bounds;
        }
}

template <int Nx>
void random_sweeps(unsigned long long seed, int loops, bool stiff, sweep_stats& st) {
    rng r(seed);
    step<double> s;
    for (int c = 0; c < loops; ++c) {
        const bool with_d = r.u(0, 1) < 0.3;
        const auto p = random_plant<Nx>(r, stiff, with_d);
        pid<double> k;
        k.kp = std::pow(10.0, r.u(-2, 2));
        k.ki = r.u(0, 1) < 0.7 ? std::pow(10.0, r.u(-1, 3)) : 0.0;
        const int dk = r.i(0, 2);  // none, filtered, ideal (filtered when D != 0)
        if (dk >= 1) k.kd = std::pow(10.0, r.u(-5, -1));
        if (dk == 1 || (dk == 2 && with_d)) k.filter_time = std::pow(10.0, r.u(-7, -2));
        k.derivative = r.u(0, 1) < 0.5 ? derivative_on::error : derivative_on::measurement;
        const auto loop = closed_loop(s, k, p);
        const std::string what = std::string(stiff ? "stiff" : "normal") + " plant, " + std::to_string(Nx) +
                                 " states, seed " + std::to_string(seed) + ", loop " + std::to_string(c);
        for (auto g : {&pid<double>::kp, &pid<double>::ki, &pid<double>::kd}) check_sweep(loop, g, st, what);
    }
}

}  // namespace

TEST_CASE("stable_interval on stiff loops of the kind issue 14 reports", "[interval][property]") {
    step<double> s;
    sweep_stats st;
    {
        // Poles -1, -1e3, -1e6 and a derivative filter of 10 ns on the
        // measurement: before, kp was "stable" on (-inf, inf) (the companion
        // matrix's eigenvalues were all 0 but the largest); truth by the
        // eigenvalue bisection below, near (-0.99001, 1.003e6).
        state_space<double, 3, 1, 1> p;
        p.A << -1, 1, 0, 0, -1e3, 1, 0, 0, -1e6;
        p.B << 0, 0, 1e9;
        p.C << 1, 0, 0;
        pid<double> k;
        k.kp = 1;
        k.ki = 10;
        k.kd = 1e-3;
        k.filter_time = 1e-8;
        k.derivative = derivative_on::measurement;
        const auto loop = closed_loop(s, k, p);
        const auto kp = stable_interval(loop, &pid<double>::kp);
        CHECK(kp.contains_current);
        CHECK(std::isfinite(kp.upper));
        CHECK(std::isfinite(kp.lower));
        CHECK(kp.upper == Approx(1.003e6).epsilon(1e-3));
        for (auto g : {&pid<double>::kp, &pid<double>::ki, &pid<double>::kd}) check_sweep(loop, g, st, "three poles");
    }
    {
        // Five states, a lightly damped pair at 1000 rad/s, D = -0.50025, PI:
        // before, no kp was stable; the eigenvalues find (0.0376, 0.675).
        state_space<double, 5, 1, 1> p;
        p.A(0, 0) = -1;
        p.A(1, 1) = -30;
        p.A(1, 2) = 1000;
        p.A(2, 1) = -1000;
        p.A(2, 2) = -30;
        p.A(3, 3) = -1e5;
        p.A(4, 4) = -1e7;
        p.B << 1, 0, 1000, 1e5, 1e7;
        p.C << 1, 1, 1, 1, -1;
        p.D << -0.50025;
        pid<double> k;
        k.kp = 0.3;
        k.ki = 100;
        const auto loop = closed_loop(s, k, p);
        const auto kp = stable_interval(loop, &pid<double>::kp);
        CHECK(kp.contains_current);
        CHECK(kp.intervals.size() == 1);
        for (auto g : {&pid<double>::kp, &pid<double>::ki}) check_sweep(loop, g, st, "five states, D != 0");
    }
    CHECK(st.wrong_points == 0);
    CHECK(st.wrong_bounds == 0);
    CHECK(st.bounds >= 4);
}

TEST_CASE("stable_interval matches eigenvalue sweeps on random normal and stiff loops", "[interval][property]") {
    sweep_stats normal, stiff;
    random_sweeps<3>(11, 26, false, normal);
    random_sweeps<5>(12, 10, false, normal);
    random_sweeps<3>(21, 26, true, stiff);
    random_sweeps<5>(22, 10, true, stiff);
    for (const auto* st : {&normal, &stiff}) {
        CHECK(st->wrong_points == 0);
        CHECK(st->wrong_bounds == 0);
        // the sweep is not vacuous: most probes and many bounds are decided
        CHECK(st->points > 4 * st->unclear);
        CHECK(st->bounds >= 40);
    }
}
}  // namespace analysis_stable_interval_property_test
