#pragma once
// Grey-box fitting: the P physical parameters of a model that minimise the
// squared simulation error, with exact Jacobians from dual numbers run
// through the simulation. Levenberg-Marquardt (optim/levenberg_marquardt.hpp)
// is the default policy (it uses the residual structure); any Optimizer
// policy (bfgs, nelder_mead) is accepted too and then minimises the sum of
// squares.

#include <sloop/core/dual.hpp>
#include <sloop/optim/concepts.hpp>
#include <sloop/optim/levenberg_marquardt.hpp>
#include <sloop/optim/result.hpp>

#include <Eigen/Core>

#include <limits>

namespace sloop {

// The residuals fit_grey_box takes: r(theta) on double and on dual numbers
// (optim/levenberg_marquardt.hpp).
template <class R, int P>
concept GreyBoxResiduals = ResidualFunction<R, P>;

// The sum of squares of the residuals as an objective on any scalar, for the
// general-purpose optimizer policies.
template <int P, class R>
struct sum_of_squares {
    const R* residuals;
    template <class T>
    T operator()(const vector<T, P>& x) const {
        const Eigen::Matrix<T, Eigen::Dynamic, 1> r = (*residuals)(x);
        T s = T(0);
        for (Eigen::Index k = 0; k < r.size(); ++k) s += r(k) * r(k);
        return is_finite(s) ? s : T(std::numeric_limits<double>::infinity());
    }
};

template <int P, class R>
    requires GreyBoxResiduals<R, P>
[[nodiscard]] optimization_result<P> fit_grey_box(const R& residuals, const vector<double, P>& x0,
                                                  const levenberg_marquardt& policy = {}) {
    return policy.minimize_residuals(residuals, x0);
}

template <int P, class R, class Policy>
    requires GreyBoxResiduals<R, P> && UnboundedOptimizerFor<Policy, sum_of_squares<P, R>, P>
[[nodiscard]] optimization_result<P> fit_grey_box(const R& residuals, const vector<double, P>& x0, const Policy& policy) {
    const sum_of_squares<P, R> f{&residuals};
    return policy.minimize(f, x0);
}

}  // namespace sloop
