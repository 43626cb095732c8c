#pragma once
// Levenberg-Marquardt: nonlinear least squares on a residual function
// written generically over its scalar, with the exact Jacobian from dual
// numbers. The default policy of fit_grey_box (hysteresis/grey_box_fit.hpp),
// and usable on any residuals.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/dual.hpp>
#include <sloop/optim/result.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <stdexcept>

namespace sloop {

// A residual function r(theta) written generically over its scalar: theta
// is vector<T, P>, the result an Eigen column of T (one entry per sample).
template <class R, int P>
concept ResidualFunction = requires(const R& r, const vector<double, P>& x, const vector<dual<double, P>, P>& xd) {
    { r(x) } -> std::convertible_to<Eigen::Matrix<double, Eigen::Dynamic, 1>>;
    { r(xd) } -> std::convertible_to<Eigen::Matrix<dual<double, P>, Eigen::Dynamic, 1>>;
    // On dual numbers the result must BE dual: a function of plain doubles
    // also "accepts" a dual vector through Eigen's converting constructor.
    requires std::same_as<typename std::remove_cvref_t<decltype(r(xd))>::Scalar, dual<double, P>>;
};

// Marquardt's scaled damping with Nielsen's update of the damping factor
// (Madsen, Nielsen & Tingleff, "Methods for non-linear least squares
// problems", DTU 2004, alg. 3.16).
struct levenberg_marquardt {
    // Named as in every policy (nelder_mead, bfgs): tol_x on the step, tol_f
    // on the value (here the cost, half the sum of squared residuals).
    double tol_x = 1e-10;         // relative step size
    double tol_f = 1e-14;         // relative decrease of the cost
    long max_iterations = 100;
    double initial_damping = 1e-3;

    // Finite tolerances >= 0, a finite damping > 0 (a NaN one made every
    // step NaN, which the step-size test then read as convergence).
    void validate() const {
        constexpr const char* who = "levenberg_marquardt";
        detail::require_finite_non_negative(who, "tol_x", tol_x, "a finite value >= 0");
        detail::require_finite_non_negative(who, "tol_f", tol_f, "a finite value >= 0");
        if (max_iterations < 0)
            throw detail::parameter_error(who, "max_iterations", static_cast<double>(max_iterations), "a count >= 0");
        if (!(initial_damping > 0.0) || !std::isfinite(initial_damping))
            throw detail::parameter_error(who, "initial_damping", initial_damping,
                                          "a finite value > 0 (the damping relative to max diag(J'J))");
    }

    // A trial point whose residuals or Jacobian are not finite is a rejected
    // step (the damping grows and the step shrinks), never a new iterate, so
    // the reported point and cost are always finite. A start whose residuals
    // are not finite stops at once with stop_reason::non_finite_start, as
    // every optimizer policy does. When the step shrinks to nothing against
    // such a wall of non-finite residuals the result is not converged
    // (stop_reason::line_search_failed: no acceptable step was found).
    template <int P, class R>
        requires ResidualFunction<R, P>
    [[nodiscard]] optimization_result<P> minimize_residuals(const R& residuals, const vector<double, P>& x0) const {
        validate();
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
        // A zero Jacobian (diag(J'J) = 0) would make the damping 0: fall back to the factor itself.
        const double dmax = a.diagonal().maxCoeff();
        double mu = initial_damping * (dmax > 0.0 ? dmax : 1.0);
        double nu = 2.0;
        bool last_trial_non_finite = false;
        res.reason = stop_reason::max_iterations;
        for (long it = 0; it < max_iterations; ++it) {
            res.iterations = it + 1;
            // Damping scaled by diag(J'J): steps are invariant to parameter units.
            const double amax = a.diagonal().maxCoeff();
            const vector<double, P> scale = a.diagonal().cwiseMax(amax > 0.0 ? 1e-12 * amax : 1.0);
            matrix<double, P, P> damped = a;
            damped.diagonal() += mu * scale;
            const vector<double, P> step = damped.ldlt().solve(-g);
            if (!std::isfinite(mu)) {
                // The damping grew past the range of a double: no acceptable step exists from x.
                res.reason = stop_reason::line_search_failed;
                break;
            }
            if (!all_finite(step)) {
                // A singular damped system (mu underflowed to 0): damp harder and retry.
                mu = mu > 0.0 ? mu * nu : initial_damping * (amax > 0.0 ? amax : 1.0);
                nu *= 2.0;
                continue;
            }
            if (step.norm() <= tol_x * (x.norm() + tol_x)) {
                if (last_trial_non_finite) {
                    res.reason = stop_reason::line_search_failed;
                } else {
                    res.reason = stop_reason::tolerance;
                    res.converged = true;
                }
                break;
            }
            const vector<double, P> trial = x + step;
            const Eigen::VectorXd rt = residuals(trial);
            ++res.evaluations;
            const double ss = rt.squaredNorm();
            const double cost_trial = std::isfinite(ss) ? 0.5 * ss : std::numeric_limits<double>::infinity();
            const double predicted = 0.5 * step.dot(mu * scale.cwiseProduct(step) - g);
            const double rho = (cost - cost_trial) / predicted;
            bool accepted = false;
            bool wall = !std::isfinite(cost_trial);
            if (!wall && predicted > 0.0 && rho > 0.0) {
                // The trial's linearisation must be finite too (residuals can be
                // finite where their derivatives are not); else it is rejected.
                matrix<double, P, P> a_trial;
                vector<double, P> g_trial;
                const double relinearised = linearise(residuals, trial, a_trial, g_trial);
                ++res.evaluations;
                ++res.gradient_evaluations;
                wall = !std::isfinite(relinearised);
                if (!wall) {
                    accepted = true;
                    const double decrease = cost - relinearised;
                    x = trial;
                    cost = relinearised;
                    a = a_trial;
                    g = g_trial;
                    mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
                    nu = 2.0;
                    if (decrease <= tol_f * cost) {
                        res.reason = stop_reason::tolerance;
                        res.converged = true;
                        break;
                    }
                }
            }
            last_trial_non_finite = wall;
            if (!accepted) {
                mu *= nu;
                nu *= 2.0;
            }
        }
        res.x = x;
        res.value = 2.0 * cost;  // the sum of squares, finite: only finite iterates are accepted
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

}  // namespace sloop
