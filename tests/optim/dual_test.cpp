// The dual scalar against closed-form derivatives, inside Eigen, and through
// the sampled-data kernel (ise of a loop with a pid<dual>) against central
// differences of the double kernel.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/dual.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/optim/gradient.hpp>
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"

#include <cmath>
#include <random>

namespace optim_dual_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using d2 = dual<double, 2>;

TEST_CASE("dual arithmetic and math match closed-form derivatives", "[dual]") {
    const d2 x = d2::variable(0.7, 0), y = d2::variable(1.3, 1);
    using std::atan2;
    using std::exp;
    using std::log;
    using std::pow;
    using std::sin;
    using std::sqrt;
    // f = sin(x) e^y / (1 + x^2) + x^2.5 + atan2(y, x) + log(x y) + sqrt(y) - 3 x / y
    const d2 f = sin(x) * exp(y) / (1.0 + x * x) + pow(x, 2.5) + atan2(y, x) + log(x * y) + sqrt(y) - 3 * x / y;
    const double xv = 0.7, yv = 1.3;
    const double q = 1.0 + xv * xv;
    const double fv = std::sin(xv) * std::exp(yv) / q + std::pow(xv, 2.5) + std::atan2(yv, xv) + std::log(xv * yv) +
                      std::sqrt(yv) - 3 * xv / yv;
    const double fx = std::exp(yv) * (std::cos(xv) * q - 2 * xv * std::sin(xv)) / (q * q) + 2.5 * std::pow(xv, 1.5) -
                      yv / (xv * xv + yv * yv) + 1 / xv - 3 / yv;
    const double fy = std::sin(xv) * std::exp(yv) / q + xv / (xv * xv + yv * yv) + 1 / yv + 0.5 / std::sqrt(yv) +
                      3 * xv / (yv * yv);
    CHECK(f.value() == Approx(fv).epsilon(1e-14));
    CHECK(f.derivative(0) == Approx(fx).epsilon(1e-13));
    CHECK(f.derivative(1) == Approx(fy).epsilon(1e-13));

    // Comparisons see the value only; abs flips the gradient with the sign.
    CHECK(x < y);
    CHECK(x < 1.0);
    CHECK(2.0 > x);
    const d2 m = abs(x - y);
    CHECK(m.value() == Approx(0.6));
    CHECK(m.derivative(0) == -1.0);
    CHECK(m.derivative(1) == 1.0);
    CHECK(value_of(f) == f.value());
    CHECK(is_finite(f));
    CHECK_FALSE(is_finite(d2(std::numeric_limits<double>::infinity())));
}

TEST_CASE("Eigen matrices of dual", "[dual]") {
    Eigen::Matrix<d2, 2, 2> A;
    A << d2::variable(2.0, 0), 1.0, 0.5, d2::variable(3.0, 1);
    const Eigen::Matrix<d2, 2, 1> v(1.0, 2.0);
    const Eigen::Matrix<d2, 2, 1> w = A * v;  // (2 a + 2, 0.5 + 2 b)
    CHECK(w(0).value() == 4.0);
    CHECK(w(0).derivative(0) == 1.0);
    CHECK(w(1).derivative(1) == 2.0);
    const d2 n = w.squaredNorm();  // (a + 2)^2 + (0.5 + 2 b)^2 -> d/da = 2 (a + 2) = 8, d/db = 4 (0.5 + 2 b) = 26
    CHECK(n.derivative(0) == Approx(8.0));
    CHECK(n.derivative(1) == Approx(26.0));
    const d2 det = A.determinant();  // a b - 0.5
    CHECK(det.value() == Approx(5.5));
    CHECK(det.derivative(0) == Approx(3.0));
    // Mixed dual x double expressions through ScalarBinaryOpTraits.
    const Eigen::Matrix2d B = Eigen::Matrix2d::Identity() * 2.0;
    const Eigen::Matrix<d2, 2, 2> C = A.cwiseProduct(B.cast<d2>());
    CHECK(C(0, 0).derivative(0) == 2.0);
}

namespace {
using sloop_test::paper_plant;

template <class S>
pid<S> make_pid(S kp, S ki, S kd) {
    pid<S> c;
    c.kp = kp;
    c.ki = ki;
    c.kd = kd;
    c.filter_time = S(5e-5);
    return c;
}

// ise of the loop at gains g, and its gradient by dual numbers and by central differences.
template <class Drive>
void check_kernel_gradient(const Drive& drive, const Eigen::Vector3d& g) {
    using d3 = dual<double, 3>;
    const pwm<double> ref{1.5e-6, 100.0, 0.5};
    const horizon<double> h{1e-5, 0.02};
    const auto plant = paper_plant();
    const auto loop = closed_loop(ref, make_pid(d3::variable(g(0), 0), d3::variable(g(1), 1), d3::variable(g(2), 2)),
                                  drive, plant);
    static_assert(std::is_same_v<typename decltype(loop)::scalar_type, d3>,
                  "a pid on dual numbers makes the whole loop run on dual numbers");
    const d3 j = ise(loop, h);
    const auto plain = [&](const Eigen::Vector3d& x) {
        return ise(closed_loop(ref, make_pid(x(0), x(1), x(2)), drive, plant), h);
    };
    REQUIRE(std::isfinite(j.value()));
    CHECK(j.value() == Approx(plain(g)).epsilon(1e-14));
    for (int i = 0; i < 3; ++i) {
        // Step 1e-6 relative: truncation (h^2 ~ 1e-12) and rounding (1e-16 / 1e-6) both far below 1e-5.
        const double step = 1e-6 * std::abs(g(i));
        Eigen::Vector3d a = g, b = g;
        a(i) += step;
        b(i) -= step;
        const double fd = (plain(a) - plain(b)) / (a(i) - b(i));
        INFO("gain " << i << " at " << g.transpose());
        CHECK(j.derivative(i) == Approx(fd).epsilon(1e-5));
    }
}
}  // namespace

TEST_CASE("exact gradient of the sampled ISE through the kernel vs central differences", "[dual][kernel]") {
    std::mt19937 gen(2026);
    std::uniform_real_distribution<double> kp(0.5, 3.0), ki(100.0, 3000.0), kd(1e-5, 1e-4);
    SECTION("linear drive, random gains") {
        for (int k = 0; k < 4; ++k) check_kernel_gradient(gain<double>{sloop_test::converter}, Eigen::Vector3d(kp(gen), ki(gen), kd(gen)));
    }
    SECTION("scenario B drive with the 0..180 V limit") {
        // Between the instants where the saturation switches the ISE is smooth;
        // at these gains no switch lies within the difference step.
        check_kernel_gradient(series(gain<double>{sloop_test::converter}, saturation<double>{sloop_test::drive_lower, sloop_test::drive_upper}), Eigen::Vector3d(2.0, 8.0, 1e-4));
    }
}

TEST_CASE("value_and_gradient uses dual numbers; central differences agree on random points", "[dual]") {
    const auto f = [](const auto& x) {
        using std::exp;
        using std::sin;
        return sin(x[0]) * x[1] + exp(0.3 * x[2]) * x[0] * x[0] - x[1] * x[2];
    };
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int k = 0; k < 10; ++k) {
        const Eigen::Vector3d x(u(gen), u(gen), u(gen));
        Eigen::Vector3d g;
        const double v = value_and_gradient<3>(f, x, g);
        CHECK(v == Approx(f(x)));
        const Eigen::Vector3d c = central_difference_gradient<3>(f, x);
        // Central differences with h = cbrt(eps) are accurate to about eps^(2/3) ~ 4e-11 times the scale.
        CHECK((g - c).cwiseAbs().maxCoeff() < 1e-8 * (1.0 + g.cwiseAbs().maxCoeff()));
        const Eigen::Vector3d exact(std::cos(x(0)) * x(1) + 2 * x(0) * std::exp(0.3 * x(2)), std::sin(x(0)) - x(2),
                                    0.3 * std::exp(0.3 * x(2)) * x(0) * x(0) - x(1));
        CHECK((g - exact).cwiseAbs().maxCoeff() < 1e-14 * (1.0 + exact.cwiseAbs().maxCoeff()));
    }
}
}  // namespace optim_dual_test
