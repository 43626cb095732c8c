#include <sloop/sloop.hpp>
#include <cstdio>
int main() {
    using namespace sloop;
    state_space<double, 2, 1, 1> piezo;   // the paper's Table 1
    piezo.A << 0, 1, -1.9512e7, -57018;
    piezo.B << 0.00591, -333.55;
    piezo.C << 1, 0;
    piezo.D << 0;
    pid<double> c;
    c.kp = 10.3147; c.ki = 6.0e3; c.kd = 0.0; c.filter_time = 1e-5;
    pwm<double> r;
    r.amplitude = 1.5e-6; r.frequency = 100.0; r.duty = 0.5;
    const auto drive = series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0});
    const auto loop = closed_loop(r, c, drive, piezo);
    const horizon<double> h{.dt = 1e-6, .duration = 0.02};
    const double J = ise(loop, h);
    const auto tr = simulate(loop, h);
    std::printf("%.6e %zu\n", J, tr.size());
}
