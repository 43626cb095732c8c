// Grey-box fitting recovers known parameters from simulated data, with
// Levenberg-Marquardt and with the BFGS optimizer policy.

#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/grey_box_fit.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/sim/response.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

namespace hysteresis_grey_box_fit_test {  // the names of this file stay its own in a unity build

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

namespace {
// y = a (1 - exp(-b t)) with a wall: beyond b > wall the residuals (or only
// their derivatives, which a dual-number run sees) are NaN. One functor type
// for every case keeps the instantiations down.
struct walled_exponential {
    enum class wall_kind { none, value, jacobian };
    Eigen::VectorXd t, y;
    double wall = std::numeric_limits<double>::infinity();
    wall_kind kind = wall_kind::none;

    template <class T>
    Eigen::Matrix<T, Eigen::Dynamic, 1> operator()(const vector<T, 2>& p) const {
        using std::exp;
        Eigen::Matrix<T, Eigen::Dynamic, 1> r(t.size());
        for (Eigen::Index k = 0; k < t.size(); ++k) r(k) = p(0) * (T(1) - exp(-p(1) * t(k))) - y(k);
        const bool beyond = value_of(p(1)) > wall;
        const bool hit = kind == wall_kind::value || (kind == wall_kind::jacobian && !std::is_same_v<T, double>);
        if (beyond && hit) r(0) = r(0) * std::numeric_limits<double>::quiet_NaN();
        return r;
    }
    [[nodiscard]] double sum_of_squares(const vector<double, 2>& p) const { return (*this)(p).squaredNorm(); }
};

walled_exponential make_problem(double a, double b) {
    walled_exponential f;
    f.t = Eigen::VectorXd::LinSpaced(50, 0.0, 10.0);
    f.y = a * (1.0 - (-b * f.t.array()).exp());
    return f;
}
}  // namespace

TEST_CASE("LM validates its options", "[hysteresis][grey_box][errors]") {
    const auto f = make_problem(3.0, 0.7);
    const vector<double, 2> x0(1.0, 0.3);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // The case: a NaN damping made every step NaN, reported as converged.
    CHECK_THROWS_WITH(levenberg_marquardt{.initial_damping = nan}.minimize_residuals(f, x0),
                      "levenberg_marquardt: initial_damping = nan, expected a finite value > 0 (the damping relative "
                      "to max diag(J'J))");
    CHECK_THROWS_AS(levenberg_marquardt{.initial_damping = 0.0}.minimize_residuals(f, x0), std::invalid_argument);
    CHECK_THROWS_WITH(levenberg_marquardt{.tol_x = -1.0}.minimize_residuals(f, x0), Catch::Contains("tol_x = -1"));
    CHECK_THROWS_WITH(levenberg_marquardt{.tol_f = nan}.minimize_residuals(f, x0), Catch::Contains("tol_f = nan"));
    CHECK_THROWS_WITH(levenberg_marquardt{.max_iterations = -1}.minimize_residuals(f, x0),
                      Catch::Contains("max_iterations = -1"));
    CHECK_THROWS_AS(fit_grey_box<2>(f, vector<double, 2>(nan, 0.3)), std::invalid_argument);
}

TEST_CASE("LM treats non-finite residuals after a step as a rejected step", "[hysteresis][grey_box][errors]") {
    auto f = make_problem(3.0, 0.7);
    const vector<double, 2> x0(1.0, 0.3);
    // A wall beyond the minimum: rejected steps shrink until they stay inside,
    // and the fit still reaches the known answer (3, 0.7).
    for (auto kind : {walled_exponential::wall_kind::value, walled_exponential::wall_kind::jacobian}) {
        f.kind = kind;
        f.wall = 1.2;
        const auto fit = fit_grey_box<2>(f, x0);
        CHECK(fit.converged);
        CHECK(fit.x(0) == Approx(3.0).epsilon(1e-8));
        CHECK(fit.x(1) == Approx(0.7).epsilon(1e-8));
    }
    // The case: the Jacobian turns NaN past b = 0.5, short of the
    // minimum. It reported converged/tolerance with a value of inf; now the
    // point stays on the finite side and is not called converged.
    f.kind = walled_exponential::wall_kind::jacobian;
    f.wall = 0.5;
    const auto stuck = fit_grey_box<2>(f, x0);
    CHECK_FALSE(stuck.converged);
    CHECK(stuck.reason != stop_reason::tolerance);
    CHECK(std::isfinite(stuck.value));
    CHECK(stuck.x(1) <= 0.5);
    CHECK(stuck.value == Approx(f.sum_of_squares(stuck.x)).epsilon(1e-12));
    // A start beyond the wall: no finite start, not converged, value +inf.
    f.kind = walled_exponential::wall_kind::value;
    f.wall = 0.2;
    const auto none = fit_grey_box<2>(f, x0);
    CHECK_FALSE(none.converged);
    CHECK(none.reason == stop_reason::non_finite_start);
    CHECK(std::isinf(none.value));
}

TEST_CASE("LM property: never converged on a non-finite value, converged means a zero residual",
          "[hysteresis][grey_box]") {
    // Seeded random zero-residual problems (truth a in [0.5, 5], b in [0.2, 2])
    // with random starts (factors 0.3..3 off) and random walls of both kinds,
    // beyond or short of the minimum. Whatever happens the reported value is
    // the sum of squares at the reported point, finite; a converged fit is at
    // the global minimum 0 (to 1e-10 of ||y||^2: the stopping rule's precision
    // on a problem with O(1) curvature), so a wall is never mistaken for it.
    std::mt19937 gen(170417);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int converged = 0, stopped = 0;
    for (int trial = 0; trial < 150; ++trial) {
        const double a = 0.5 + 4.5 * unit(gen), b = 0.2 + 1.8 * unit(gen);
        auto f = make_problem(a, b);
        const vector<double, 2> x0(a * std::pow(10.0, unit(gen) - 0.5), b * std::pow(10.0, unit(gen) - 0.5));
        const double u = unit(gen);
        f.kind = u < 0.2 ? walled_exponential::wall_kind::none
                         : (u < 0.6 ? walled_exponential::wall_kind::value : walled_exponential::wall_kind::jacobian);
        // The wall between the start and twice the larger of start and truth.
        f.wall = x0(1) * (1.0 + 1e-3) + unit(gen) * 2.0 * std::max(x0(1), b);
        const auto fit = fit_grey_box<2>(f, x0);
        INFO("trial " << trial << " truth " << a << ", " << b << " start " << x0.transpose() << " wall " << f.wall
                      << " reason " << to_string(fit.reason));
        REQUIRE(fit.x.allFinite());
        REQUIRE(std::isfinite(fit.value));
        if (f.kind != walled_exponential::wall_kind::none) CHECK(fit.x(1) <= f.wall);
        CHECK(fit.value == Approx(f.sum_of_squares(fit.x)).epsilon(1e-12));
        if (fit.converged) {
            ++converged;
            CHECK(fit.value <= 1e-10 * f.y.squaredNorm());
        } else {
            ++stopped;
            CHECK(fit.reason != stop_reason::tolerance);
        }
    }
    INFO("converged " << converged << " stopped " << stopped);
    CHECK(converged > 50);  // most walls lie beyond the minimum
    CHECK(stopped > 5);     // and some short of it
}
}  // namespace hysteresis_grey_box_fit_test
