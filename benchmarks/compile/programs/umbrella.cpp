// The whole library through sloop.hpp: one loop of each kind, each analysed
// the way its kind allows.
#include <sloop/sloop.hpp>

#include <cstdio>

#include "plant.hpp"

using namespace sloop;

int main() {
    const auto p = plant<2>();
    // continuous linear loop: exact ISE, Routh, stable interval
    const auto lin = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 10.3147, .ki = 6.0e3, .kd = 2.4951},
                                 gain<double>{6.173e6}, p);
    const auto rh = routh_hurwitz(characteristic_polynomial(lin));
    std::printf("%.6e %d %g\n", exact_ise(lin), rh.rhp, stable_interval(lin, &pid<double>::kp).upper);
    // sampled loop with a rail: ISE, sampled stability, tuning
    const auto sat = closed_loop(pwm<double>{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5},
                                 pid<double>{.kp = 1, .ki = 1e3, .kd = 1e-4, .filter_time = 5e-5},
                                 series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0}), p);
    const horizon<double> h{.dt = 1e-5, .duration = 0.02};
    const auto t = tune(sat, h, nelder_mead{}, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 2e4, 1e-3));
    std::printf("%.6e %.6e %d\n", ise(sat, h), t.cost, sampled_stable(lin, 1e-6) ? 1 : 0);
    // discrete plant from identification-style data
    const auto d = zoh(p, 1e-6);
    std::printf("%.6f\n", d.A.trace());
}
