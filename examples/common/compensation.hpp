#pragma once
// The actuator of the compensation studies: a piezo Bouc-Wen element in
// front of the Table 1 dynamics, and the Prandtl-Ishlinskii model fitted to
// a quasi-static sweep of it, whose exact inverse is the feed-forward.

#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/fit_operators.hpp>
#include <sloop/hysteresis/prandtl_ishlinskii.hpp>
#include <sloop/sim/response.hpp>

#include <cmath>
#include <numbers>

namespace paper {

// A loop about 13 % of the stroke wide, a typical figure for stack actuators.
inline sloop::bouc_wen_hysteresis<double> bouc_wen_actuator() {
    return {.d = 1.0, .alpha = 0.35, .beta = 0.02, .gamma = 0.006};
}

struct fitted_operator {
    sloop::prandtl_ishlinskii<double, 10> model;
    double goodness_of_fit = 0;
};

// A 1 Hz cosine from 0 V whose peak decays from peak_voltage to 30 % of it,
// so the fit sees the major loop and nested minor loops.
inline fitted_operator identify_actuator(const sloop::bouc_wen_hysteresis<double>& bw, double peak_voltage) {
    const int n = 8000;
    Eigen::VectorXd v(n);
    for (int k = 0; k < n; ++k) {
        const double t = k / 1000.0;
        const double amplitude = 0.5 * peak_voltage * (1.0 - 0.1 * std::floor(t));
        v(k) = amplitude * (1.0 - std::cos(2.0 * std::numbers::pi * t));
    }
    const Eigen::VectorXd w = sloop::response_of(bw, v);
    auto pi = sloop::fit_prandtl_ishlinskii<10>(v, w);
    const double err = (pi.response(v) - w).norm() / (w.array() - w.mean()).matrix().norm();
    return {std::move(pi), 100.0 * (1.0 - err)};
}

}  // namespace paper
