// tune with the bfgs policy on scenario B (sampled, saturated, PWM).
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/tune/tune.hpp>

#include <cstdio>

#include "plant.hpp"

using namespace sloop;

int main() {
    const auto loop = closed_loop(pwm<double>{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5},
                                  pid<double>{.kp = 1, .ki = 1e3, .kd = 1e-4, .filter_time = 5e-5},
                                  series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0}), plant<2>());
    const auto t = tune(loop, horizon<double>{.dt = 1e-5, .duration = 0.02}, bfgs{}, Eigen::Vector3d(0, 0, 0),
                        Eigen::Vector3d(20, 2e4, 1e-3));
    std::printf("%.6e\n", t.cost);
}
