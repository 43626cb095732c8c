#pragma once
// The paper's numbers, written once for every test and benchmark: the Table 1
// plant, the Table 3 converter and the 0..180 V amplifier, the Table 2 gains,
// the 100 Hz 1.5 um PWM, and scenario B of docs/tuning.md (sampled at 100 kHz,
// rails, filtered PID with clamping). benchmarks/support/paper_fixture.hpp includes
// this header, so that the peers' numbers and the tests' cannot drift apart.

#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/horizon.hpp>

#include <Eigen/Core>

#include <type_traits>

namespace sloop_test {

// Table 1: x = [position; velocity], u in volts, y = position in metres.
inline sloop::state_space<double, 2, 1, 1> paper_plant() {
    sloop::state_space<double, 2, 1, 1> p;
    p.A << 0, 1, -1.9512e7, -57018;
    p.B << 0.00591, -333.55;
    p.C << 1, 0;
    p.D << 0;
    return p;
}

inline constexpr double converter = 6.173e6;                     // V/m, Table 3
inline constexpr double drive_lower = 0.0, drive_upper = 180.0;  // V, the amplifier

// The converter then the amplifier's rails: the drive of the saturated loops.
inline auto paper_drive() {
    return sloop::series(sloop::gain<double>{converter}, sloop::saturation<double>{drive_lower, drive_upper});
}

inline sloop::pid<double> make_pid(double kp, double ki, double kd, double tf = 0.0) {
    sloop::pid<double> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.filter_time = tf;
    return c;
}

// Table 2's gains (kd as the paper prints it: an ideal derivative).
inline constexpr double table2_kp = 10.3147, table2_ki = 6.0e3, table2_kd = 2.4951;

// Table 2's PID, with a derivative filter tf (0: the ideal derivative).
inline sloop::pid<double> table2_pid(double tf = 0.0) { return make_pid(table2_kp, table2_ki, table2_kd, tf); }
// Table 2's kp and ki with another derivative term (by default none: the PI).
inline sloop::pid<double> table2_pi(double kd = 0.0, double tf = 0.0) { return make_pid(table2_kp, table2_ki, kd, tf); }

// The 100 Hz, 1.5 um PWM the paper tracks (duty 0.5).
inline sloop::pwm<double> paper_pwm() { return {.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5}; }

// Scenario B: the filtered PID (tf 50 us, clamping) that tuning starts from,
// on any scalar (a dual one for gradients); S is never deduced from the gains.
template <class S = double>
sloop::pid<S> scenario_b_pid(std::type_identity_t<S> kp = S(2), std::type_identity_t<S> ki = S(8),
                             std::type_identity_t<S> kd = S(5)) {
    sloop::pid<S> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.filter_time = S(5e-5);
    c.windup = sloop::anti_windup::clamping;
    return c;
}

// Where tuning scenario B lands (ki at its bound, kd 0), the gains whose
// margins benchmarks/peers set beside Octave's.
inline constexpr double scenario_b_tuned_kp = 4.5599, scenario_b_tuned_ki = 2.0e4;
inline sloop::pid<double> scenario_b_tuned_pid() { return scenario_b_pid(scenario_b_tuned_kp, scenario_b_tuned_ki, 0.0); }

// Scenario B's loop: the PWM, the controller, the converter and rails, the plant.
inline auto scenario_b_loop(const sloop::pid<double>& c = scenario_b_pid()) {
    return sloop::closed_loop(paper_pwm(), c, paper_drive(), paper_plant());
}

inline constexpr sloop::horizon<double> scenario_b_horizon{.dt = 1e-5, .duration = 0.02};  // 100 kHz, 20 ms
inline const Eigen::Vector3d scenario_b_lower(0, 0, 0);                                  // kp, ki, kd
inline const Eigen::Vector3d scenario_b_upper(20, 2e4, 1e-3);

}  // namespace sloop_test
