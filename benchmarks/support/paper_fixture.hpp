#pragma once
// The paper's plant, converter, rails, gains and scenario B for the
// benchmarks: the tests' own header, so that a benchmark (and the peers that
// copy its numbers) and the tests run one loop. Relative include: the
// benchmarks' CMake adds no include path, and tests/support holds no Catch2.

#include "../../tests/support/paper_fixture.hpp"  // IWYU pragma: export

namespace sloop_bench {

using sloop_test::converter;
using sloop_test::drive_lower;
using sloop_test::drive_upper;
using sloop_test::make_pid;
using sloop_test::paper_drive;
using sloop_test::paper_plant;
using sloop_test::paper_pwm;
using sloop_test::scenario_b_horizon;
using sloop_test::scenario_b_loop;
using sloop_test::scenario_b_lower;
using sloop_test::scenario_b_pid;
using sloop_test::scenario_b_tuned_ki;
using sloop_test::scenario_b_tuned_kp;
using sloop_test::scenario_b_tuned_pid;
using sloop_test::scenario_b_upper;
using sloop_test::table2_ki;
using sloop_test::table2_kp;

}  // namespace sloop_bench
