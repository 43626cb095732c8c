#pragma once
// Scenario B of paper-scenario.md, shared by the tuning benchmarks: the
// paper's plant sampled at 100 kHz, 0..180 V drive, filtered-derivative PID
// with clamping anti-windup, 100 Hz 1.5 um PWM over 20 ms. The peers in
// in benchmarks/peers/ (run_peers.py, octave_peers.m) use exactly these numbers.

#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/horizon.hpp>

namespace sloop_bench {

template <class S = double>
inline sloop::pid<S> scenario_b_pid(S kp = S(2), S ki = S(8), S kd = S(5)) {
    sloop::pid<S> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.tf = S(5e-5);
    c.windup = sloop::anti_windup::clamping;
    return c;
}

inline auto scenario_b_loop() {
    sloop::state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -1.9512e7, -57018;
    p.B << 0.00591, -333.55;
    p.C << 1, 0;
    return sloop::closed_loop(sloop::pwm<double>{1.5e-6, 100.0, 0.5}, scenario_b_pid(),
                              sloop::series(sloop::gain<double>{6.173e6}, sloop::saturation<double>{0.0, 180.0}), p);
}

inline const sloop::horizon<double> scenario_b_horizon{1e-5, 0.02};
inline const Eigen::Vector3d scenario_b_lower(0, 0, 0);
inline const Eigen::Vector3d scenario_b_upper(20, 2e4, 1e-3);

}  // namespace sloop_bench
