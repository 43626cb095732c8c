#pragma once
// The paper's sampled loop written out by hand in scalars: the ZOH matrices
// as four numbers, the PID of control/pid.hpp (clamping anti-windup,
// filtered derivative on the error), the 0..180 V rails, the PWM read at
// t_k = k dt, the divergence check. An answer for ise() that shares none of
// its code but zoh, and benchmarks/cost/bench_ise.cpp's hand-written baseline.

#include <sloop/sim/discretize.hpp>

#include "paper_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sloop_test {

struct hand_loop {
    double kp, ki, kd, tf;              // the PID
    double dt, duration;                // the horizon, s
    double amplitude, frequency, duty;  // the PWM: m, Hz, fraction high
};

// dt sum_k e_k^2 over the horizon, +inf once the error is not finite;
// *clipped (when given) counts the samples where the rails cut the command.
inline double hand_written_ise(const hand_loop& l, long long* clipped = nullptr) {
    const auto d = sloop::zoh(paper_plant(), l.dt);
    const double a11 = d.A(0, 0), a12 = d.A(0, 1), a21 = d.A(1, 0), a22 = d.A(1, 1);
    const double b1 = d.B(0, 0), b2 = d.B(1, 0);
    const double T = converter, u_lo = drive_lower / T, u_hi = drive_upper / T;
    const long long n = std::llround(l.duration / l.dt);
    double x1 = 0, x2 = 0, integral = 0, filtered = 0, previous = 0, sum = 0;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * l.dt;
        const double periods = t * l.frequency;
        const double r = periods - std::floor(periods) < l.duty ? l.amplitude : 0.0;
        const double e = r - x1;
        if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
        const double dterm = (l.tf * filtered + l.kd * (e - previous)) / (l.tf + l.dt);
        const double u = l.kp * e + integral + dterm;
        const double push = l.ki * e;
        if (!((u > u_hi && push > 0) || (u < u_lo && push < 0))) integral += l.ki * l.dt * e;
        filtered = dterm;
        previous = e;
        const double v = std::clamp(T * u, drive_lower, drive_upper);
        if (clipped && v != T * u) ++*clipped;
        sum += e * e;
        const double n1 = a11 * x1 + a12 * x2 + b1 * v;
        x2 = a21 * x1 + a22 * x2 + b2 * v;
        x1 = n1;
    }
    return std::isfinite(sum) ? sum * l.dt : std::numeric_limits<double>::infinity();
}

}  // namespace sloop_test
