#pragma once
// nelder_mead: the downhill simplex method (Nelder & Mead 1965) as MATLAB's
// fminsearch runs it (Lagarias et al. 1998): the usual coefficients or the
// dimension-adaptive ones of Gao & Han (2012), termination on simplex size
// and value spread, an evaluation budget, restarts when the simplex collapses,
// box bounds by projection, and +inf values (unstable candidates) tolerated.

#include <sloop/optim/concepts.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloop {

struct nelder_mead {
    bool adaptive = false;       // Gao & Han coefficients; they help from about 5 parameters up
    double tol_x = 1e-6;         // largest vertex distance from the best (infinity norm), like TolX
    double tol_f = 1e-8;         // largest value difference from the best, like TolFun
    long max_evaluations = 20000;
    long max_iterations = 100000;
    int max_restarts = 2;        // fresh simplexes at the best point after a collapse
    double relative_step = 0.05;   // initial edge, as a fraction of |x0_i| (fminsearch: 5 %)
    double absolute_step = 0.00025;  // initial edge where x0_i == 0 (fminsearch: 0.00025)
    // On coordinates with two finite bounds, edges are relative_step of the
    // bound width instead: in a box the width is the natural scale.
    bool steps_from_box = true;

    struct coefficients {
        double reflection, expansion, contraction, shrink;
    };
    [[nodiscard]] coefficients coefficients_for(int n) const {
        if (!adaptive) return {1.0, 2.0, 0.5, 0.5};
        const double dn = static_cast<double>(n);
        return {1.0, 1.0 + 2.0 / dn, 0.75 - 1.0 / (2.0 * dn), 1.0 - 1.0 / dn};
    }

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        return minimize(f, x0, box<N>::unbounded());
    }

    template <class F, int N>
        requires Objective<F, N>
    [[nodiscard]] optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& bounds) const {
        validate();
        return run<F, N>(f, detail::checked_start("nelder_mead", x0, bounds), bounds);
    }

    void validate() const {
        if (!(tol_x >= 0.0) || !(tol_f >= 0.0)) throw std::invalid_argument("nelder_mead: tolerances must be non-negative");
        if (max_evaluations < 1) throw std::invalid_argument("nelder_mead: max_evaluations must be at least 1");
        if (!(relative_step > 0.0) || !(absolute_step > 0.0))
            throw std::invalid_argument("nelder_mead: initial steps must be positive");
    }

private:
    // The simplex spans the free coordinates only: one whose bounds are
    // equal (a gain held fixed) gets no edge, since a zero edge would make
    // two vertices coincide and the simplex flat from the start. With n
    // free coordinates the simplex has n + 1 vertices, v[0..n].
    template <int N>
    struct simplex {
        std::array<vector<double, N>, N + 1> v;
        std::array<double, N + 1> f;
        int n = N;
        std::array<int, static_cast<std::size_t>(N)> free{};  // the free coordinates, first n used

        // Insertion sort: after one step only the replaced vertex is out of place.
        void order() {
            for (int i = 1; i <= n; ++i) {
                const vector<double, N> vi = v[i];
                const double fi = f[i];
                int j = i - 1;
                while (j >= 0 && f[j] > fi) {
                    v[j + 1] = v[j];
                    f[j + 1] = f[j];
                    --j;
                }
                v[j + 1] = vi;
                f[j + 1] = fi;
            }
        }
        [[nodiscard]] double size() const {
            double s = 0.0;
            for (int i = 1; i <= n; ++i) s = std::max(s, (v[i] - v[0]).cwiseAbs().maxCoeff());
            return s;
        }
        [[nodiscard]] double spread() const {
            double s = 0.0;
            for (int i = 1; i <= n; ++i) s = std::max(s, std::abs(f[i] - f[0]));
            return std::isfinite(s) ? s : std::numeric_limits<double>::infinity();
        }
        // |det(edges)| / product of edge lengths over the free coordinates: 0
        // for a flat simplex, which can no longer move in some direction (the
        // failure McKinnon showed).
        [[nodiscard]] double flatness() const {
            if constexpr (N == 1) {
                return v[1](0) != v[0](0) ? 1.0 : 0.0;  // a segment is flat only when it has no length
            }
            matrix<double, N, N> e = matrix<double, N, N>::Identity();
            double prod = 1.0;
            for (int i = 0; i < n; ++i) {
                double len2 = 0.0;
                for (int k = 0; k < n; ++k) {
                    const int c = free[static_cast<std::size_t>(k)];
                    e(k, i) = v[i + 1](c) - v[0](c);
                    len2 += e(k, i) * e(k, i);
                }
                const double len = std::sqrt(len2);
                if (len == 0.0) return 0.0;
                prod *= len;
            }
            return std::abs(e.determinant()) / prod;
        }
    };

    template <int N>
    [[nodiscard]] double edge(const vector<double, N>& x, const box<N>& b, int i) const {
        if (steps_from_box && std::isfinite(b.lower(i)) && std::isfinite(b.upper(i)) && b.upper(i) > b.lower(i))
            return relative_step * (b.upper(i) - b.lower(i));
        return x(i) != 0.0 ? relative_step * std::abs(x(i)) : absolute_step;
    }

    // Vertices x + edge_i e_i over the free coordinates, turned inward when
    // they would leave the box.
    template <class F, int N>
    void build(simplex<N>& s, const vector<double, N>& x, double fx, const box<N>& b, const F& eval) const {
        s.v[0] = x;
        s.f[0] = fx;
        for (int k = 0; k < s.n; ++k) {
            const int i = s.free[static_cast<std::size_t>(k)];
            const double h = edge(x, b, i);
            vector<double, N> y = x;
            y(i) = x(i) + h;
            if (y(i) > b.upper(i)) y(i) = x(i) - h;
            y = b.project(y);
            s.v[k + 1] = y;
            s.f[k + 1] = eval(y);
        }
        s.order();
    }

    template <class F, int N>
    [[nodiscard]] optimization_result<N> run(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        optimization_result<N> res;
        const auto eval = [&](const vector<double, N>& x) {
            ++res.evaluations;
            const double y = static_cast<double>(f(x));
            return std::isnan(y) ? std::numeric_limits<double>::infinity() : y;  // NaN ranks as +inf
        };
        simplex<N> s;
        s.n = 0;
        for (int i = 0; i < N; ++i)
            if (!(b.lower(i) == b.upper(i))) s.free[static_cast<std::size_t>(s.n++)] = i;
        const int n = s.n;
        const coefficients c = coefficients_for(std::max(n, 1));
        build(s, x0, eval(x0), b, eval);
        double f_at_restart = s.f[0];

        const auto finish = [&](bool converged, stop_reason why) {
            res.x = s.v[0];
            res.value = s.f[0];
            res.converged = converged;
            res.reason = why;
            return res;
        };

        while (true) {
            if (!std::isfinite(s.f[0])) {
                // No finite vertex: the search has nowhere to go.
                return finish(false, stop_reason::non_finite_start);
            }
            if (n == 0) return finish(true, stop_reason::tolerance);  // every coordinate is fixed
            const bool collapsed = s.size() <= tol_x && s.spread() <= tol_f;
            const bool flat = !collapsed && res.iterations % (n + 1) == n && s.flatness() < 1e-12;
            if (collapsed || flat) {
                // A restart that improved the best value more than tol_f earns another.
                const bool worth = res.restarts == 0 || f_at_restart - s.f[0] > tol_f || flat;
                if (res.restarts >= max_restarts || !worth) return finish(collapsed, stop_reason::tolerance);
                if (res.evaluations + n > max_evaluations) return finish(false, stop_reason::max_evaluations);
                ++res.restarts;
                f_at_restart = s.f[0];
                const vector<double, N> best = s.v[0];
                build(s, best, s.f[0], b, eval);
                continue;
            }
            if (res.evaluations >= max_evaluations) return finish(false, stop_reason::max_evaluations);
            if (res.iterations >= max_iterations) return finish(false, stop_reason::max_iterations);
            ++res.iterations;

            vector<double, N> centroid = vector<double, N>::Zero();
            for (int i = 0; i < n; ++i) centroid += s.v[i];
            centroid /= static_cast<double>(n);
            const vector<double, N> worst = s.v[n];

            const vector<double, N> xr = b.project(centroid + c.reflection * (centroid - worst));
            const double fr = eval(xr);
            if (fr < s.f[0]) {
                const vector<double, N> xe =
                    b.project(centroid + c.reflection * c.expansion * (centroid - worst));
                const double fe = eval(xe);
                if (fe < fr) {
                    s.v[n] = xe;
                    s.f[n] = fe;
                } else {
                    s.v[n] = xr;
                    s.f[n] = fr;
                }
            } else if (fr < s.f[n - 1]) {
                s.v[n] = xr;
                s.f[n] = fr;
            } else {
                bool shrink = true;
                if (fr < s.f[n]) {  // outside contraction
                    const vector<double, N> xc = b.project(centroid + c.contraction * (xr - centroid));
                    const double fc = eval(xc);
                    if (fc <= fr) {
                        s.v[n] = xc;
                        s.f[n] = fc;
                        shrink = false;
                    }
                } else {  // inside contraction
                    const vector<double, N> xc = b.project(centroid + c.contraction * (worst - centroid));
                    const double fc = eval(xc);
                    if (fc < s.f[n]) {
                        s.v[n] = xc;
                        s.f[n] = fc;
                        shrink = false;
                    }
                }
                if (shrink) {
                    for (int i = 1; i <= n; ++i) {
                        s.v[i] = b.project(s.v[0] + c.shrink * (s.v[i] - s.v[0]));
                        s.f[i] = eval(s.v[i]);
                    }
                }
            }
            s.order();
        }
    }
};

}  // namespace sloop
