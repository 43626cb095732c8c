// stability_map over (kp, ki) for the plant 1/(s+1)^3 under PI control,
// against the closed form of its Routh table: the characteristic polynomial
// s^4 + 3 s^3 + 3 s^2 + (1 + kp) s + ki is stable exactly when
// -1 < kp < 8 and 0 < ki < (8 - kp)(1 + kp) / 9. Sampled at a short dt the
// map must agree with it away from the boundary, and at a long dt it loses
// stable points (and gains none).

#include <sloop/analysis/stability_map.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

namespace analysis_stability_map_test {  // the names of this file stay its own in a unity build

using namespace sloop;

auto triple_lag_loop() {
    state_space<double, 3, 1, 1> p;  // 1/(s+1)^3, controllable form
    p.A << 0, 1, 0, 0, 0, 1, -1, -3, -3;
    p.B << 0, 0, 1;
    p.C << 1, 0, 0;
    return closed_loop(step<double>{}, pid<double>{.kp = 1.0, .ki = 0.1}, gain<double>{1.0}, p);
}

double ki_limit(double kp) { return (8.0 - kp) * (1.0 + kp) / 9.0; }

// distance of (kp, ki) to the boundary of the stable region, in units of the grid
double boundary_distance(double kp, double ki) {
    return std::min({std::abs(kp + 1.0), std::abs(kp - 8.0), std::abs(ki), std::abs(ki - ki_limit(kp))});
}

TEST_CASE("stability_map: continuous map is the Routh closed form", "[analysis][stability_map]") {
    std::vector<double> kps, kis;
    for (int i = 0; i <= 46; ++i) kps.push_back(-1.95 + 0.2137 * i);  // -1.95 .. 7.88, never on a bound
    for (int j = 0; j <= 30; ++j) kis.push_back(-0.31 + 0.1013 * j);
    const auto m = stability_map(triple_lag_loop(), &pid<double>::kp, kps, &pid<double>::ki, kis);
    REQUIRE(m.size() == kps.size() * kis.size());
    int stable = 0;
    for (std::size_t k = 0; k < m.size(); ++k) {
        const auto& pt = m[k];
        // g1 runs fastest: the point order is documented by the loops of stability_map
        CHECK(pt.g1 == kps[k % kps.size()]);
        CHECK(pt.g2 == kis[k / kps.size()]);
        const bool expect = pt.g1 > -1.0 && pt.g1 < 8.0 && pt.g2 > 0.0 && pt.g2 < ki_limit(pt.g1);
        INFO("kp = " << pt.g1 << ", ki = " << pt.g2);
        CHECK(pt.stable == expect);
        stable += pt.stable;
    }
    CHECK(stable > 100);                       // the region is covered, not a corner of it
    CHECK(stable < static_cast<int>(m.size()));  // and so is its outside
}

TEST_CASE("stability_map: sampled maps approach the continuous one as dt shrinks", "[analysis][stability_map]") {
    std::vector<double> kps, kis;
    for (int i = 0; i <= 20; ++i) kps.push_back(-0.9 + 0.43 * i);
    for (int j = 0; j <= 12; ++j) kis.push_back(0.013 + 0.137 * j);
    const auto loop = triple_lag_loop();
    const auto c = stability_map(loop, &pid<double>::kp, kps, &pid<double>::ki, kis);
    const auto fine = stability_map(loop, &pid<double>::kp, kps, &pid<double>::ki, kis, 1e-3);
    const auto coarse = stability_map(loop, &pid<double>::kp, kps, &pid<double>::ki, kis, 0.5);
    REQUIRE(fine.size() == c.size());
    int lost = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        // dt = 1 ms moves the boundary by about the loop's phase lag of dt/2 at
        // its crossover (~1 rad/s): far less than 0.05 in kp or ki
        if (boundary_distance(c[k].g1, c[k].g2) > 0.05) CHECK(fine[k].stable == c[k].stable);
        // holding the input for half a second only costs phase: no point
        // unstable in continuous time becomes stable
        if (!c[k].stable) CHECK(!coarse[k].stable);
        lost += c[k].stable && !coarse[k].stable;
    }
    CHECK(lost > 0);
}

TEST_CASE("stability_map: the gains and dt are checked", "[analysis][stability_map]") {
    const auto loop = triple_lag_loop();
    const std::vector<double> v{1.0};
    CHECK_THROWS_WITH(stability_map(loop, &pid<double>::kp, v, &pid<double>::kp, v),
                      "stability_map: two different gains among kp, ki, kd are needed");
    CHECK_THROWS_WITH(stability_map(loop, &pid<double>::kp, v, &pid<double>::ki, v, -1.0),
                      "stability_map: dt must be >= 0 (0 = continuous)");
    CHECK_THROWS_WITH(stability_map(loop, &pid<double>::kp, v, &pid<double>::ki, v, std::nan("")),
                      "stability_map: dt must be >= 0 (0 = continuous)");
}

}  // namespace analysis_stability_map_test
