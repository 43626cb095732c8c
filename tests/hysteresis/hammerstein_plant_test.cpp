// The Hammerstein plant in the core loop: against a closed-form first-order
// recursion, against the linear plant when the element is the identity, and
// with an exact compensator; no heap allocation per step.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/hammerstein_plant.hpp>
#include <sloop/hysteresis/prandtl_ishlinskii.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/response.hpp>
#include <sloop/loop/simulate.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

namespace {
std::atomic<long> allocations{0};
}
// Counts every heap allocation of the test program: all the replaceable
// non-aligned forms, so that every new pairs with the matching delete.
namespace {
void* counted(std::size_t n) {
    ++allocations;
    return std::malloc(n == 0 ? 1 : n);
}
}  // namespace
void* operator new(std::size_t n) {
    if (void* p = counted(n)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    if (void* p = counted(n)) return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace hysteresis_hammerstein_plant_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
state_space<double, 2, 1, 1> table1() {
    state_space<double, 2, 1, 1> p;
    p.A << 0.0, 1.0, -1.9512e7, -57018.0;
    p.B << 0.00591, -333.55;
    p.C << 1.0, 0.0;
    return p;
}
}  // namespace

TEST_CASE("Hammerstein plant matches the closed-form first-order recursion", "[hysteresis][hammerstein]") {
    // dx/dt = -a x + b w, w = PI[u] held per sample: x+ = e^{-a dt} x + b (1 - e^{-a dt}) / a * w.
    prandtl_ishlinskii<double, 3> pi;
    pi.thresholds << 0.0, 0.3, 0.8;
    pi.weights << 1.0, 0.5, 0.25;
    state_space<double, 1, 1, 1> lin;
    lin.A << -50.0;
    lin.B << 20.0;
    lin.C << 1.0;
    const auto plant = hammerstein(pi, lin);
    const double dt = 1e-3;
    Eigen::VectorXd u(400);
    for (int k = 0; k < 400; ++k) u(k) = 2.0 * std::sin(0.05 * k) + 0.3 * std::sin(0.31 * k);
    const Eigen::VectorXd y = response(plant, u, dt);
    const Eigen::VectorXd w = pi.response(u);
    const double e = std::exp(-50.0 * dt);
    double x = 0.0, worst = 0.0;
    for (int k = 0; k < 400; ++k) {
        worst = std::max(worst, std::abs(y(k) - x));
        x = e * x + 20.0 * (1.0 - e) / 50.0 * w(k);
    }
    // expm by Pade is accurate to rounding for this 1x1 case.
    CHECK(worst <= 1e-13 * y.cwiseAbs().maxCoeff());
    // Its memory changes only in its own stepper, so other holds are refused.
    CHECK_THROWS_AS(response(plant, u, dt, {.hold = input_hold::first_order}), std::invalid_argument);
}

TEST_CASE("identity element: the Hammerstein loop is the linear loop", "[hysteresis][hammerstein]") {
    prandtl_ishlinskii<double, 1> none;
    none.weights << 1.0;
    const auto drive = series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0});
    const pid<double> c{.kp = 2.0, .ki = 8000.0};
    const pwm<double> r{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.5};
    const horizon<double> h{.dt = 1e-5, .duration = 0.02};
    const auto a = simulate(closed_loop(r, c, drive, hammerstein(none, table1())), h);
    const auto b = simulate(closed_loop(r, c, drive, table1()), h);
    REQUIRE(a.size() == b.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a.output[k](0) - b.output[k](0)));
    CHECK(worst == 0.0);  // the same arithmetic, in the same order
}

TEST_CASE("an exact inverse in front of the element restores the linear loop", "[hysteresis][hammerstein]") {
    prandtl_ishlinskii<double, 6> actuator;
    actuator.thresholds << 0.0, 5.0, 10.0, 20.0, 30.0, 45.0;
    actuator.weights << 0.6, 0.15, 0.1, 0.08, 0.05, 0.02;
    const auto inv = actuator.inverse();
    const auto comp = hysteresis_cascade<decltype(inv), decltype(actuator)>{inv, actuator};
    const auto drive = series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0});
    const pid<double> c{.kp = 2.0, .ki = 8000.0};
    const triangle<double> r{.amplitude = 10e-6, .frequency = 100.0, .offset = 1e-6};
    const horizon<double> h{.dt = 1e-5, .duration = 0.02};
    const double j_comp = ise(closed_loop(r, c, drive, hammerstein(comp, table1())), h);
    const double j_lin = ise(closed_loop(r, c, drive, table1()), h);
    const double j_raw = ise(closed_loop(r, c, drive, hammerstein(actuator, table1())), h);
    // Composition is the identity to rounding, so the costs agree to ~1e-10.
    CHECK(j_comp == Approx(j_lin).epsilon(1e-9));
    CHECK(j_raw > 1.1 * j_lin);
}

TEST_CASE("the loop with a hysteresis plant allocates nothing per step", "[hysteresis][hammerstein]") {
    const bouc_wen_hysteresis<double> bw{.d = 1.0, .alpha = 0.35, .beta = 0.02, .gamma = 0.006};
    const auto plant = hammerstein(bw, table1());
    const auto loop = closed_loop(pwm<double>{.amplitude = 1.5e-6, .frequency = 100.0}, pid<double>{.kp = 2.0, .ki = 8000.0},
                                  series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0}), plant);
    const horizon<double> h{.dt = 1e-5, .duration = 0.01};
    double sum = 0.0;
    const long before = allocations.load();
    run(loop, h, [&](const sample_t<decltype(loop)>& s) { sum += s.e(0) * s.e(0); });
    CHECK(allocations.load() == before);
    CHECK(std::isfinite(sum));
}

TEST_CASE("a Hammerstein loop checks its element and its linear part once, at build and at run",
          "[hysteresis][hammerstein][errors]") {
    prandtl_ishlinskii<double, 2> actuator;
    actuator.thresholds << 0.0, 5.0;
    actuator.weights << 0.6, 0.15;
    const auto drive = series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0});
    const pid<double> c{.kp = 2.0, .ki = 8000.0};
    const step<double> r{.amplitude = 1e-6};
    auto bad = actuator;
    bad.thresholds(1) = -5.0;
    CHECK_THROWS_WITH(closed_loop(r, c, drive, hammerstein(bad, table1())),
                      "prandtl_ishlinskii: thresholds(1) = -5, expected a finite threshold >= 0");
    auto lin = table1();
    lin.A(1, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(closed_loop(r, c, drive, hammerstein(actuator, lin)),
                      Catch::Contains("state_space: A(1, 0) = nan"));
    // A loop assembled by hand skips closed_loop(...); run() checks it once.
    using P = decltype(hammerstein(bad, table1()));
    const closed_loop_t<step<double>, pid<double>, decltype(drive), P> by_hand{r, c, drive, hammerstein(bad, table1())};
    CHECK_THROWS_AS(ise(by_hand, horizon<double>{.dt = 1e-5, .duration = 1e-3}), std::invalid_argument);
    // A cascade's clamp between its operators: crossed limits are an error.
    const auto inv = actuator.inverse();
    const auto crossed = hysteresis_cascade<decltype(inv), decltype(actuator)>{inv, actuator, 10.0, 0.0};
    CHECK_THROWS_WITH(closed_loop(r, c, drive, hammerstein(crossed, table1())),
                      "hysteresis_cascade: lower = 10, expected a lower limit <= upper = 0");
}
}  // namespace hysteresis_hammerstein_plant_test
