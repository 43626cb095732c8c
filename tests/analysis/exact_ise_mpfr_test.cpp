// exact_ise on the paper's stiff loops against an independent MPFR
// computation: the closed loop assembled here from the raw numbers, the
// Lyapunov equation solved by a Kronecker system at 256 bits and the finite
// horizon from P - exp(A'T) P exp(AT) with a Taylor matrix exponential.
#include <catch2/catch.hpp>

#include <sloop/cost/exact_ise.hpp>
#include <sloop/loop/closed_loop.hpp>

#include <mpreal.h>
#include <unsupported/Eigen/MPRealSupport>
#include <Eigen/LU>

#include "mp_reference.hpp"
#include "paper_fixture.hpp"

namespace analysis_exact_ise_mpfr_test {  // the names of this file stay its own in a unity build

namespace {

using mp = mpfr::mpreal;
using mmat = Eigen::Matrix<mp, Eigen::Dynamic, Eigen::Dynamic>;
using mvec = Eigen::Matrix<mp, Eigen::Dynamic, 1>;

struct mp_loop {
    mmat a;
    mvec b;   // from r
    mvec x0;  // state just after the step at t = 0 (unit reference)
    mmat c;   // error row: e = c xi + r
};

// Paper plant, converter, PID with derivative on the error; tf == 0 gives the
// ideal derivative (3 states, state jump at the step), tf > 0 the filter.
mp_loop build(double kp_, double ki_, double kd_, double tf_) {
    const mp T = sloop_test::converter, kp = kp_, ki = ki_, kd = kd_, tf = tf_;
    const auto p = sloop_test::paper_plant();  // the doubles the kernel reads
    const mp a21 = mp(p.A(1, 0)), a22 = mp(p.A(1, 1)), b1 = mp(p.B(0)) * T, b2 = mp(p.B(1)) * T;
    mp_loop L;
    if (tf_ == 0.0) {
        // u (1 + kd b1) = kp e + ki z - kd (x2) ,  e = r - x1, d/dt x1 = x2 + b1 u
        const mp g = 1 / (1 + kd * b1);
        mmat ku(1, 3);
        ku << -(kp)*g, -kd * g, ki * g;
        const mp lu = kp * g;
        L.a = mmat::Zero(3, 3);
        L.b = mvec::Zero(3);
        L.a(0, 1) = 1;
        L.a(1, 0) = a21;
        L.a(1, 1) = a22;
        for (int j = 0; j < 3; ++j) {
            L.a(0, j) += b1 * ku(0, j);
            L.a(1, j) += b2 * ku(0, j);
        }
        L.b(0) = b1 * lu;
        L.b(1) = b2 * lu;
        L.a(2, 0) = -1;
        L.b(2) = 1;
        L.x0 = mvec::Zero(3);
        L.x0(0) = b1 * kd * g;
        L.x0(1) = b2 * kd * g;
        L.c = mmat::Zero(1, 3);
        L.c(0, 0) = -1;
    } else {
        // u = (kp + kd/tf) e + ki z - (kd/tf) w, tf w' = e - w
        const mp k = kp + kd / tf;
        L.a = mmat::Zero(4, 4);
        L.b = mvec::Zero(4);
        L.a(0, 1) = 1;
        L.a(1, 0) = a21;
        L.a(1, 1) = a22;
        const mp ku[4] = {-k, 0, ki, -kd / tf};
        for (int j = 0; j < 4; ++j) {
            L.a(0, j) += b1 * ku[j];
            L.a(1, j) += b2 * ku[j];
        }
        L.b(0) = b1 * k;
        L.b(1) = b2 * k;
        L.a(2, 0) = -1;
        L.b(2) = 1;
        L.a(3, 0) = -1 / tf;
        L.a(3, 3) = -1 / tf;
        L.b(3) = 1 / tf;
        L.x0 = mvec::Zero(4);
        L.c = mmat::Zero(1, 4);
        L.c(0, 0) = -1;
    }
    return L;
}

// ISE of the unit step over [0, T) (T < 0: infinite), scaled by amp^2.
double reference_ise(double kp, double ki, double kd, double tf, double amp, double T) {
    const mp_loop L = build(kp, ki, kd, tf);
    const mvec xss = -L.a.fullPivLu().solve(L.b);
    const mvec d0 = L.x0 - xss;
    const mmat P = sloop_test::mp_lyap(L.a, L.c.transpose() * L.c);
    mp j = (d0.transpose() * P * d0)(0, 0);
    if (T > 0) {
        const mvec dT = sloop_test::mp_expm(L.a * mp(T)) * d0;
        j -= (dT.transpose() * P * dT)(0, 0);
    }
    return (j * mp(amp) * mp(amp)).toDouble();
}

}  // namespace

TEST_CASE("exact_ise of the paper's stiff loops matches a 256-bit computation", "[exact_ise][mpfr]") {
    mpfr::mpreal::set_default_prec(256);
    using namespace sloop;
    struct gains {
        double kp, ki, kd, tf;
    };
    // The last rows are issue 14's item 3: the nominal gains with a filter of
    // 1e-6 and 1e-8 s lost 1.5e-8 and 6.3e-6 (the filter state's command
    // (kp + kd/tf) e - (kd/tf) w rounded kp away when A was assembled, and the
    // eigen-decomposition of the stiff matrix lost the slow poles).
    const double kp2 = sloop_test::table2_kp, ki2 = sloop_test::table2_ki, kd2 = sloop_test::table2_kd;
    const gains cases[] = {{kp2, ki2, kd2, 0.0},  {kp2, ki2, kd2, 1e-5}, {2, 8, 5, 0.0},  {2, 8, 5, 1e-5},
                           {kp2, ki2, kd2, 1e-7}, {2, 8, 5, 1e-6},       {2, 8, 5, 1e-8}, {kp2, ki2, kd2, 1e-9},
                           {2, 8, 5, 1e-10}};
    for (const auto& g : cases) {
        step<double> s;
        s.amplitude = 1.5e-6;
        const auto loop = closed_loop(s, sloop_test::make_pid(g.kp, g.ki, g.kd, g.tf), gain<double>{sloop_test::converter},
                                      sloop_test::paper_plant());
        for (double T : {-1.0, 0.02, 1e-3}) {
            const double want = reference_ise(g.kp, g.ki, g.kd, g.tf, 1.5e-6, T);
            const double got = T < 0 ? exact_ise(loop) : exact_ise(loop, T);
            const double rel = std::abs(got - want) / want;
            INFO("gains " << g.kp << ' ' << g.ki << ' ' << g.kd << " tf " << g.tf << " T " << T << " got " << got
                          << " want " << want << " rel " << rel);
            // One-ulp changes of the inputs move these answers by at most 2e-13
            // (issue 14); measured at most 6e-11 (docs/analysis.md), so 1e-9,
            // the accuracy goal, holds with a margin for another CPU's rounding.
            CHECK(rel < 1e-9);
        }
    }
}
}  // namespace analysis_exact_ise_mpfr_test
