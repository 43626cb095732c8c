// Positive and negative checks of every core concept, one block at a time.
#include <sloop/sloop.hpp>

namespace static_core_concepts_test {  // the names of this file stay its own in a unity build

namespace {
using namespace sloop;

using piezo_t = state_space<double, 2, 1, 1>;
using mimo_t = state_space<float, 4, 2, 3>;

// ---- Plant ----
static_assert(Plant<piezo_t>);
static_assert(LinearPlant<piezo_t>);
static_assert(LinearPlant<mimo_t>);
static_assert(!Plant<pid<double>>);
static_assert(!Plant<gain<double>>);
static_assert(!Plant<int>);

// a nonlinear plant: dynamics but no matrices
struct cubic_spring {
    using scalar_type = double;
    using state_type = vector<double, 2>;
    static constexpr int states = 2, inputs = 1, outputs = 1;
    state_type initial_state() const { return state_type::Zero(); }
    state_type derivative(const state_type& x, const vector<double, 1>& u) const {
        return {x(1), -x(0) * x(0) * x(0) + u(0)};
    }
    vector<double, 1> output(const state_type& x, const vector<double, 1>&) const { return x.head<1>(); }
};
static_assert(Plant<cubic_spring>);
static_assert(!LinearPlant<cubic_spring>);

// each missing part is named by its own concept
struct no_output : cubic_spring {
    void output() const = delete;
};
static_assert(HasDynamics<no_output> && !HasOutputMap<no_output> && !Plant<no_output>);
struct no_state {
    using scalar_type = double;
    static constexpr int states = 0, inputs = 1, outputs = 1;
};
static_assert(HasScalar<no_state> && HasSignalSizes<no_state> && !HasState<no_state> && !Plant<no_state>);
struct zero_inputs : cubic_spring {
    static constexpr int inputs = 0;
};
static_assert(!HasSignalSizes<zero_inputs>);

// ---- Controller ----
static_assert(Controller<pid<double>>);
static_assert(Controller<pid<float>>);
static_assert(!Controller<piezo_t>);
struct no_step {
    using scalar_type = double;
    static constexpr int inputs = 1, outputs = 1;
    struct state_type {};
    state_type initial_state() const { return {}; }
};
static_assert(HasState<no_step> && !HasControlStep<no_step> && !Controller<no_step>);

// ---- Reference ----
static_assert(Reference<step<double>> && Reference<pwm<double>>);
static_assert(Reference<triangle<double>> && Reference<sine<float>>);
static_assert(PiecewiseConstantReference<step<double>> && PiecewiseConstantReference<pwm<double>>);
static_assert(!PiecewiseConstantReference<sine<double>>);
static_assert(!Reference<gain<double>>);
struct no_scalar_ref {
    double value(double t) const { return t; }
};
static_assert(HasValueAt<no_scalar_ref> == false && !Reference<no_scalar_ref>);

// ---- StaticBlock ----
static_assert(StaticBlock<gain<double>> && LinearStaticBlock<gain<double>>);
static_assert(StaticBlock<saturation<double>> && !LinearStaticBlock<saturation<double>>);
using drive_t = decltype(series(gain<double>{1.0}, saturation<double>{0.0, 1.0}));
static_assert(StaticBlock<drive_t> && !LinearStaticBlock<drive_t>);
using gains_t = decltype(series(gain<double>{1.0}, gain<double>{2.0}));
static_assert(LinearStaticBlock<gains_t>);
static_assert(!StaticBlock<pid<double>> && !StaticBlock<piezo_t>);

// ---- loops ----
using loop_t = decltype(closed_loop(pwm<double>{}, pid<double>{}, drive_t{}, piezo_t{}));
static_assert(ClosedLoop<loop_t>);
static_assert(std::is_same_v<loop_t::scalar_type, double>);
static_assert(loop_t::measured == 1 && loop_t::commands == 1 && loop_t::actuated == 1);
static_assert(!ClosedLoop<piezo_t>);
static_assert(ClosedLoop<const loop_t&> && ClosedLoop<loop_t&&>);  // as a forwarding reference deduces it

// ---- discrete plants (identified models) ----
using model_t = discrete_state_space<double, 4, 2, 1>;
static_assert(DiscretePlant<model_t> && LinearDiscretePlant<model_t> && !Plant<model_t> && LoopPlant<model_t>);
static_assert(!DiscretePlant<piezo_t> && LoopPlant<piezo_t>);
using model_loop_t = decltype(closed_loop(step<double>{}, pid<double>{}, gain<double>{1.0},
                                          discrete_state_space<double, 2, 1, 1>{}));
static_assert(ClosedLoop<model_loop_t>);

// ---- the matrices of a linear plant are checked for their sizes ----
struct wrong_b {
    using scalar_type = double;
    static constexpr int states = 2, inputs = 1, outputs = 1;
    matrix<double, 2, 2> A;
    matrix<double, 3, 1> B;  // three rows for two states
    matrix<double, 1, 2> C;
    matrix<double, 1, 1> D;
};
static_assert(HasStateMatrix<wrong_b> && !HasInputMatrix<wrong_b> && HasOutputMatrix<wrong_b> &&
              HasFeedthroughMatrix<wrong_b> && !HasStateSpaceMatrices<wrong_b>);
static_assert(HasStateSpaceMatrices<state_space<double, 3, 2, 1>>);

// ---- the arithmetic type under a scalar ----
static_assert(std::is_same_v<real_scalar_t<float>, float> && std::is_same_v<real_scalar_t<dual<double, 3>>, double>);
}  // namespace
}  // namespace static_core_concepts_test
