// Reference signals: values at chosen instants, rest before t = 0, edges.
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace sloop;

TEST_CASE("step is zero before t = 0 and before its time", "[reference]") {
    const step<double> s{.amplitude = 2.0, .time = 0.5};
    CHECK(s.value(-1.0) == 0.0);
    CHECK(s.value(0.25) == 0.0);
    CHECK(s.value(0.5) == 2.0);
    CHECK(s.next_change(0.0) == 0.5);
    CHECK(std::isinf(s.next_change(0.5)));
}

TEST_CASE("pwm starts high, spends duty of each period high", "[reference][pwm]") {
    const pwm<double> p{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.3, .offset = 1e-7};
    CHECK(p.value(-1e-9) == 0.0);
    CHECK(p.value(0.0) == Approx(1.6e-6));
    CHECK(p.value(0.0029) == Approx(1.6e-6));
    CHECK(p.value(0.0031) == Approx(1e-7));
    CHECK(p.value(0.0101) == Approx(1.6e-6));
    CHECK(p.next_change(0.0) == Approx(0.003));
    CHECK(p.next_change(0.004) == Approx(0.01));
    CHECK(p.next_change(0.0105) == Approx(0.013));
    CHECK_NOTHROW(p.validate());
}

TEST_CASE("pwm duty_sequence applies one duty per period, cyclically", "[reference][pwm]") {
    pwm<double> p{.amplitude = 1.0, .frequency = 10.0};
    p.duty_sequence = {0.2, 0.6, 1.0, 0.0};
    CHECK(p.value(0.01) == 1.0);   // period 0, duty 0.2
    CHECK(p.value(0.03) == 0.0);
    CHECK(p.value(0.15) == 1.0);   // period 1, duty 0.6
    CHECK(p.value(0.17) == 0.0);
    CHECK(p.value(0.29) == 1.0);   // period 2, duty 1: high throughout
    CHECK(p.value(0.31) == 0.0);   // period 3, duty 0: low throughout
    CHECK(p.value(0.41) == 1.0);   // period 4 = period 0 again
    // edges: 0.02 fall, 0.1 rise, 0.16 fall, 0.2 rise, (0.3 fall as duty 1 ends into duty 0), 0.4 rise
    CHECK(p.next_change(0.0) == Approx(0.02));
    CHECK(p.next_change(0.02) == Approx(0.1));
    CHECK(p.next_change(0.17) == Approx(0.2));
    CHECK(p.next_change(0.2) == Approx(0.3));
    CHECK(p.next_change(0.3) == Approx(0.4));
    p.duty_sequence = {0.5, 1.5};
    CHECK_THROWS_WITH(p.validate(), Catch::Contains("duty_sequence"));
    CHECK_THROWS_AS((pwm<double>{.frequency = 0.0}.validate()), std::invalid_argument);
}

TEST_CASE("triangle rises from offset to the peak at half a period", "[reference]") {
    const triangle<double> tr{.amplitude = 90.0, .frequency = 100.0};
    CHECK(tr.value(0.0) == 0.0);
    CHECK(tr.value(0.0025) == Approx(45.0));
    CHECK(tr.value(0.005) == Approx(90.0));
    CHECK(tr.value(0.0075) == Approx(45.0));
    CHECK(tr.value(0.0125) == Approx(45.0));
    CHECK(tr.value(-0.001) == 0.0);
}

TEST_CASE("sine with phase and offset", "[reference]") {
    const sine<double> s{.amplitude = 2.0, .frequency = 5.0, .phase = std::numbers::pi / 2, .offset = 1.0};
    CHECK(s.value(0.0) == Approx(3.0));
    CHECK(s.value(0.1) == Approx(1.0 + 2.0 * std::cos(std::numbers::pi)));
    CHECK(s.value(-0.1) == 0.0);
}
