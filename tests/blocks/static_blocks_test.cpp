// Gain, saturation and their series: values and the limits they report.
#include <sloop/blocks/static_blocks.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace sloop;
using v1 = vector<double, 1>;

TEST_CASE("series of the paper's converter and amplifier limit", "[blocks]") {
    const auto drive = series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0});
    CHECK(drive(v1::Constant(1e-6))(0) == Approx(6.173));
    CHECK(drive(v1::Constant(1e-3))(0) == 180.0);
    CHECK(drive(v1::Constant(-1e-6))(0) == 0.0);
    const auto lim = drive.input_limits();
    // the command range that reaches the plant unclipped, in metres
    CHECK(lim.lower(0) == 0.0);
    CHECK(lim.upper(0) == Approx(180.0 / 6.173e6));
}

TEST_CASE("a negative gain swaps the pulled-back limits", "[blocks]") {
    const auto drive = series(gain<double>{-2.0}, saturation<double>{-1.0, 4.0});
    const auto lim = drive.input_limits();
    CHECK(lim.lower(0) == -2.0);
    CHECK(lim.upper(0) == 0.5);
    CHECK(drive(v1::Constant(-3.0))(0) == 4.0);
}

TEST_CASE("series of gains is linear and multiplies", "[blocks]") {
    const auto g = series(gain<double>{2.0}, gain<double>{3.0}, gain<double>{0.5});
    CHECK(g.linear_map()(0, 0) == 3.0);
    CHECK(g(v1::Constant(1.0))(0) == 3.0);
    CHECK(std::isinf(g.input_limits().upper(0)));
    const auto f = g.cast<float>();
    CHECK(f(vector<float, 1>::Constant(2.0f))(0) == 6.0f);
}

TEST_CASE("saturation with crossed limits is an error", "[blocks][errors]") {
    const saturation<double> s{1.0, -1.0};
    CHECK_THROWS_WITH(s.input_limits(), Catch::Contains("lower limit"));
}
