#pragma once
// cma_es: the (mu/mu_w, lambda)-CMA-ES as Hansen's tutorial sets it out
// ("The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, 2016): lambda
// samples of N(m, sigma^2 C) a generation, the mu best recombined with log
// weights, cumulative step-size adaptation (path p_s) and a rank-one plus
// rank-mu update of C (path p_c), with the constants of the tutorial's
// Table 1. Each generation is evaluated in one evaluate_all call.
//
// Box bounds by repair: a sample is projected into the box, the projected
// point is evaluated, and the projected point is also what the update sees
// (y = (project(x) - m) / sigma). The mean, a convex combination of box
// points, then never leaves the box, and the spread along a coordinate held
// on a bound shrinks as the samples there coincide -- which is how the
// search converges onto an active bound. (Evaluating the projection but
// updating with the raw sample leaves the objective flat outside the box, so
// the mean can drift away from it unchecked; the tutorial's penalty method
// avoids that at the price of an adapted penalty weight.)
//
// The result is the best point evaluated (x0 included), not the final mean:
// its value is one the objective returned, and never worse than the start's.
// +inf and NaN rank below every finite value; a generation with no finite
// value halves sigma and changes nothing else.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/optim/concepts.hpp>
#include <sloop/optim/random.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

namespace sloop {

struct cma_es {
    // lambda and max_iterations are named and defaulted as ensmallen's CMAES
    // (lambda = 0 for the default size, maxIterations = 1000); the rest of
    // the defaults are the tutorial's (tol_f is its TolFun 1e-12).
    int lambda = 0;               // samples a generation; 0: 4 + floor(3 ln n), n the free coordinates
    long max_iterations = 1000;   // generations
    long max_evaluations = 20000; // as nelder_mead; a generation that would exceed it is not started
    double tol_x = 1e-10;         // sigma * sqrt(C_ii) and sigma * |p_c,i| below this on every coordinate
    double tol_f = 1e-12;         // range of the recent best values and of the last generation below this
    // sigma0 = initial_sigma, C0 = diag(s_i^2) with s_i the bound width where
    // both bounds are finite, max(|x0_i|, scale_floor) elsewhere: the first
    // samples spread 0.3 of the box, or 0.3 |x0_i|, around x0.
    double initial_sigma = 0.3;
    double scale_floor = 1.0;
    std::uint64_t seed = 5489;    // mt19937_64's default seed

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        return minimize(f, x0, box<N>::unbounded());
    }

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& bounds) const {
        validate();
        return run<F, N>(f, detail::checked_start("cma_es", x0, bounds), bounds);
    }

    void validate() const {
        constexpr const char* who = "cma_es";
        if (lambda != 0 && lambda < 2)
            throw detail::parameter_error(who, "lambda", lambda, "0 (the default 4 + floor(3 ln n)) or a count >= 2");
        if (max_iterations < 1)
            throw detail::parameter_error(who, "max_iterations", static_cast<double>(max_iterations), "a count >= 1");
        if (max_evaluations < 1)
            throw detail::parameter_error(who, "max_evaluations", static_cast<double>(max_evaluations), "a count >= 1");
        detail::require_finite_non_negative(who, "tol_x", tol_x, "a finite value >= 0");
        detail::require_finite_non_negative(who, "tol_f", tol_f, "a finite value >= 0");
        if (!(initial_sigma > 0.0) || !std::isfinite(initial_sigma))
            throw detail::parameter_error(who, "initial_sigma", initial_sigma, "a finite value > 0");
        if (!(scale_floor > 0.0) || !std::isfinite(scale_floor))
            throw detail::parameter_error(who, "scale_floor", scale_floor, "a finite value > 0");
    }

    // The default population for n free coordinates (tutorial, Table 1).
    [[nodiscard]] static int default_lambda(int n) {
        return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(std::max(n, 1)))));
    }

private:
    template <class F, int N>
    [[nodiscard]] optimization_result<N> run(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        using vec = vector<double, N>;
        using mat = matrix<double, N, N>;
        constexpr double inf = std::numeric_limits<double>::infinity();

        // Coordinates whose bounds coincide are held, and the constants are
        // those of the n free ones.
        std::array<bool, static_cast<std::size_t>(N)> fixed{};
        vec scale;
        int n_free = 0;
        for (int i = 0; i < N; ++i) {
            const double lo = b.lower(i), hi = b.upper(i);
            fixed[static_cast<std::size_t>(i)] = lo == hi;
            if (lo == hi) scale(i) = 1.0;
            else if (std::isfinite(lo) && std::isfinite(hi)) scale(i) = hi - lo;
            else scale(i) = std::max(std::abs(x0(i)), scale_floor);
            if (lo != hi) ++n_free;
        }

        // ---- Table 1 of the tutorial --------------------------------------
        const double n = static_cast<double>(std::max(n_free, 1));
        const int lam = lambda > 0 ? lambda : default_lambda(n_free);
        const int mu = std::max(lam / 2, 1);
        std::vector<double> w(static_cast<std::size_t>(mu));
        double wsum = 0.0;
        for (int i = 0; i < mu; ++i) {
            w[static_cast<std::size_t>(i)] = std::log((lam + 1) / 2.0) - std::log(i + 1.0);
            wsum += w[static_cast<std::size_t>(i)];
        }
        double w2 = 0.0;
        for (double& wi : w) {
            wi /= wsum;
            w2 += wi * wi;
        }
        const double mu_eff = 1.0 / w2;
        const double c_s = (mu_eff + 2.0) / (n + mu_eff + 5.0);
        const double d_s = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_eff - 1.0) / (n + 1.0)) - 1.0) + c_s;
        const double c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n);
        const double alpha_cov = 2.0;
        const double c_1 = alpha_cov / ((n + 1.3) * (n + 1.3) + mu_eff);
        const double c_mu = std::min(1.0 - c_1, alpha_cov * (mu_eff - 2.0 + 1.0 / mu_eff) /
                                                    ((n + 2.0) * (n + 2.0) + alpha_cov * mu_eff / 2.0));
        const double chi_n = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));  // E|N(0, I)|
        // B and D are refreshed every eigen_every generations, the tutorial's
        // lambda / ((c_1 + c_mu) n 10) evaluations: O(n^2) work per sample.
        const long eigen_every = std::max(1L, static_cast<long>(1.0 / ((c_1 + c_mu) * n * 10.0)));
        // TolFun looks back 10 + ceil(30 n / lambda) generations.
        const auto history_length = static_cast<std::size_t>(10 + std::ceil(30.0 * n / lam));

        // ---- state, sized once ---------------------------------------------
        detail::seeded_random rng(seed);
        const auto ul = static_cast<std::size_t>(lam);
        std::vector<vec> xs(ul + 1);  // xs[0]: x0, in the first batch only; xs[1..lam]: the samples (projected)
        std::vector<double> fs(ul + 1);
        std::vector<int> order(ul);
        std::vector<double> history(history_length, inf);  // best value of each recent generation (a ring)

        vec m = x0;
        double sigma = initial_sigma;
        mat C = scale.cwiseAbs2().asDiagonal();
        mat B = mat::Identity();
        vec D = scale;  // sqrt of C's eigenvalues
        vec p_s = vec::Zero(), p_c = vec::Zero();
        Eigen::SelfAdjointEigenSolver<mat> eig;

        optimization_result<N> res;
        vec best_x = x0;
        double best_f = inf;
        const auto finish = [&](bool converged, stop_reason why) {
            res.x = best_x;
            res.value = best_f;
            res.converged = converged && std::isfinite(best_f);
            res.reason = std::isfinite(best_f) ? why : stop_reason::non_finite_start;
            return res;
        };
        if (n_free == 0) {  // every coordinate held: the start is the answer
            xs[0] = x0;
            evaluate_all<N>(f, std::span<const vec>(xs.data(), 1), std::span<double>(fs.data(), 1));
            res.evaluations = 1;
            best_f = detail::rank_value(fs[0]);
            return finish(true, stop_reason::tolerance);
        }

        xs[0] = x0;
        while (true) {
            const bool first = res.iterations == 0;
            const long batch = lam + (first ? 1 : 0);
            if (res.iterations >= max_iterations) return finish(false, stop_reason::max_iterations);
            if (!first && res.evaluations + batch > max_evaluations) return finish(false, stop_reason::max_evaluations);

            if (!first && res.iterations % eigen_every == 0) {
                // Symmetric by construction up to rounding; the solver reads the lower triangle.
                eig.compute(C);
                B = eig.eigenvectors();
                D = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
                // A direction of C that rounding drove to 0 would make C^-1/2 infinite.
                D = D.cwiseMax(1e-20 * std::max(D.maxCoeff(), 1e-300));
            }
            for (std::size_t k = 1; k <= ul; ++k) {
                vec z;
                for (int i = 0; i < N; ++i) z(i) = rng.normal();
                xs[k] = b.project(m + sigma * (B * D.cwiseProduct(z)));
            }
            const std::size_t off = first ? 0 : 1;
            evaluate_all<N>(f, std::span<const vec>(xs.data() + off, ul + 1 - off),
                            std::span<double>(fs.data() + off, ul + 1 - off));
            res.evaluations += batch;
            ++res.iterations;
            if (first) {
                fs[0] = detail::rank_value(fs[0]);
                best_f = fs[0];
            }

            double gen_best = inf, gen_worst = -inf;
            for (std::size_t k = 1; k <= ul; ++k) {
                fs[k] = detail::rank_value(fs[k]);
                gen_best = std::min(gen_best, fs[k]);
                gen_worst = std::max(gen_worst, fs[k]);
                if (fs[k] < best_f) {
                    best_f = fs[k];
                    best_x = xs[k];
                }
            }
            if (!std::isfinite(gen_best)) {
                // Nothing finite at the start and around it: nowhere to go.
                if (!std::isfinite(best_f)) return finish(false, stop_reason::non_finite_start);
                // A generation wholly unstable says nothing about direction,
                // only that the steps are too long: halve them, keep m and C.
                sigma *= 0.5;
                continue;
            }

            // Rank (ties by index, so the order is the same with every sort).
            for (int k = 0; k < lam; ++k) order[static_cast<std::size_t>(k)] = k + 1;
            std::sort(order.begin(), order.end(), [&](int a, int c) {
                const double fa = fs[static_cast<std::size_t>(a)], fc = fs[static_cast<std::size_t>(c)];
                return fa < fc || (fa == fc && a < c);
            });

            const vec m_old = m;
            m.setZero();
            for (int i = 0; i < mu; ++i)
                m += w[static_cast<std::size_t>(i)] * xs[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
            const vec y_w = (m - m_old) / sigma;
            const vec c_inv_half_y = B * (B.transpose() * y_w).cwiseQuotient(D);  // C^-1/2 y_w
            p_s = (1.0 - c_s) * p_s + std::sqrt(c_s * (2.0 - c_s) * mu_eff) * c_inv_half_y;
            const double ps_norm = p_s.norm();
            const double g = static_cast<double>(res.iterations);  // generations done, g + 1 in the tutorial
            const bool h_s = ps_norm / std::sqrt(1.0 - std::pow(1.0 - c_s, 2.0 * g)) < (1.4 + 2.0 / (n + 1.0)) * chi_n;
            p_c = (1.0 - c_c) * p_c;
            if (h_s) p_c += std::sqrt(c_c * (2.0 - c_c) * mu_eff) * y_w;

            mat rank_mu = mat::Zero();
            for (int i = 0; i < mu; ++i) {
                const vec y = (xs[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] - m_old) / sigma;
                rank_mu.noalias() += w[static_cast<std::size_t>(i)] * (y * y.transpose());
            }
            const double delta_h = h_s ? 0.0 : c_c * (2.0 - c_c);  // the variance p_c lost while h_s stalled it
            C = (1.0 + c_1 * delta_h - c_1 - c_mu) * C + c_1 * (p_c * p_c.transpose()) + c_mu * rank_mu;
            for (int i = 0; i < N; ++i) {
                if (!fixed[static_cast<std::size_t>(i)]) continue;
                // A held coordinate never moves: keep C's unit entry so that it stays well conditioned.
                C.row(i).setZero();
                C.col(i).setZero();
                C(i, i) = 1.0;
                p_s(i) = 0.0;
                p_c(i) = 0.0;
            }
            // The exponent is capped at 1, as in Hansen's codes, so one odd generation cannot blow sigma up.
            sigma *= std::exp(std::min(1.0, (c_s / d_s) * (ps_norm / chi_n - 1.0)));

            // ---- stopping ----------------------------------------------------
            history[static_cast<std::size_t>(res.iterations - 1) % history_length] = gen_best;
            if (static_cast<std::size_t>(res.iterations) >= history_length && std::isfinite(gen_worst)) {
                const auto [lo, hi] = std::minmax_element(history.begin(), history.end());
                if (*hi - *lo < tol_f && gen_worst - gen_best < tol_f) return finish(true, stop_reason::tolerance);
            }
            bool small = true;
            for (int i = 0; i < N && small; ++i) {
                if (fixed[static_cast<std::size_t>(i)]) continue;
                small = sigma * std::sqrt(C(i, i)) < tol_x && sigma * std::abs(p_c(i)) < tol_x;
            }
            if (small) return finish(true, stop_reason::tolerance);
        }
    }
};

static_assert(Optimizer<cma_es>, "cma_es is an Optimizer policy");

}  // namespace sloop
