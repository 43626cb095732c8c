#pragma once
// Grey-box fitting: the P physical parameters of a model that minimise the
// squared simulation error, with exact Jacobians from dual numbers run
// through the simulation. Levenberg-Marquardt is the default policy (it uses
// the residual structure); any Optimizer policy (bfgs, nelder_mead) is
// accepted too and then minimises the sum of squares.

#include <sloop/core/dual.hpp>
#include <sloop/optim/result.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloop {

// A residual function r(theta) written generically over its scalar: theta
// is vector<T, P>, the result an Eigen column of T (one entry per sample).
template <class R, int P>
concept GreyBoxResiduals = requires(const R& r, const vector<double, P>& x, const vector<dual<double, P>, P>& xd) {
    { r(x) } -> std::convertible_to<Eigen::Matrix<double, Eigen::Dynamic, 1>>;
    { r(xd) } -> std::convertible_to<Eigen::Matrix<dual<double, P>, Eigen::Dynamic, 1>>;
};

// Marquardt's scaled damping with Nielsen's update of the damping factor
// (Madsen, Nielsen & Tingleff, "Methods for non-linear least squares
// problems", DTU 2004, alg. 3.16).
struct levenberg_marquardt {
    double tol_step = 1e-10;      // relative step size
    double tol_cost = 1e-14;      // relative decrease of the cost
    long max_iterations = 100;
    double initial_damping = 1e-3;

    template <int P, class R>
        requires GreyBoxResiduals<R, P>
    [[nodiscard]] optimization_result<P> minimize_residuals(const R& residuals, const vector<double, P>& x0) const {
        if (!all_finite(x0)) throw std::invalid_argument("levenberg_marquardt: the start point is not finite");
        optimization_result<P> res;
        vector<double, P> x = x0;
        matrix<double, P, P> a;
        vector<double, P> g;
        double cost = linearise(residuals, x, a, g);
        ++res.evaluations;
        ++res.gradient_evaluations;
        if (!std::isfinite(cost)) {
            res.x = x0;
            res.value = std::numeric_limits<double>::infinity();
            res.reason = stop_reason::non_finite_start;
            return res;
        }
        double mu = initial_damping * a.diagonal().maxCoeff();
        double nu = 2.0;
        res.reason = stop_reason::max_iterations;
        for (long it = 0; it < max_iterations; ++it) {
            res.iterations = it + 1;
            // Damping scaled by diag(J'J): steps are invariant to parameter units.
            const vector<double, P> scale = a.diagonal().cwiseMax(1e-12 * a.diagonal().maxCoeff());
            matrix<double, P, P> damped = a;
            damped.diagonal() += mu * scale;
            const vector<double, P> step = damped.ldlt().solve(-g);
            if (step.norm() <= tol_step * (x.norm() + tol_step)) {
                res.reason = stop_reason::tolerance;
                res.converged = true;
                break;
            }
            const vector<double, P> trial = x + step;
            const Eigen::VectorXd rt = residuals(trial);
            ++res.evaluations;
            const double cost_trial = std::isfinite(rt.squaredNorm()) ? 0.5 * rt.squaredNorm()
                                                                     : std::numeric_limits<double>::infinity();
            const double predicted = 0.5 * step.dot(mu * scale.cwiseProduct(step) - g);
            const double rho = (cost - cost_trial) / predicted;
            if (std::isfinite(cost_trial) && rho > 0.0) {
                const double decrease = cost - cost_trial;
                x = trial;
                cost = linearise(residuals, x, a, g);
                ++res.evaluations;
                ++res.gradient_evaluations;
                mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
                nu = 2.0;
                if (decrease <= tol_cost * cost) {
                    res.reason = stop_reason::tolerance;
                    res.converged = true;
                    break;
                }
            } else {
                mu *= nu;
                nu *= 2.0;
            }
        }
        res.x = x;
        res.value = 2.0 * cost;  // the sum of squares
        return res;
    }

private:
    // Returns 0.5 ||r||^2 and fills J'J and J'r from one dual-number run.
    template <int P, class R>
    static double linearise(const R& residuals, const vector<double, P>& x, matrix<double, P, P>& a,
                            vector<double, P>& g) {
        using D = dual<double, P>;
        vector<D, P> xd;
        for (int i = 0; i < P; ++i) xd(i) = D::variable(x(i), i);
        const Eigen::Matrix<D, Eigen::Dynamic, 1> r = residuals(xd);
        a.setZero();
        g.setZero();
        double cost = 0.0;
        vector<double, P> row;
        for (Eigen::Index k = 0; k < r.size(); ++k) {
            for (int i = 0; i < P; ++i) row(i) = r(k).derivative(i);
            a.template selfadjointView<Eigen::Lower>().rankUpdate(row);
            g += r(k).value() * row;
            cost += 0.5 * r(k).value() * r(k).value();
        }
        a = a.template selfadjointView<Eigen::Lower>();
        if (!std::isfinite(cost) || !all_finite(a)) return std::numeric_limits<double>::infinity();
        return cost;
    }
};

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
    requires GreyBoxResiduals<R, P> && requires(const Policy& p, const sum_of_squares<P, R>& f,
                                                 const vector<double, P>& x) { p.minimize(f, x); }
[[nodiscard]] optimization_result<P> fit_grey_box(const R& residuals, const vector<double, P>& x0, const Policy& policy) {
    const sum_of_squares<P, R> f{&residuals};
    return policy.minimize(f, x0);
}

}  // namespace sloop
