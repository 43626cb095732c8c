// Exact ISE of the continuous loop (ideal PID, step), infinite and finite horizon.
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>

#include <cstdio>

#include "plant.hpp"

using namespace sloop;

int main() {
    const auto loop = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 10.3147, .ki = 6.0e3, .kd = 2.4951},
                                  gain<double>{6.173e6}, plant<2>());
    std::printf("%.6e %.6e\n", exact_ise(loop), exact_ise(loop, 0.02));
#ifdef SECOND_SIZE
    const auto loop4 = closed_loop(step<double>{.amplitude = 1.5e-6}, pid<double>{.kp = 1, .ki = 1e3},
                                   gain<double>{6.173e6}, plant<4>());
    std::printf("%.6e %.6e\n", exact_ise(loop4), exact_ise(loop4, 0.02));
#endif
}
