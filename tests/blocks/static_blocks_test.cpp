// Gain, saturation and their series: values and the limits they report.
#include <sloop/blocks/static_blocks.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"

#include <cmath>
#include <limits>

namespace blocks_static_blocks_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using v1 = vector<double, 1>;

TEST_CASE("series of the paper's converter and amplifier limit", "[blocks]") {
    const auto drive = sloop_test::paper_drive();
    CHECK(drive(v1::Constant(1e-6))(0) == Approx(6.173));  // 1 um through the converter: 6.173 V
    CHECK(drive(v1::Constant(1e-3))(0) == 180.0);
    CHECK(drive(v1::Constant(-1e-6))(0) == 0.0);
    const auto lim = drive.input_limits();
    // the command range that reaches the plant unclipped, in metres
    CHECK(lim.lower(0) == 0.0);
    CHECK(lim.upper(0) == Approx(180.0 / sloop_test::converter));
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

TEST_CASE("gain and saturation validate their parameters", "[blocks][errors]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    CHECK_NOTHROW(gain<double>{-2.5}.validate());
    CHECK_THROWS_WITH(gain<double>{inf}.validate(), "gain: factor = inf, expected a finite value");
    CHECK_THROWS_WITH(gain<double>{nan}.validate(), Catch::StartsWith("gain: factor = nan"));
    CHECK_NOTHROW(saturation<double>{}.validate());  // (-inf, +inf): no limit
    CHECK_NOTHROW((saturation<double>{0.0, 0.0}.validate()));
    CHECK_THROWS_WITH((saturation<double>{1.0, -1.0}.validate()),
                      "saturation: lower = 1, expected a lower limit <= upper = -1");
    CHECK_THROWS_WITH((saturation<double>{nan, 1.0}.validate()), Catch::StartsWith("saturation: lower = nan"));
    CHECK_THROWS_WITH((saturation<double>{0.0, nan}.validate()), Catch::StartsWith("saturation: upper = nan"));
    // Limits that clamp every command to an infinity.
    CHECK_THROWS_AS((saturation<double>{inf, inf}.validate()), std::invalid_argument);
    CHECK_THROWS_AS((saturation<double>{-inf, -inf}.validate()), std::invalid_argument);
    // A series checks both of its blocks.
    CHECK_THROWS_WITH(series(gain<double>{inf}, saturation<double>{0.0, 180.0}).validate(),
                      Catch::StartsWith("gain: factor = inf"));
    CHECK_THROWS_WITH(series(gain<double>{2.0}, saturation<double>{180.0, 0.0}).validate(),
                      Catch::StartsWith("saturation: lower = 180"));
    CHECK_THROWS_AS(series(gain<double>{2.0}, saturation<double>{180.0, 0.0}).input_limits(), std::invalid_argument);
}
}  // namespace blocks_static_blocks_test
