#pragma once
// bfgs: quasi-Newton minimization with the inverse-Hessian BFGS update and a
// strong-Wolfe line search. Gradients are exact: the objective is run on
// dual numbers (finite differences only when asked). Box bounds by the
// smooth MINUIT transform of box<N>, so the inner problem is unconstrained.
//
// bfgs needs a differentiable objective, and says so at compile time: one
// that cannot run on dual numbers and has no gradient() is refused by a
// static_assert at the call. finite_difference_bfgs accepts any objective
// and takes its gradients by central differences.

#include <sloop/optim/concepts.hpp>
#include <sloop/optim/gradient.hpp>
#include <sloop/optim/line_search.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloop {

template <gradient_source Default>
struct basic_bfgs {
    // automatic: exact gradients. finite_differences: central differences,
    // also on a differentiable objective (to compare, or when its dual
    // evaluation is slow).
    gradient_source gradient = Default;
    double tol_g = 1e-8;   // infinity norm of the (inner) gradient
    double tol_f = 1e-14;  // relative change of the value over an iteration ...
    double tol_x = 1e-12;  // ... together with the infinity norm of the step
    long max_iterations = 2000;
    long max_evaluations = 20000;
    wolfe_line_search_options line_search{};

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        return minimize(f, x0, box<N>::unbounded());
    }

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& bounds) const {
        static_assert(Default == gradient_source::finite_differences || DifferentiableObjective<F, N>,
                      "bfgs: the objective cannot be run on dual numbers and has no gradient(). Write it "
                      "generically over its scalar (template <class V> auto operator()(const V& x) const), "
                      "give it a gradient(x) member, or use finite_difference_bfgs{} (central differences)");
        bounds.validate();
        if (!all_finite(x0)) throw std::invalid_argument("bfgs: the start point has a non-finite coordinate");
        if (!(tol_g >= 0.0) || !(tol_f >= 0.0) || !(tol_x >= 0.0))
            throw std::invalid_argument("bfgs: tolerances must be non-negative");
        if (bounds.is_unbounded()) {
            const inner_objective<F, N, false> g{f, bounds};
            return run<N>(g, x0, bounds, false);
        }
        const inner_objective<F, N, true> g{f, bounds};
        return run<N>(g, bounds.to_internal(x0), bounds, true);
    }

private:
    // f composed with the bound transform, still generic over the scalar.
    template <class F, int N, bool Transformed>
    struct inner_objective {
        const F& f;
        const box<N>& b;
        // Offered on dual numbers only when f itself is: otherwise the
        // wrapper would claim a differentiability that f lacks.
        template <class S>
            requires(std::same_as<S, double> || AutoDifferentiableObjective<F, N>)
        auto operator()(const vector<S, N>& u) const {
            if constexpr (Transformed)
                return f(b.template to_external<S>(u));
            else
                return f(u);
        }
        vector<double, N> gradient(const vector<double, N>& u) const
            requires(!AutoDifferentiableObjective<F, N> && ExplicitGradientObjective<F, N>)
        {
            if constexpr (!Transformed) {
                return f.gradient(u);
            } else {
                // Chain rule through the transform, coordinate by coordinate.
                const vector<dual<double, N>, N> x = b.template to_external<dual<double, N>>(seed(u));
                vector<double, N> xv, jac;
                for (int i = 0; i < N; ++i) {
                    xv(i) = x(i).value();
                    jac(i) = x(i).derivative(i);
                }
                return f.gradient(xv).cwiseProduct(jac);
            }
        }
    };

    template <int N, class G>
    [[nodiscard]] double evaluate(const G& g, const vector<double, N>& u, vector<double, N>& grad,
                                  optimization_result<N>& res) const {
        double v = 0.0;
        bool exact = false;
        if constexpr (DifferentiableObjective<G, N>) {
            exact = gradient == gradient_source::automatic;
            if (exact) v = value_and_gradient<N>(g, u, grad);
        }
        if (exact) {
            ++res.evaluations;
        } else {
            // Central differences: asked for, or the only way (finite_difference_bfgs
            // on an objective that is not differentiable; bfgs refuses those above).
            v = static_cast<double>(g(u));
            grad = central_difference_gradient<N>(g, u);
            res.evaluations += 1 + 2 * N;
        }
        ++res.gradient_evaluations;
        if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
        return v;
    }

    template <int N, class G>
    [[nodiscard]] optimization_result<N> run(const G& g, const vector<double, N>& u0, const box<N>& b,
                                             bool transformed) const {
        using vec = vector<double, N>;
        using mat = matrix<double, N, N>;
        optimization_result<N> res;
        vec u = u0, grad;
        double fu = evaluate<N>(g, u, grad, res);
        const auto finish = [&](bool converged, stop_reason why) {
            res.x = transformed ? b.template to_external<double>(u) : u;
            res.value = fu;
            res.converged = converged;
            res.reason = why;
            return res;
        };
        if (!std::isfinite(fu) || !all_finite(grad)) return finish(false, stop_reason::non_finite_start);

        mat H = mat::Identity();
        bool scaled = false;  // H becomes (s'y / y'y) I after the first step (Nocedal & Wright 6.20)
        while (true) {
            if (grad.cwiseAbs().maxCoeff() <= tol_g) return finish(true, stop_reason::gradient);
            if (res.iterations >= max_iterations) return finish(false, stop_reason::max_iterations);
            if (res.evaluations >= max_evaluations) return finish(false, stop_reason::max_evaluations);
            ++res.iterations;

            vec d = -H * grad;
            double slope = grad.dot(d);
            if (!(slope < 0.0)) {  // H lost positive definiteness to rounding: steepest descent
                H.setIdentity();
                scaled = false;
                d = -grad;
                slope = grad.dot(d);
            }
            const double first = scaled ? 1.0 : std::min(1.0, 1.0 / grad.norm());
            vec trial_grad;
            const auto phi = [&](double t) {
                const vec ut = u + t * d;
                const double v = evaluate<N>(g, ut, trial_grad, res);
                return line_point{t, v, std::isfinite(v) ? trial_grad.dot(d) : std::numeric_limits<double>::quiet_NaN()};
            };
            const line_search_result ls = wolfe_line_search(phi, line_point{0.0, fu, slope}, first, line_search);
            if (!(ls.best.step > 0.0) || !(ls.best.value < fu)) return finish(false, stop_reason::line_search_failed);

            const vec s = ls.best.step * d;
            const vec u_new = u + s;
            vec g_new;
            if (ls.satisfied)
                g_new = trial_grad;  // a satisfied search ends on the point it evaluated last
            else
                (void)evaluate<N>(g, u_new, g_new, res);
            const vec y = g_new - grad;
            const double f_old = fu;
            u = u_new;
            fu = ls.best.value;
            grad = g_new;

            const double sy = s.dot(y);
            if (sy > 1e-12 * s.norm() * y.norm()) {
                if (!scaled) {
                    H = mat::Identity() * (sy / y.squaredNorm());
                    scaled = true;
                }
                const double rho = 1.0 / sy;
                const vec Hy = H * y;
                // H+ = (I - rho s y') H (I - rho y s') + rho s s', expanded.
                H += (rho * rho * y.dot(Hy) + rho) * (s * s.transpose()) - rho * (Hy * s.transpose() + s * Hy.transpose());
            }
            const bool small_change = std::abs(f_old - fu) <= tol_f * std::max(1.0, std::abs(fu));
            if (small_change && s.cwiseAbs().maxCoeff() <= tol_x) return finish(true, stop_reason::tolerance);
            if (!ls.satisfied && small_change) return finish(true, stop_reason::tolerance);
        }
    }
};

// Exact gradients; a non-differentiable objective is a compile-time error.
using bfgs = basic_bfgs<gradient_source::automatic>;
// Central differences by default; any objective.
using finite_difference_bfgs = basic_bfgs<gradient_source::finite_differences>;

}  // namespace sloop
