// Positive and negative checks of the optimizer concepts and of the dual
// scalar's place in Eigen and in the loop.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/dual.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/optim/test_problems.hpp>
#include <sloop/reference/references.hpp>

namespace static_optim_concepts_test {  // the names of this file stay its own in a unity build

namespace {
using namespace sloop;

// ---- objectives ----
constexpr auto generic = [](const auto& x) { return x.squaredNorm(); };
constexpr auto plain = [](const Eigen::Vector2d& x) { return x.squaredNorm(); };
struct with_gradient {
    double operator()(const Eigen::Vector2d& x) const { return x.squaredNorm(); }
    Eigen::Vector2d gradient(const Eigen::Vector2d& x) const { return 2.0 * x; }
};
struct returns_string {
    const char* operator()(const Eigen::Vector2d&) const { return "no"; }
};
static_assert(Objective<decltype(generic), 2>);
static_assert(Objective<decltype(plain), 2>);
static_assert(!Objective<returns_string, 2>);
static_assert(!Objective<int, 2>);
static_assert(AutoDifferentiableObjective<decltype(generic), 2>);
static_assert(!AutoDifferentiableObjective<decltype(plain), 2>,
              "a function of a double vector is not differentiable by dual numbers");
static_assert(DifferentiableObjective<with_gradient, 2>);
static_assert(ExplicitGradientObjective<with_gradient, 2>);
static_assert(!DifferentiableObjective<decltype(plain), 2>);
static_assert(AutoDifferentiableObjective<test_problems::rosenbrock<5>, 5>);
static_assert(AutoDifferentiableObjective<test_problems::beale, 2>);

// ---- policies ----
static_assert(Optimizer<nelder_mead>);
static_assert(Optimizer<bfgs>);
static_assert(Optimizer<nelder_mead, test_problems::rosenbrock<5>, 5>);
static_assert(!Optimizer<int>);
struct no_bounds {  // minimize(f, x0) only: not a full Optimizer
    template <class F, int N>
    optimization_result<N> minimize(const F&, const vector<double, N>& x0) const {
        return {x0};
    }
};
static_assert(UnboundedOptimizerFor<no_bounds, detail::probe_objective, 2>);
static_assert(!Optimizer<no_bounds>);
struct bad_result {
    struct r {
        double x;
    };
    template <class F, class V, class... B>
    r minimize(const F&, const V&, const B&...) const {
        return {};
    }
};
static_assert(!Optimizer<bad_result>, "a result without value, evaluations, converged and reason is refused");

// ---- dual in Eigen and in the loop ----
using d3 = dual<double, 3>;
static_assert(std::is_same_v<Eigen::NumTraits<d3>::Real, d3>);
static_assert(!Eigen::NumTraits<d3>::IsComplex);
static_assert(std::is_same_v<std::common_type_t<d3, double>, d3>);
static_assert(std::is_trivially_copyable_v<d3>, "dual must stay a plain value: no heap, no indirection");
static_assert(sizeof(d3) == 4 * sizeof(double));
using loop_d = closed_loop_t<pwm<double>, pid<d3>, series_block<gain<double>, saturation<double>>,
                             state_space<double, 2, 1, 1>>;
static_assert(std::is_same_v<loop_d::scalar_type, d3>);
static_assert(Controller<pid<d3>>);
constexpr d3 c = d3::variable(2.0, 1) * 3.0 + 1.0;
static_assert(c.value() == 7.0 && c.derivative(1) == 3.0 && c.derivative(0) == 0.0, "dual arithmetic is constexpr");
}  // namespace
}  // namespace static_optim_concepts_test
