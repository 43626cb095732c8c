#pragma once
// The paper's Table 1 plant and converter, shared by the analysis tests.

#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>

namespace sloop_test {

inline sloop::state_space<double, 2, 1, 1> paper_plant() {
    sloop::state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -1.9512e7, -57018;
    p.B << 0.00591, -333.55;
    p.C << 1, 0;
    p.D << 0;
    return p;
}

inline constexpr double converter = 6.173e6;  // V/m, Table 3

inline sloop::pid<double> make_pid(double kp, double ki, double kd, double tf = 0.0) {
    sloop::pid<double> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.tf = tf;
    return c;
}

}  // namespace sloop_test
