// From measured data to a tuned loop, on a real piezo stack (PI P-885.91 with
// a capacitive sensor, sampled at 200 Hz): load the record, choose the order,
// identify a fixed-size model, validate it on data it has not seen, take it
// to continuous time, find the stable gains of the 200 Hz loop, tune a PID
// and simulate the tuned loop. docs/tutorial.md walks through it piece by
// piece; every number there is printed here.
//
//   sloop_tutorial [DATA_DIR]      (default: SLOOP_DATA_DIR, the repository's data/)

#include <sloop/sloop.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace sloop;

namespace {

// The largest value of one gain (the others held) for which the loop,
// sampled at dt, is stable: grow until unstable, then bisect. The analysis
// layer gives this interval exactly for the continuous loop only.
template <class L>
double sampled_gain_limit(const L& loop, double pid<double>::*gain, double dt, double start) {
    auto stable_at = [&](double g) {
        L l = loop;
        l.controller.*gain = g;
        return sampled_stable(l, dt);
    };
    double lo = 0.0, hi = start;
    for (int i = 0; i < 60 && stable_at(hi); ++i) {
        lo = hi;
        hi *= 2.0;
    }
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (stable_at(mid) ? lo : hi) = mid;
    }
    return lo;
}

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

}  // namespace

int main(int argc, char** argv) try {
    // [load]
    const std::string dir = argc > 1 ? argv[1] : SLOOP_DATA_DIR;
    const std::string file = dir + "/piezo/p885_feedforward_test.csv";
    if (!std::filesystem::is_regular_file(file)) {
        std::fprintf(stderr, "sloop_tutorial: data file '%s' not found (the repository ships it in data/; "
                     "pass the data folder as the first argument)\n", file.c_str());
        return 2;
    }
    const double dt = 0.005;  // the record's 200 Hz
    identification_data all = read_identification_data(file, {"voltage_V"}, {"sensor"}, dt);
    std::printf("loaded %lld samples of voltage_V -> sensor, dt = %g s\n", static_cast<long long>(all.samples()), dt);
    // [end]

    // [operating-point]
    // Subspace models have no offset: work in deviations from the mean.
    const double u0 = all.u.mean(), y0 = all.y.mean();
    all.u.array() -= u0;
    all.y.array() -= y0;
    const Eigen::Index half = all.samples() / 2;
    const identification_data est = make_identification_data(all.u.topRows(half), all.y.topRows(half), dt);
    const identification_data val =
        make_identification_data(all.u.bottomRows(all.samples() - half), all.y.bottomRows(all.samples() - half), dt);
    std::printf("operating point %.4f V, sensor %.3f; estimation %lld samples, validation %lld\n", u0, y0,
                static_cast<long long>(est.samples()), static_cast<long long>(val.samples()));
    // [end]

    // [order]
    const Eigen::VectorXd sv = subspace_singular_values(est.u, est.y);
    const int suggested = suggest_order(sv, 10);
    std::printf("singular values:");
    for (int k = 0; k < 6; ++k) std::printf(" %.3g", sv(k));
    std::printf("\nsuggested order %d (log10 gaps %.2f after 1, %.2f after 2)\n", suggested, std::log10(sv(0) / sv(1)),
                std::log10(sv(1) / sv(2)));
    // [end]

    // [identify]
    // 20 block rows span 0.1 s of the record, 2.4 time constants of the
    // slow pole; the default for order 2 (4 rows, 20 ms) validates about as well.
    const subspace_options opt{.block_rows = 20};
    const auto first = n4sid<1>(est, opt);
    const auto id = n4sid<2>(est, opt);
    // The validation half starts from x = 0, the operating point: the slowest
    // pole forgets the initial state within about 40 samples of 7078.
    const vector<double, 1> x1 = vector<double, 1>::Zero();
    const vector<double, 2> x_val = vector<double, 2>::Zero();
    const double fit1 = goodness_of_fit(first.model, x1, val.u, val.y);
    const double fit_est = goodness_of_fit(id, est.u, est.y);
    const double fit_val = goodness_of_fit(id.model, x_val, val.u, val.y);
    std::printf("validation fit: order 1 %.2f %%, order 2 %.2f %% (estimation %.2f %%)\n", fit1, fit_val, fit_est);
    const residual_analysis ra = analyze_residuals(id.model, x_val, val.u, val.y);
    std::printf("residuals: white %s (%d of 25 lags outside), independent of the input %s (%d of 51 outside)\n",
                ra.white ? "yes" : "no", ra.auto_outside, ra.independent ? "yes" : "no", ra.cross_outside);
    // [end]

    // [d2c]
    const state_space<double, 2, 1, 1> plant = d2c(id.model);
    const Eigen::EigenSolver<matrix<double, 2, 2>> poles(plant.A, false);
    const double dc_gain = -(plant.C * plant.A.inverse() * plant.B)(0, 0);
    std::printf("continuous poles %.2f %+.2fi, %.2f %+.2fi rad/s; dc gain %.3f sensor units per volt\n",
                poles.eigenvalues()(0).real(), poles.eigenvalues()(0).imag(), poles.eigenvalues()(1).real(),
                poles.eigenvalues()(1).imag(), dc_gain);
    // [end]

    // [loop]
    // The drive stays inside 0 .. 3.6 V, the range of the sine record; in
    // deviations that is [-u0, 3.6 - u0]. The reference steps +-10 sensor
    // units around the operating point every second.
    const saturation<double> drive{-u0, 3.6 - u0};
    const pwm<double> reference{.amplitude = 20.0, .frequency = 0.5, .duty = 0.5, .offset = -10.0};
    const auto loop = closed_loop(reference, pid<double>{}, drive, plant);
    // [end]

    // [stability]
    // Analysis needs a linear drive: the saturation's small-signal gain, 1.
    const auto linear = small_signal_loop(loop);
    // A tiny present ki picks the interval that starts at 0.
    const stable_gain_set ki_continuous =
        stable_interval(linear.with_controller(pid<double>{.ki = 1e-9}), &pid<double>::ki);
    const double ki_max = sampled_gain_limit(linear, &pid<double>::ki, dt, 1.0);
    const double kp_max = sampled_gain_limit(linear, &pid<double>::kp, dt, 0.01);
    const double kd_max = sampled_gain_limit(linear, &pid<double>::kd, dt, 1e-4);
    std::printf("integral only: continuous loop stable for 0 < ki < %.3f, the 200 Hz loop for ki < %.3f\n",
                ki_continuous.upper, ki_max);
    std::printf("alone at 200 Hz: kp < %.4f, kd < %.6f\n", kp_max, kd_max);
    // [end]

    // [tune]
    const horizon<double> h{.dt = dt, .duration = 4.0};
    const auto start = loop.with_controller(pid<double>{.ki = 0.25 * ki_max});
    const auto t = tune(start, h, nelder_mead{}, Eigen::Vector3d(0.0, 0.01 * ki_max, 0.0),
                        Eigen::Vector3d(kp_max, ki_max, kd_max));
    std::printf("tuned kp %.5f, ki %.4f, kd %.3e in %ld cost evaluations, %.2f s (%s)\n", t.controller.kp,
                t.controller.ki, t.controller.kd, t.evaluations, t.seconds, std::string(to_string(t.reason)).c_str());
    std::printf("ISE: start %.4f, tuned %.4f sensor units^2 s\n", t.start_cost, t.cost);
    // [end]

    // [simulate]
    const auto tuned = loop.with_controller(t.controller);
    const auto tr = simulate(tuned, h);
    const bool stable = sampled_stable(small_signal_loop(tuned), dt);
    double peak = 0.0, v_min = 1e300, v_max = -1e300, settle = 0.0;
    for (std::size_t k = 0; k < tr.size(); ++k) {
        v_min = std::min(v_min, tr.drive[k](0));
        v_max = std::max(v_max, tr.drive[k](0));
        if (tr.time[k] < 1.0) {  // the first step, 0 -> +10
            peak = std::max(peak, tr.output[k](0));
            if (std::abs(tr.error[k](0)) > 0.2) settle = tr.time[k] + dt;  // 2 % band
        }
    }
    std::printf("tuned loop at 200 Hz: stable %s, ISE %.4f, overshoot %.1f %%, 2 %% settling %.3f s, "
                "drive %.3f .. %.3f V\n",
                stable ? "yes" : "no", ise(tuned, h), 100.0 * (peak - 10.0) / 10.0, settle, u0 + v_min, u0 + v_max);
    // [end]

    // [checks]
    const bool fit_ok = fit_val >= 90.0;
    const bool order_ok = fit_val >= fit1 + 2.0;
    const bool tune_ok = stable && t.cost < t.start_cost && !tr.diverged;
    std::printf("checks: validation fit >= 90 %% %s, order 2 >= order 1 + 2 points %s, tuning %s\n",
                verdict(fit_ok), verdict(order_ok), verdict(tune_ok));
    return fit_ok && order_ok && tune_ok ? 0 : 1;
    // [end]
} catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
}
