#pragma once
// The exact step response of a continuous all-linear loop, for the stages
// that plot it (Fig. 11) and measure it (the step metrics of stage 7).

#include <sloop/blocks/state_space.hpp>
#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/discretize.hpp>

#include <type_traits>
#include <vector>

namespace paper {

// Step response of the continuous linear loop, exact at the sample times:
// the state jumps at t = 0 (an ideal derivative's impulse) and then follows
// the closed-loop matrix, advanced by its exact discretization.
template <class Loop>
std::vector<double> continuous_step_response(const Loop& loop, double amplitude, double dt, int n) {
    const auto m = sloop::linear_closed_loop(loop);
    constexpr int N = std::remove_cvref_t<decltype(m)>::max_states;
    const sloop::state_space<double, N, 1, 1> ss{m.A, m.B, m.cy, sloop::matrix<double, 1, 1>::Constant(m.dy)};
    const auto d = sloop::zoh(ss, dt);
    sloop::vector<double, N> x = m.jump * amplitude;
    std::vector<double> y;
    for (int k = 0; k < n; ++k) {
        y.push_back((m.cy * x)(0) + m.dy * amplitude);
        x = d.A * x + d.B * amplitude;
    }
    return y;
}

// The same at the given times (any spacing), each from t = 0+ by the exact
// matrix exponential of the closed loop over that time.
template <class Loop>
std::vector<double> continuous_step_response_at(const Loop& loop, double amplitude, const std::vector<double>& times) {
    const auto m = sloop::linear_closed_loop(loop);
    constexpr int N = std::remove_cvref_t<decltype(m)>::max_states;
    const sloop::state_space<double, N, 1, 1> ss{m.A, m.B, m.cy, sloop::matrix<double, 1, 1>::Constant(m.dy)};
    const sloop::vector<double, N> x0 = m.jump * amplitude;
    std::vector<double> y;
    for (const double t : times) {
        const auto d = sloop::zoh(ss, t);
        y.push_back((m.cy * (d.A * x0 + d.B * amplitude))(0) + m.dy * amplitude);
    }
    return y;
}

}  // namespace paper
