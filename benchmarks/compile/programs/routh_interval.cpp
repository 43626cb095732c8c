// Routh-Hurwitz of the loop's characteristic polynomial and the stable kp interval.
#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <cstdio>

#include "plant.hpp"

using namespace sloop;

int main() {
    const auto loop = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 10.3147, .ki = 6.0e3, .kd = 2.4951},
                                  gain<double>{6.173e6}, plant<2>());
    const auto rh = routh_hurwitz(characteristic_polynomial(loop));
    const auto iv = stable_interval(loop, &pid<double>::kp);
    std::printf("%d %d %g %g\n", rh.stable ? 1 : 0, rh.rhp, iv.lower, iv.upper);
#ifdef SECOND_SIZE
    const auto loop4 = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 1, .ki = 1e3},
                                   gain<double>{6.173e6}, plant<4>());
    const auto rh4 = routh_hurwitz(characteristic_polynomial(loop4));
    const auto iv4 = stable_interval(loop4, &pid<double>::kp);
    std::printf("%d %d %g %g\n", rh4.stable ? 1 : 0, rh4.rhp, iv4.lower, iv4.upper);
#endif
}
