// The sampled-data loop matrix against simulate(), and sampled_stable against
// the Jury test of its characteristic polynomial.
#include <catch2/catch.hpp>

#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/loop/simulate.hpp>

#include "paper_fixture.hpp"

#include <cmath>
#include <random>

namespace analysis_sampled_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using sloop_test::make_pid;

TEST_CASE("iterating the sampled loop matrix reproduces simulate()", "[sampled]") {
    pwm<double> r;
    r.amplitude = 1.5e-6;
    r.frequency = 1000;
    state_space<double, 2, 1, 1> fed = sloop_test::paper_plant();
    fed.D << 1e-8;  // a feedthrough exercises y[k] = C x[k] + D v[k-1]
    for (auto c : {make_pid(2, 8, 5e-3, 1e-4), sloop_test::table2_pi(), make_pid(1, 0, 1e-3, 0)}) {
        for (auto dm : {derivative_on::error, derivative_on::measurement}) {
            c.derivative = dm;
            for (const auto& plant : {sloop_test::paper_plant(), fed}) {
                const auto loop = closed_loop(r, c, gain<double>{sloop_test::converter}, plant);
                const double dt = 1e-6;
                const auto tr = simulate(loop, horizon<double>{dt, 3e-3});
                const auto m = sampled_closed_loop(loop, dt);
                using M = std::remove_cvref_t<decltype(m)>;
                vector<double, M::size> x = vector<double, M::size>::Zero();
                double worst = 0.0, scale = 0.0;
                for (std::size_t k = 0; k < tr.size(); ++k) {
                    const double rk = r.value(static_cast<double>(k) * dt);
                    const double y = m.cy.dot(x), u = m.cu.dot(x) + m.du * rk;
                    worst = std::max({worst, std::abs(y - tr.output[k](0)), 1e-6 * std::abs(u - tr.command[k](0))});
                    scale = std::max(scale, std::abs(tr.output[k](0)));
                    x = (m.Phi * x + m.Gamma * rk).eval();
                }
                // same arithmetic in another order: rounding grows over 3000 steps
                CHECK(worst <= 1e-9 * scale);
            }
        }
    }
}

TEST_CASE("sampled_stable agrees with the Jury test and with simulation", "[sampled][jury]") {
    step<double> s;
    s.amplitude = 1.5e-6;
    for (double dt : {1e-5, 1e-6}) {
        for (const auto& c : {make_pid(2, 8, 5, 1e-5), sloop_test::table2_pid(1e-5), make_pid(2, 8, 5e-3, 1e-4),
                              sloop_test::table2_pi(), make_pid(2, 8, 5, 0)}) {
            const auto loop = closed_loop(s, c, gain<double>{sloop_test::converter}, sloop_test::paper_plant());
            const bool st = sampled_stable(loop, dt);
            CHECK(jury(sampled_characteristic_polynomial(loop, dt)).stable == st);
            // an unstable sampled loop grows: its simulated error blows past the step size
            const auto tr = simulate(loop, horizon<double>{dt, 2000 * dt});
            const double last = tr.diverged ? INFINITY : std::abs(tr.error.back()(0));
            if (!st) CHECK(!(last < 1e-3));
        }
    }
}

TEST_CASE("Jury on the sampled polynomial agrees next to the unit circle (issue 14 item 6)", "[sampled][jury]") {
    // Stable loops whose spectral radius is within 5e-5 of 1 (a slow
    // integrator pole next to the plant's slow pole, sampled at 1 or 10 us).
    // Before, the Faddeev-LeVerrier coefficients and the Jury recursion in
    // double called 40 of these 240 unstable, some 5.5e-7 inside the circle.
    // Now the polynomial comes from the eigenvalues and Jury runs exactly;
    // what is left is the coefficients' rounding, which decides only within
    // about 1e-9 of the circle (measured: 2 of 240, both closer than 8.4e-10).
    std::mt19937_64 g(5);
    auto u = [&g](double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); };
    step<double> s;
    int in_band = 0, agree = 0, tried = 0;
    while (in_band < 240 && tried < 5000) {
        ++tried;
        pid<double> c;
        c.kp = u(0.05, 3.0);
        c.ki = std::pow(10.0, u(-3, 3));
        if (u(0, 1) < 0.5) {
            c.kd = std::pow(10.0, u(-7, -4));
            c.filter_time = std::pow(10.0, u(-5, -3));
        }
        const double dt = u(0, 1) < 0.5 ? 1e-6 : 1e-5;
        const auto loop = closed_loop(s, c, gain<double>{sloop_test::converter}, sloop_test::paper_plant());
        const double rho = sampled_spectral_radius(loop, dt);
        if (!(rho > 1 - 5e-5 && rho < 1 - 1e-10)) continue;
        ++in_band;
        const bool j = jury(sampled_characteristic_polynomial(loop, dt)).stable;
        agree += j;
        INFO("kp " << c.kp << " ki " << c.ki << " kd " << c.kd << " tf " << c.filter_time << " dt " << dt << ": 1 - rho = " << 1 - rho);
        if (1 - rho >= 1e-8) CHECK(j);
    }
    CHECK(in_band == 240);
    CHECK(agree >= 236);
    // and outside: radius just above 1 is unstable for both
    pid<double> c;
    c.kp = 1.0;
    c.ki = -1.0;  // a negative integral gain puts a root just outside z = 1
    const auto out = closed_loop(s, c, gain<double>{sloop_test::converter}, sloop_test::paper_plant());
    CHECK(sampled_spectral_radius(out, 1e-6) > 1.0);
    CHECK_FALSE(sampled_stable(out, 1e-6));
    CHECK_FALSE(jury(sampled_characteristic_polynomial(out, 1e-6)).stable);
}
}  // namespace analysis_sampled_test
