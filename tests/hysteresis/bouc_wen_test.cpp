// Bouc-Wen: the exact per-sample piezo element against a fine time-domain
// integration of its ODE, the oscillator's response() against a second
// integrator, band-limited reconstruction against the analytic signal, and
// the benchmark's published data.

#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/io/csv.hpp>
#include <sloop/sim/response.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

namespace hysteresis_bouc_wen_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
// h' = alpha d v' - beta |v'| h - gamma v' |h| by classical RK4 in time, with
// v piecewise linear between the samples (v' constant on each segment).
double integrate_element(const bouc_wen_hysteresis<double>& e, const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    double h = 0.0;
    out.resize(v.size());
    out(0) = e.d * v(0) - h;
    const int fine = 4000;
    for (Eigen::Index k = 1; k < v.size(); ++k) {
        const double rate = v(k) - v(k - 1);  // per unit time, one sample = 1
        const auto f = [&](double x) { return e.alpha * e.d * rate - e.beta * std::abs(rate) * x - e.gamma * rate * std::abs(x); };
        const double dt = 1.0 / fine;
        for (int i = 0; i < fine; ++i) {
            const double k1 = f(h), k2 = f(h + 0.5 * dt * k1), k3 = f(h + 0.5 * dt * k2), k4 = f(h + dt * k3);
            h += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        out(k) = e.d * v(k) - h;
    }
    return h;
}
}  // namespace

TEST_CASE("piezo Bouc-Wen element matches a fine integration of its ODE", "[hysteresis][bouc_wen]") {
    // Coarse samples (25 per period) of a decaying sine, so that h changes
    // sign inside many samples and the exact zero-crossing logic is exercised.
    const int n = 200;
    Eigen::VectorXd v(n);
    for (int k = 0; k < n; ++k) v(k) = 3.0 * std::exp(-k / 150.0) * std::sin(2.0 * M_PI * k / 25.0);
    for (const auto& e : {bouc_wen_hysteresis<double>{.d = 1.5, .alpha = 0.4, .beta = 0.6, .gamma = 0.2},
                          bouc_wen_hysteresis<double>{.d = 1.0, .alpha = 0.5, .beta = 0.1, .gamma = 0.3},
                          bouc_wen_hysteresis<double>{.d = 2.0, .alpha = 0.3, .beta = 0.25, .gamma = 0.25}}) {
        Eigen::VectorXd reference;
        integrate_element(e, v, reference);
        const Eigen::VectorXd exact = response_of(e, v);
        // RK4 with 4000 steps per sample on a Lipschitz right-hand side whose
        // kink at h = 0 costs accuracy only in one step per crossing: 1e-9.
        CHECK((exact - reference).cwiseAbs().maxCoeff() <= 1e-9 * reference.cwiseAbs().maxCoeff());
    }
}

TEST_CASE("band-limited reconstruction reproduces a multisine between its samples", "[sim][response]") {
    for (const int n : {64, 63}) {  // even (split Nyquist bin) and odd record lengths
        Eigen::VectorXd u(n);
        const auto signal = [n](double k) {
            return 1.0 + std::sin(2.0 * M_PI * 3.0 * k / n) + 0.5 * std::cos(2.0 * M_PI * 17.0 * k / n + 0.3);
        };
        for (int k = 0; k < n; ++k) u(k) = signal(k);
        const int substeps = 3;
        const Eigen::VectorXd fine = reconstruct_input(u, input_hold::band_limited, substeps, true);
        double worst = 0.0;
        for (Eigen::Index i = 0; i < fine.size(); ++i)
            worst = std::max(worst, std::abs(fine(i) - signal(static_cast<double>(i) / (2 * substeps))));
        CHECK(worst <= 1e-12);
    }
}

TEST_CASE("Bouc-Wen oscillator response matches a second integrator", "[hysteresis][bouc_wen]") {
    // Midpoint rule with 400 steps per sample on the same first-order-held
    // input: an independent method. The |y'| kink of the Bouc-Wen law caps
    // both methods near second order, so the comparison checks agreement to
    // a few 1e-6 of the response and that RK4 converges toward the reference
    // (measured: 4.2e-5 at 8 sub-steps, 1.9e-6 at 32, 3.9e-7 at 128).
    const bouc_wen_oscillator<double> bw{};
    const double dt = 1.0 / 750.0;
    const int n = 600;
    Eigen::VectorXd u(n);
    for (int k = 0; k < n; ++k) u(k) = 80.0 * std::sin(2.0 * M_PI * 7.0 * k * dt) + 40.0 * std::sin(2.0 * M_PI * 31.0 * k * dt);
    Eigen::VectorXd reference(n);
    vector<double, 3> x = vector<double, 3>::Zero();
    const int m = 400;
    const double h = dt / m;
    for (int k = 0; k < n; ++k) {
        reference(k) = x(0);
        const double next = k + 1 < n ? u(k + 1) : u(k);
        for (int i = 0; i < m; ++i) {
            const vector<double, 1> u0(u(k) + static_cast<double>(i) / m * (next - u(k)));
            const vector<double, 1> um(u(k) + (i + 0.5) / m * (next - u(k)));
            const vector<double, 3> mid = x + 0.5 * h * bw.derivative(x, u0);
            x = x + h * bw.derivative(mid, um);
        }
    }
    const double scale = reference.cwiseAbs().maxCoeff();
    const auto error = [&](int substeps) {
        const Eigen::VectorXd y = response(bw, u, dt, {.hold = input_hold::first_order, .substeps = substeps});
        return (y - reference).cwiseAbs().maxCoeff() / scale;
    };
    const double e8 = error(8), e32 = error(32);
    CHECK(e32 <= 5e-6);
    CHECK(e32 <= e8 / 5.0);
}

TEST_CASE("benchmark test multisine with the published parameters", "[hysteresis][bouc_wen][data]") {
    const std::string path = std::string(SLOOP_DATA_DIR) + "/boucwen/test_multisine.csv";
    if (!std::ifstream(path)) {
        WARN("SKIPPED: " << path << " is missing");
        return;
    }
    const table t = read_csv(path);
    const Eigen::VectorXd u = t.vector_of("u");
    const Eigen::VectorXd y = t.vector_of("y");
    const bouc_wen_oscillator<double> bw{};
    const auto rmse = [&](const Eigen::VectorXd& yh) { return std::sqrt((yh - y).squaredNorm() / double(y.size())); };
    const double band = rmse(response(bw, u, 1.0 / 750.0, {.hold = input_hold::band_limited, .periods = 2}));
    const double zoh = rmse(response(bw, u, 1.0 / 750.0, {.hold = input_hold::zero_order, .periods = 2}));
    // The record is the true system's output: with the published parameters
    // the simulation must beat the best published black-box model (PNLSS,
    // 1.87e-5) by far, and zero-order hold must be at least ten times worse.
    CHECK(band < 1e-6);
    CHECK(zoh > 10.0 * band);
}

TEST_CASE("response rejects bad input", "[sim][response]") {
    const bouc_wen_oscillator<double> bw{};
    Eigen::VectorXd u = Eigen::VectorXd::Zero(10);
    CHECK_THROWS_AS(response(bw, u, 0.0), std::invalid_argument);
    u(3) = std::nan("");
    CHECK_THROWS_AS(response(bw, u, 1e-3), std::invalid_argument);
    CHECK_THROWS_AS(response(bw, Eigen::VectorXd::Zero(1), 1e-3), std::invalid_argument);
}

TEST_CASE("the issue's contract: default benchmark oscillator, band-limited response", "[hysteresis][contract]") {
    const bouc_wen_oscillator<double> bw{};
    CHECK(bw.mL == 2.0);
    CHECK(bw.cL == 10.0);
    CHECK(bw.kL == 5e4);
    CHECK(bw.alpha == 5e4);
    CHECK(bw.beta == 1e3);
    CHECK(bw.gamma == 0.8);
    CHECK(bw.delta == -1.1);
    CHECK(bw.nu == 1.0);
    // A slow periodic sine, 250 samples per period: band-limited and linear
    // interpolation differ by O((2 pi / 250)^2 / 8) ~ 8e-5 of the input, so
    // the responses agree to that order.
    const int n = 1000;
    Eigen::VectorXd u(n);
    for (int k = 0; k < n; ++k) u(k) = 50.0 * std::sin(2.0 * M_PI * 4.0 * k / n);
    const Eigen::VectorXd yb = response(bw, u, 1.0 / 750.0, {.hold = input_hold::band_limited});
    const Eigen::VectorXd yf = response(bw, u, 1.0 / 750.0, {.hold = input_hold::first_order});
    REQUIRE(yb.size() == n);
    CHECK((yb - yf).cwiseAbs().maxCoeff() <= 1e-3 * yb.cwiseAbs().maxCoeff());
}

TEST_CASE("Bouc-Wen models validate their parameters", "[hysteresis][bouc_wen][errors]") {
    CHECK_NOTHROW(bouc_wen_oscillator<double>{}.validate());
    CHECK_THROWS_WITH((bouc_wen_oscillator<double>{.mL = 0.0}.validate()),
                      "bouc_wen_oscillator: mL = 0, expected a finite mass > 0");
    CHECK_THROWS_WITH((bouc_wen_oscillator<double>{.nu = std::numeric_limits<double>::quiet_NaN()}.validate()),
                      Catch::Contains("nu = nan"));
    CHECK_THROWS_WITH((bouc_wen_oscillator<double>{.kL = std::numeric_limits<double>::infinity()}.validate()),
                      Catch::Contains("kL = inf"));
    const bouc_wen_hysteresis<double> element{.alpha = std::numeric_limits<double>::quiet_NaN()};
    CHECK_THROWS_WITH(element.validate(), Catch::Contains("bouc_wen_hysteresis: alpha = nan"));
    // The batch response checks the element and the record once per call.
    CHECK_THROWS_AS(response_of(element, Eigen::VectorXd::Zero(4)), std::invalid_argument);
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
    v(3) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(response_of(bouc_wen_hysteresis<double>{}, v), Catch::Contains("v(3) = nan"));
}
}  // namespace hysteresis_bouc_wen_test
