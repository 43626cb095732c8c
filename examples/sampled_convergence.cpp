// How fast the sampled loop approaches the continuous one: the ISE of a PI
// loop on an integrator against its closed form 1/(2 kp), and the step
// response of a P loop on a first-order lag against its closed form, for
// shrinking sample times. First order: each tenfold smaller dt gives a
// tenfold smaller error.

#include <sloop/sloop.hpp>

#include <cmath>
#include <cstdio>

int main() {
    using namespace sloop;
    state_space<double, 1, 1, 1> integrator;
    integrator.B << 1.0;
    integrator.C << 1.0;
    const auto pi_loop = closed_loop(step<double>{}, pid<double>{.kp = 2.0, .ki = 1.0}, integrator);
    const double exact = 1.0 / (2.0 * 2.0);
    std::printf("PI (kp 2, ki 1) on 1/s, unit step, 40 s: ISE against 1/(2 kp) = %.6f\n", exact);
    std::printf("%10s %16s %12s\n", "dt", "|ISE - exact|", "ratio");
    double previous = 0;
    for (double dt : {1e-2, 1e-3, 1e-4, 1e-5}) {
        const double err = std::abs(ise(pi_loop, horizon<double>{.dt = dt, .duration = 40.0}) - exact);
        std::printf("%10.0e %16.3e %12.2f\n", dt, err, previous > 0 ? previous / err : NAN);
        previous = err;
    }

    state_space<double, 1, 1, 1> lag;  // 3 / (s + 2)
    lag.A << -2.0;
    lag.B << 3.0;
    lag.C << 1.0;
    const auto p_loop = closed_loop(step<double>{.amplitude = 1.5}, pid<double>{.kp = 4.0}, lag);
    const double pole = 2.0 + 3.0 * 4.0, gain = 3.0 * 4.0 / pole;
    std::printf("\nP (kp 4) on 3/(s+2), step 1.5, 0.5 s: output against 1.5 K (1 - exp(-14 t))\n");
    std::printf("%10s %16s %12s\n", "dt", "max |y - exact|", "ratio");
    previous = 0;
    for (double dt : {1e-3, 1e-4, 1e-5}) {
        const auto tr = simulate(p_loop, horizon<double>{.dt = dt, .duration = 0.5});
        double worst = 0;
        for (std::size_t k = 0; k < tr.size(); ++k)
            worst = std::max(worst, std::abs(tr.output[k](0) - 1.5 * gain * (1 - std::exp(-pole * tr.time[k]))));
        std::printf("%10.0e %16.3e %12.2f\n", dt, worst, previous > 0 ? previous / worst : NAN);
        previous = worst;
    }
}
