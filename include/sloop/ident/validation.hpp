#pragma once
// Residual analysis of an identified model, as MATLAB's resid does it for an
// output-error model: the residual e = y - yhat (yhat simulated from x0)
// should be white (normalized autocorrelation inside +-2.576/sqrt(N), the
// 99% band) and uncorrelated with past and future inputs.

#include <sloop/ident/fit.hpp>

#include <cmath>
#include <stdexcept>

namespace sloop {

struct residual_analysis {
    Eigen::MatrixXd autocorrelation;    // (max_lag + 1) x Ny, lag 0 first, normalized to 1 at lag 0
    Eigen::MatrixXd cross_correlation;  // (2 max_lag + 1) x (Nu Ny), lag -max_lag first; column j Ny + r: input j, output r
    Eigen::MatrixXd cross_bound;        // 99% band of each cross-correlation column (one row)
    double auto_bound = 0.0;            // 99% band of the autocorrelation
    int auto_outside = 0;               // lags 1..max_lag outside the band, over all outputs
    int cross_outside = 0;
    bool white = false;                 // at most 1% of the tested lags (and at least one) may lie outside by chance
    bool independent = false;
};

namespace detail {
// Normalized cross-correlation of a and b (zero mean) at lag tau: sum a[k+tau] b[k].
inline double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Eigen::Index tau) {
    const Eigen::Index n = a.size();
    double s = 0.0;
    for (Eigen::Index k = std::max<Eigen::Index>(0, -tau); k < n && k + tau < n; ++k) s += a(k + tau) * b(k);
    return s / std::sqrt(a.squaredNorm() * b.squaredNorm());
}
inline int allowed_outside(Eigen::Index tested) { return static_cast<int>(std::ceil(0.01 * static_cast<double>(tested))); }
}  // namespace detail

// Residual tests up to max_lag on residuals e (N x Ny) and inputs u (N x Nu).
template <class DU, class DE>
[[nodiscard]] residual_analysis analyze_residuals(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DE>& e, int max_lag = 25) {
    detail::check_io(u, e, 2 * max_lag + 2, "analyze_residuals");
    if (max_lag < 1) throw std::invalid_argument("analyze_residuals: max_lag must be at least 1");
    const Eigen::Index n = u.rows();
    const double z99 = 2.5758293035489004;  // two-sided 99% quantile of the standard normal
    residual_analysis r;
    r.auto_bound = z99 / std::sqrt(static_cast<double>(n));
    r.autocorrelation.resize(max_lag + 1, e.cols());
    r.cross_correlation.resize(2 * max_lag + 1, u.cols() * e.cols());
    r.cross_bound.resize(1, u.cols() * e.cols());
    for (Eigen::Index c = 0; c < e.cols(); ++c) {
        Eigen::VectorXd ec = e.col(c).template cast<double>();
        ec.array() -= ec.mean();
        if (!(ec.squaredNorm() > 0.0)) throw std::domain_error("analyze_residuals: a residual channel is identically zero");
        for (int t = 0; t <= max_lag; ++t) {
            r.autocorrelation(t, c) = detail::correlation(ec, ec, t);
            if (t > 0 && std::abs(r.autocorrelation(t, c)) > r.auto_bound) ++r.auto_outside;
        }
        for (Eigen::Index j = 0; j < u.cols(); ++j) {
            Eigen::VectorXd uj = u.col(j).template cast<double>();
            uj.array() -= uj.mean();
            if (!(uj.squaredNorm() > 0.0)) throw std::domain_error("analyze_residuals: an input channel is constant");
            // Bartlett: var r_eu(tau) ~ (1/N) sum_k r_ee(k) r_uu(k); a coloured input widens the band.
            double v = 0.0;
            for (int k = -max_lag; k <= max_lag; ++k) v += detail::correlation(ec, ec, k) * detail::correlation(uj, uj, k);
            const double bound = z99 * std::sqrt(std::max(v, 1.0) / static_cast<double>(n));
            const Eigen::Index col = j * e.cols() + c;
            r.cross_bound(0, col) = bound;
            for (int t = -max_lag; t <= max_lag; ++t) {
                const double x = detail::correlation(ec, uj, t);  // residual at k + t against input at k
                r.cross_correlation(t + max_lag, col) = x;
                if (std::abs(x) > bound) ++r.cross_outside;
            }
        }
    }
    r.white = r.auto_outside <= detail::allowed_outside(max_lag * e.cols());
    r.independent = r.cross_outside <= detail::allowed_outside((2 * max_lag + 1) * u.cols() * e.cols());
    return r;
}

// Residuals of a model simulated from x0, then the tests above.
template <class S, int Nx, int Nu, int Ny, class DU, class DY>
[[nodiscard]] residual_analysis analyze_residuals(const discrete_state_space<S, Nx, Nu, Ny>& m, const vector<S, Nx>& x0,
                                                  const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y, int max_lag = 25) {
    detail::check_io(u, y, 2, "analyze_residuals");
    const Eigen::MatrixXd e = y.template cast<double>() - simulate_output(m, x0, u).template cast<double>();
    return analyze_residuals(u, e, max_lag);
}

}  // namespace sloop
