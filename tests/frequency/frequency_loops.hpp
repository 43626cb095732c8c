#pragma once
// Plants and loops of known frequency response that the frequency tests
// share: 1/(s + 1)^3 as a chain of three lags, a first-order lag, and a
// unity-feedback loop around either.

#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <complex>

#include "paper_fixture.hpp"

namespace frequency_test {

inline double rel(std::complex<double> got, std::complex<double> want) { return std::abs(got - want) / std::abs(want); }

// 1/(s + 1)^3 as a chain of three first-order lags (lower bidiagonal A).
inline sloop::state_space<double, 3, 1, 1> triple_lag() {
    sloop::state_space<double, 3, 1, 1> p;
    p.A << -1, 0, 0, 1, -1, 0, 0, 1, -1;
    p.B << 1, 0, 0;
    p.C << 0, 0, 1;
    return p;
}

// b / (s + a)
inline sloop::state_space<double, 1, 1, 1> first_order(double a, double b) {
    sloop::state_space<double, 1, 1, 1> p;
    p.A << -a;
    p.B << b;
    p.C << 1.0;
    return p;
}

// sloop_test::make_pid with the I, D and filter terms optional
inline sloop::pid<double> make(double kp, double ki = 0, double kd = 0, double tf = 0) {
    return sloop_test::make_pid(kp, ki, kd, tf);
}

template <class P>
auto loop_of(const P& p, const sloop::pid<double>& c, double k = 1.0) {
    return sloop::closed_loop(sloop::step<double>{1.0}, c, sloop::gain<double>{k}, p);
}

}  // namespace frequency_test
