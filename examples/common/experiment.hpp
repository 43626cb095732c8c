#pragma once
// The paper's identification experiment (its Fig. 6), simulated because the
// measured data is not published: a 90 V, 100 Hz triangle drives the Table 1
// plant through a Prandtl-Ishlinskii hysteresis, and the displacement is
// sampled with the noise of a capacitive sensor.

#include "model_summary.hpp"
#include "paper_system.hpp"

#include <sloop/hysteresis/prandtl_ishlinskii.hpp>
#include <sloop/ident/convert.hpp>
#include <sloop/sim/discretize.hpp>

#include <random>

namespace paper {

struct experiment_record {
    double dt = 1e-6;
    Eigen::VectorXd voltage, measured, noise_free, linear_measured;
};

// An elastic part and three plays: a loop about 8 % of the stroke wide at
// 90 V, the shape of a PZT stack's loop.
inline sloop::prandtl_ishlinskii<double, 4> stack_hysteresis() {
    sloop::prandtl_ishlinskii<double, 4> h;
    h.thresholds << 0.0, 6.0, 15.0, 30.0;
    h.weights << 0.80, 0.10, 0.06, 0.04;
    return h;
}

// dt = 1e-6 (1 MHz) moves the fast pole -56674 rad/s by 5.5 % per sample,
// enough to see it; 2 nm RMS noise is a capacitive sensor's resolution.
// linear_measured is the same run without the hysteresis.
inline experiment_record triangle_experiment(double dt = 1e-6, int periods = 3, double noise_m = 2e-9,
                                             unsigned seed = 7) {
    const sloop::triangle<double> drive{.amplitude = 90.0, .frequency = 100.0};
    const auto hyst = stack_hysteresis();
    const auto plant = sloop::zoh(paper::plant(), dt);
    const int n = static_cast<int>(std::lround(periods / (drive.frequency * dt)));
    experiment_record rec{dt, Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
    std::mt19937 gen(seed);
    std::normal_distribution<double> noise(0.0, noise_m);
    auto hs = hyst.initial_state();
    sloop::vector<double, 2> x = sloop::vector<double, 2>::Zero(), xl = x;
    for (int k = 0; k < n; ++k) {
        const double u = drive.value(k * dt);
        rec.voltage(k) = u;
        rec.noise_free(k) = (plant.C * x)(0);
        rec.measured(k) = rec.noise_free(k) + noise(gen);
        rec.linear_measured(k) = (plant.C * xl)(0) + noise(gen);
        x = plant.next(x, sloop::vector<double, 1>(hyst.update(hs, u)));
        xl = plant.next(xl, sloop::vector<double, 1>(u));
    }
    return rec;
}


inline model_summary describe(const sloop::state_space<double, 2, 1, 1>& c) {
    const auto f = sloop::observable_coordinates(c);
    const Eigen::EigenSolver<sloop::matrix<double, 2, 2>> es(f.A, false);
    auto p1 = es.eigenvalues()(0), p2 = es.eigenvalues()(1);
    if (p1.real() < p2.real()) std::swap(p1, p2);
    // C = [1 0]: G(s) = (b1 s + b0) / (s^2 + a1 s + a0), b1 = CB, b0 = CAB + a1 CB
    const double a0 = -f.A(1, 0), a1 = -f.A(1, 1);
    const double b1 = f.B(0), b0 = f.B(1) + a1 * f.B(0);
    return {p1, p2, -b0 / b1, b0 / a0 + f.D(0, 0), f};
}

}  // namespace paper
