// Stability of the loop sampled at 100 kHz (filtered PID, exact ZOH plant).
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <cstdio>

#include "plant.hpp"

using namespace sloop;

int main() {
    const auto loop = closed_loop(step<double>{.amplitude = 1.5e-6},
                                  pid<double>{.kp = 2, .ki = 8, .kd = 5, .filter_time = 5e-5}, gain<double>{6.173e6}, plant<2>());
    std::printf("%d %.6f\n", sampled_stable(loop, 1e-5) ? 1 : 0, sampled_spectral_radius(loop, 1e-5));
#ifdef SECOND_SIZE
    const auto loop4 = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 1, .ki = 1e3},
                                   gain<double>{6.173e6}, plant<4>());
    std::printf("%d %.6f\n", sampled_stable(loop4, 1e-5) ? 1 : 0, sampled_spectral_radius(loop4, 1e-5));
#endif
}
