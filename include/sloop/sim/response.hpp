#pragma once
// Open-loop response of a SISO plant to a sampled input record, with the
// input between samples rebuilt by zero-order hold, first-order hold, or
// band-limited (trigonometric) interpolation of a periodic record.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>
#include <sloop/sim/stepper.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace sloop {

enum class input_hold {
    zero_order,    // u held over each sample (what a DAC does)
    first_order,   // straight line from u_k to u_{k+1}
    band_limited,  // the periodic record's Fourier series: exact for a multisine
};

struct response_options {
    input_hold hold = input_hold::zero_order;
    int substeps = 4;  // RK4 steps per sample for a plant integrated numerically
    // Run the periodic record this many times and return the last period,
    // which approximates periodic steady state. 1: a single run from rest.
    int periods = 1;
};

// The input at RK4 nodes: fine(k L + j) = u(t_k + j dt / L), L = 2 substeps.
[[nodiscard]] inline Eigen::VectorXd reconstruct_input(const Eigen::VectorXd& u, input_hold hold, int substeps,
                                                       bool periodic) {
    const Eigen::Index n = u.size();
    const Eigen::Index l = 2 * substeps;
    Eigen::VectorXd fine(n * l);
    if (hold == input_hold::band_limited) {
        // Zero-pad the spectrum; the Nyquist bin of an even record is split
        // between +fs/2 and -fs/2 so that the interpolant stays real.
        Eigen::FFT<double> fft;
        std::vector<double> time(u.data(), u.data() + n);
        std::vector<std::complex<double>> spec;
        fft.fwd(spec, time);
        std::vector<std::complex<double>> big(static_cast<std::size_t>(n * l), {0.0, 0.0});
        const Eigen::Index half = (n - 1) / 2;
        for (Eigen::Index k = 0; k <= half; ++k) big[static_cast<std::size_t>(k)] = spec[static_cast<std::size_t>(k)];
        for (Eigen::Index k = 1; k <= half; ++k)
            big[static_cast<std::size_t>(n * l - k)] = spec[static_cast<std::size_t>(n - k)];
        if (n % 2 == 0) {
            big[static_cast<std::size_t>(n / 2)] = 0.5 * spec[static_cast<std::size_t>(n / 2)];
            big[static_cast<std::size_t>(n * l - n / 2)] = 0.5 * spec[static_cast<std::size_t>(n / 2)];
        }
        std::vector<double> out;
        fft.inv(out, big);
        for (Eigen::Index i = 0; i < n * l; ++i) fine(i) = out[static_cast<std::size_t>(i)] * static_cast<double>(l);
        return fine;
    }
    for (Eigen::Index k = 0; k < n; ++k) {
        const double next = k + 1 < n ? u(k + 1) : (periodic ? u(0) : u(k));
        for (Eigen::Index j = 0; j < l; ++j) {
            const double f = static_cast<double>(j) / static_cast<double>(l);
            fine(k * l + j) = hold == input_hold::zero_order ? u(k) : u(k) + f * (next - u(k));
        }
    }
    return fine;
}

// y_k = output(x(t_k), u_k) for k = 0..n-1 from the plant's initial state.
template <Plant P>
[[nodiscard]] Eigen::Matrix<scalar_t<P>, Eigen::Dynamic, 1> response(const P& plant, const Eigen::VectorXd& u, double dt,
                                                                    response_options opt = {}) {
    static_assert(P::inputs == 1 && P::outputs == 1, "response: the plant must have one input and one output");
    using S = scalar_t<P>;
    using X = typename P::state_type;
    if (u.size() < 2) throw std::invalid_argument("response: the input record needs at least two samples");
    if (!u.allFinite()) throw std::invalid_argument("response: the input record holds a non-finite sample");
    detail::require_sample_time("response", "dt", dt);
    if (opt.substeps < 1 || opt.periods < 1) throw std::invalid_argument("response: substeps and periods must be >= 1");
    const Eigen::Index n = u.size();
    Eigen::Matrix<S, Eigen::Dynamic, 1> y(n);
    const long long total = static_cast<long long>(n) * opt.periods;
    const Eigen::Index first_kept = static_cast<Eigen::Index>(total - n);

    // Exactly sampled plants (linear under ZOH, or self-sampling): the stepper.
    if (opt.hold == input_hold::zero_order && (LinearPlant<P> || SelfSampling<P, double>)) {
        const auto stepper = make_stepper<S>(plant, dt);
        auto x = stepper.initial_state();
        for (long long i = 0; i < total; ++i) {
            const vector<S, 1> ui = vector<S, 1>::Constant(S(u(static_cast<Eigen::Index>(i % n))));
            if (i >= first_kept) y(static_cast<Eigen::Index>(i - first_kept)) = stepper.output(x, ui)(0);
            stepper.advance(x, ui);
        }
        return y;
    }

    // A self-sampling plant (a Hammerstein plant) keeps memory that only its
    // own stepper updates: integrating its derivative would freeze it.
    if constexpr (SelfSampling<P, double>) {
        throw std::invalid_argument(
            "response: this plant advances itself once per sample; only input_hold::zero_order applies to it");
    }
    const Eigen::VectorXd fine = reconstruct_input(u, opt.hold, opt.substeps, opt.periods > 1);
    const Eigen::Index l = 2 * opt.substeps;
    const S h = S(dt / opt.substeps);
    X x = plant.initial_state();
    auto at = [&](Eigen::Index i) -> vector<S, 1> { return vector<S, 1>::Constant(S(fine(i % (n * l)))); };
    for (long long i = 0; i < total; ++i) {
        const Eigen::Index k = static_cast<Eigen::Index>(i % n);
        if (i >= first_kept) y(static_cast<Eigen::Index>(i - first_kept)) = plant.output(x, at(k * l))(0);
        for (int m = 0; m < opt.substeps; ++m) {
            const Eigen::Index j = k * l + 2 * m;
            const auto u0 = at(j), um = at(j + 1);
            const Eigen::Index je = j + 2;
            // The step's end node: the next sample's first node, wrapping only for a periodic record.
            const auto u1 = (je < n * l || opt.periods > 1 || opt.hold == input_hold::band_limited) ? at(je) : at(n * l - 1);
            detail::rk4_step(plant, x, h, u0, um, u1);
        }
        if (!all_finite(x)) throw std::runtime_error("response: the plant's state is no longer finite (it diverged)");
    }
    return y;
}

}  // namespace sloop
