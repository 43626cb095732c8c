// Sampled ISE of the paper's loop (PI at 1 MHz through the 0..180 V drive).
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <cstdio>

#include "plant.hpp"

using namespace sloop;

int main() {
    const auto loop = closed_loop(pwm<double>{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5},
                                  pid<double>{.kp = 10.3147, .ki = 6.0e3},
                                  series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0}), plant<2>());
    std::printf("%.6e\n", ise(loop, horizon<double>{.dt = 1e-6, .duration = 0.02}));
#ifdef SECOND_SIZE
    const auto loop4 = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 1, .ki = 1e3},
                                   series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0}), plant<4>());
    std::printf("%.6e\n", ise(loop4, horizon<double>{.dt = 1e-6, .duration = 0.02}));
#endif
}
