// Which loops the linear analysis accepts: static_asserts only.
#include <sloop/analysis/polynomial.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/linear_loop.hpp>
#include <sloop/loop/sampled_closed_loop.hpp>
#include <sloop/reference/references.hpp>

namespace static_analysis_concepts_test {  // the names of this file stay its own in a unity build

namespace {
using namespace sloop;
using plant = state_space<double, 2, 1, 1>;
using lin = closed_loop_t<step<double>, pid<double>, gain<double>, plant>;
using sat = closed_loop_t<step<double>, pid<double>, series_block<gain<double>, saturation<double>>, plant>;
using tri = closed_loop_t<triangle<double>, pid<double>, gain<double>, plant>;

static_assert(LinearPidLoop<lin>, "a state_space plant, a gain and a pid form a linear loop");
static_assert(PidLoopAroundLinearPlant<sat>, "the loop structure is a PID around a linear plant with a saturating drive ...");
static_assert(!LinearPidLoop<sat>, "... but it is not a linear loop ...");
static_assert(!LinearStaticBlock<series_block<gain<double>, saturation<double>>>,
              "... because the saturating drive is not a linear block, so linear_closed_loop rejects it");

static_assert(LinearStaticBlock<gain<double>>, "a gain is a linear drive");
static_assert(PiecewiseConstantReference<step<double>> && PiecewiseConstantReference<pwm<double>>,
              "exact_ise accepts steps and pwm");
static_assert(!PiecewiseConstantReference<triangle<double>>, "a triangle is not piecewise constant");
static_assert(LinearPidLoop<tri>, "a triangle reference still allows pole and Routh analysis");
static_assert(linear_loop_size<lin> == 4, "plant states + integrator + derivative filter");
static_assert(sampled_loop_model<2, 1>::size == 6, "plant, integral, filter, previous input, held drive output");
static_assert(polynomial<4>::capacity == 4, "capacity is the maximum degree");
}  // namespace
}  // namespace static_analysis_concepts_test
