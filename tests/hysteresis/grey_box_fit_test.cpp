// Grey-box fitting recovers known parameters from simulated data, with
// Levenberg-Marquardt and with the BFGS optimizer policy.

#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/grey_box_fit.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/sim/response.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace sloop;

TEST_CASE("LM recovers the piezo Bouc-Wen element from its own output", "[hysteresis][grey_box]") {
    const bouc_wen_hysteresis<double> truth{.d = 2.0, .alpha = 0.4, .beta = 0.6, .gamma = 0.15};
    Eigen::VectorXd v(600);
    for (int k = 0; k < 600; ++k) v(k) = 1.5 * std::sin(2.0 * M_PI * k / 100.0) * (1.0 + 0.5 * std::cos(k / 90.0));
    const Eigen::VectorXd y = response_of(truth, v);
    vector<double, 4> start;
    start << 2.6, 0.28, 0.78, 0.1;  // about 30 % off
    const auto residuals = [&](const auto& p) {
        using T = typename std::decay_t<decltype(p)>::Scalar;
        const bouc_wen_hysteresis<T> m{.d = p(0), .alpha = p(1), .beta = p(2), .gamma = p(3)};
        return Eigen::Matrix<T, Eigen::Dynamic, 1>(response_of(m, Eigen::Matrix<T, Eigen::Dynamic, 1>(v.cast<T>())) -
                                                   y.cast<T>());
    };
    const auto fit = fit_grey_box<4>(residuals, start);
    CHECK(fit.converged);
    // Noise-free data and an exact model: the parameters come back to the
    // precision of the stopping rule.
    CHECK(fit.x(0) == Approx(2.0).epsilon(1e-7));
    CHECK(fit.x(1) == Approx(0.4).epsilon(1e-7));
    CHECK(fit.x(2) == Approx(0.6).epsilon(1e-7));
    CHECK(fit.x(3) == Approx(0.15).epsilon(1e-7));
}

TEST_CASE("LM recovers the benchmark oscillator's identifiable parameters", "[hysteresis][grey_box]") {
    const bouc_wen_oscillator<double> truth{};
    const double dt = 1.0 / 750.0;
    const int n = 1500;
    Eigen::VectorXd u(n);
    for (int k = 0; k < n; ++k)
        u(k) = 60.0 * std::sin(2.0 * M_PI * 5.0 * k * dt) + 40.0 * std::sin(2.0 * M_PI * 23.0 * k * dt + 1.0) +
               20.0 * std::sin(2.0 * M_PI * 61.0 * k * dt + 2.0);
    const response_options opt{.hold = input_hold::first_order, .substeps = 2};
    const Eigen::VectorXd y = response(truth, u, dt, opt);
    // Unknowns as factors on the true values; beta is fixed because with
    // nu = 1 only beta*gamma and beta*delta are identifiable.
    vector<double, 6> start;
    start << 1.2, 0.8, 1.2, 0.8, 1.2, 0.8;
    const auto residuals = [&](const auto& p) {
        using T = typename std::decay_t<decltype(p)>::Scalar;
        bouc_wen_oscillator<T> m;
        m.mL = p(0) * 2.0;
        m.cL = p(1) * 10.0;
        m.kL = p(2) * 5e4;
        m.alpha = p(3) * 5e4;
        m.gamma = p(4) * 0.8;
        m.delta = p(5) * -1.1;
        return Eigen::Matrix<T, Eigen::Dynamic, 1>(response(m, u, dt, opt) - y.cast<T>());
    };
    const auto fit = fit_grey_box<6>(residuals, start);
    CHECK(fit.converged);
    for (int i = 0; i < 6; ++i) CHECK(fit.x(i) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("BFGS policy on the sum of squares agrees with LM", "[hysteresis][grey_box]") {
    // y = a (1 - exp(-b t)): a small problem with a known answer (a, b) = (3, 0.7).
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(50, 0.0, 10.0);
    const Eigen::VectorXd y = 3.0 * (1.0 - (-0.7 * t.array()).exp());
    const auto residuals = [&](const auto& p) {
        using T = typename std::decay_t<decltype(p)>::Scalar;
        Eigen::Matrix<T, Eigen::Dynamic, 1> r(t.size());
        for (Eigen::Index k = 0; k < t.size(); ++k) {
            using std::exp;
            r(k) = p(0) * (T(1) - exp(-p(1) * t(k))) - y(k);
        }
        return r;
    };
    const vector<double, 2> x0(2.0, 1.0);
    const auto lm = fit_grey_box<2>(residuals, x0);
    const auto bf = fit_grey_box<2>(residuals, x0, bfgs{});
    CHECK(lm.x(0) == Approx(3.0).epsilon(1e-9));
    CHECK(lm.x(1) == Approx(0.7).epsilon(1e-9));
    CHECK(bf.x(0) == Approx(3.0).epsilon(1e-6));
    CHECK(bf.x(1) == Approx(0.7).epsilon(1e-6));
}
