// Positive and negative checks of the hysteresis layer's concepts.
#include <sloop/core/dual.hpp>
#include <sloop/hysteresis/bouc_wen.hpp>
#include <sloop/hysteresis/fit_operators.hpp>
#include <sloop/hysteresis/grey_box_fit.hpp>
#include <sloop/hysteresis/hammerstein_plant.hpp>
#include <sloop/sim/stepper.hpp>

namespace static_hysteresis_concepts_test {  // the names of this file stay its own in a unity build

namespace {
using namespace sloop;

using pi_t = prandtl_ishlinskii<double, 10>;
using ms_t = maxwell_slip<double, 4>;
using bwh_t = bouc_wen_hysteresis<double>;
using cascade_t = hysteresis_cascade<pi_t, bwh_t>;

// ---- HysteresisOperator ----
static_assert(HysteresisOperator<pi_t>);
static_assert(HysteresisOperator<prandtl_ishlinskii<float, 1>>);
static_assert(HysteresisOperator<ms_t>);
static_assert(HysteresisOperator<bwh_t>);
static_assert(HysteresisOperator<bouc_wen_hysteresis<dual<double, 3>>>);
static_assert(HysteresisOperator<cascade_t>);
static_assert(cascade_t::states == 10 + 2);
static_assert(!HysteresisOperator<state_space<double, 2, 1, 1>>);
static_assert(!HysteresisOperator<bouc_wen_oscillator<double>>);
static_assert(!HysteresisOperator<double>);

// The inverse of a PI operator is a PI operator of the same size.
static_assert(std::is_same_v<decltype(pi_t{}.inverse()), pi_t>);
static_assert(std::is_same_v<decltype(ms_t{}.to_prandtl_ishlinskii()), prandtl_ishlinskii<double, 5>>);

// ---- plants ----
using hp_t = hammerstein_plant<pi_t, 2>;
static_assert(Plant<hp_t>);
static_assert(!LinearPlant<hp_t>);
static_assert(SelfSampling<hp_t, double>);
static_assert(hp_t::states == 12);
static_assert(Plant<hammerstein_plant<cascade_t, 2>>);
static_assert(Plant<bouc_wen_oscillator<double>>);
static_assert(Plant<bouc_wen_oscillator<dual<double, 7>>>);
static_assert(!LinearPlant<bouc_wen_oscillator<double>>);
static_assert(!SelfSampling<bouc_wen_oscillator<double>, double>);
// A hysteresis operator alone is not a plant (it has no inputs/outputs or dynamics).
static_assert(!Plant<pi_t>);

// ---- grey-box residuals ----
struct good_residuals {
    template <class T>
    Eigen::Matrix<T, Eigen::Dynamic, 1> operator()(const vector<T, 2>& x) const {
        return Eigen::Matrix<T, Eigen::Dynamic, 1>::Constant(3, x(0) * x(1));
    }
};
struct scalar_residuals {  // one number, not one residual per sample
    template <class T>
    T operator()(const vector<T, 2>& x) const { return x(0); }
};
struct double_only_residuals {  // "accepts" a dual vector by conversion, returns doubles
    Eigen::VectorXd operator()(const vector<double, 2>& x) const { return Eigen::VectorXd::Constant(3, x(0)); }
};
static_assert(GreyBoxResiduals<good_residuals, 2>);
static_assert(!GreyBoxResiduals<scalar_residuals, 2>);
static_assert(!GreyBoxResiduals<double_only_residuals, 2>);
}  // namespace
}  // namespace static_hysteresis_concepts_test
