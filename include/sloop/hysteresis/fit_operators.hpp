#pragma once
// Fitting Prandtl-Ishlinskii and Maxwell-slip models to a measured record:
// thresholds on a uniform grid over the input's half-range, weights by
// non-negative least squares (each play or elasto-slide element has a
// non-negative weight), the output offset free. Offline: it allocates.

#include <sloop/hysteresis/maxwell_slip.hpp>
#include <sloop/optim/nnls.hpp>
#include <sloop/hysteresis/prandtl_ishlinskii.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sloop {

// The options of fit_prandtl_ishlinskii; fit_maxwell_slip puts its
// deflection limits on the same grid and takes the same options.
struct fit_prandtl_ishlinskii_options {
    // Largest threshold as a fraction of half the input range; a play whose
    // threshold exceeds the half-range never moves and carries no information.
    double threshold_span = 1.0;
};
using fit_maxwell_slip_options = fit_prandtl_ishlinskii_options;

// The name before issue 16 (options are named after their function), kept
// for one release (README, changelog).
using operator_fit_options [[deprecated("use fit_prandtl_ishlinskii_options or fit_maxwell_slip_options")]] =
    fit_prandtl_ishlinskii_options;

namespace detail {
inline void check_fit_record(const Eigen::VectorXd& v, const Eigen::VectorXd& y, int n, const char* who) {
    if (v.size() != y.size()) throw std::invalid_argument(std::string(who) + ": input and output records differ in length");
    if (v.size() < n + 2) throw std::invalid_argument(std::string(who) + ": the record is shorter than the number of weights");
    if (!v.allFinite() || !y.allFinite()) throw std::invalid_argument(std::string(who) + ": the records must be finite");
    if (!(v.maxCoeff() > v.minCoeff())) throw std::invalid_argument(std::string(who) + ": the input is constant");
}

// The largest threshold, span * (max v - min v) / 2: finite and > 0, or the
// grid (and every threshold on it) would be NaN or infinite. The grid is
// built as half * i / n, so half * n must be finite too.
inline double threshold_half_range(const Eigen::VectorXd& v, const fit_prandtl_ishlinskii_options& opt, int n,
                                   const char* who) {
    const double span = opt.threshold_span;
    if (!(span > 0.0) || !std::isfinite(span))
        throw parameter_error(who, "threshold_span", span,
                              "a finite value > 0 (the largest threshold as a fraction of half the input range)");
    const double half = 0.5 * (v.maxCoeff() - v.minCoeff()) * span;
    if (!std::isfinite(half * n))
        throw parameter_error(who, "threshold_span", span,
                              "a value small enough for the threshold grid to stay finite (half the input range "
                              "times threshold_span is " + format_number(half) + ")");
    return half;
}

// All weights zero: the output is constant, or it falls as the input rises,
// which no sum of plays with non-negative weights can follow. The fitted
// operator would then be a constant with no inverse.
inline void require_some_hysteresis(const Eigen::VectorXd& w, const char* who) {
    if (!(w.maxCoeff() > 0.0))
        throw std::domain_error(std::string(who) +
                                ": every fitted weight is zero, so there is no hysteresis to fit (the output is "
                                "constant, or it decreases as the input increases); the model would have no inverse");
}

// Column j: play response of v - v(0) with threshold r(j), from virgin memory.
inline Eigen::MatrixXd play_columns(const Eigen::VectorXd& v, const Eigen::VectorXd& r) {
    Eigen::MatrixXd h(v.size(), r.size());
    for (Eigen::Index j = 0; j < r.size(); ++j) {
        double z = 0.0;
        for (Eigen::Index k = 0; k < v.size(); ++k) {
            z = play(v(k) - v(0), r(j), z);
            h(k, j) = z;
        }
    }
    return h;
}

// NNLS with a free offset: centring removes the offset from the problem,
// which then reappears as mean(y) - mean(H) w.
struct offset_nnls_result {
    Eigen::VectorXd weights;
    double offset;
};
template <class MH>
offset_nnls_result nnls_with_offset(const MH& h, const Eigen::VectorXd& y) {
    const Eigen::RowVectorXd hm = h.colwise().mean();
    const double ym = y.mean();
    const Eigen::MatrixXd hc = h.rowwise() - hm;
    const Eigen::VectorXd w = nnls(hc, (y.array() - ym).matrix());
    return {w, ym - hm.dot(w)};
}
}  // namespace detail

// N plays on thresholds r_i = i/N * span * (max v - min v)/2, i = 0..N-1.
template <int N>
[[nodiscard]] prandtl_ishlinskii<double, N> fit_prandtl_ishlinskii(const Eigen::VectorXd& v, const Eigen::VectorXd& y,
                                                                   fit_prandtl_ishlinskii_options opt = {}) {
    detail::check_fit_record(v, y, N, "fit_prandtl_ishlinskii");
    const double half = detail::threshold_half_range(v, opt, N, "fit_prandtl_ishlinskii");
    Eigen::VectorXd r(N);
    for (int i = 0; i < N; ++i) r(i) = half * i / N;
    Eigen::MatrixXd h = detail::play_columns(v, r);
    auto fit = detail::nnls_with_offset(h, y);
    detail::require_some_hysteresis(fit.weights, "fit_prandtl_ishlinskii");
    if (!(fit.weights(0) > 0.0)) {
        // A zero elastic weight would make the operator non-invertible; force
        // a small positive one (1e-6 of the total) and refit the rest.
        const double floor = 1e-6 * std::max(fit.weights.sum(), 1e-300);
        const Eigen::VectorXd y2 = y - floor * h.col(0);
        fit = detail::nnls_with_offset(h, y2);
        fit.weights(0) += floor;
    }
    prandtl_ishlinskii<double, N> pi;
    for (int i = 0; i < N; ++i) {
        pi.thresholds(i) = r(i);
        pi.weights(i) = fit.weights(i);
    }
    pi.input_offset = v(0);
    pi.output_offset = fit.offset;
    return pi;
}

// N elasto-slide elements with deflection limits f_i/k_i = i/N * span *
// (max v - min v)/2, i = 1..N, and a linear spring; stiffnesses >= 0.
// An element whose fitted stiffness is zero keeps a negligible one so that
// f_i / k_i stays defined.
template <int N>
[[nodiscard]] maxwell_slip<double, N> fit_maxwell_slip(const Eigen::VectorXd& v, const Eigen::VectorXd& y,
                                                       fit_maxwell_slip_options opt = {}) {
    detail::check_fit_record(v, y, N + 1, "fit_maxwell_slip");
    const double half = detail::threshold_half_range(v, opt, N, "fit_maxwell_slip");
    Eigen::VectorXd r(N);
    for (int i = 0; i < N; ++i) r(i) = half * (i + 1) / N;
    const Eigen::MatrixXd plays = detail::play_columns(v, r);
    Eigen::MatrixXd h(v.size(), N + 1);
    h.col(0) = v.array() - v(0);
    for (int i = 0; i < N; ++i) h.col(i + 1) = h.col(0) - plays.col(i);  // stop operators
    const auto fit = detail::nnls_with_offset(h, y);
    detail::require_some_hysteresis(fit.weights, "fit_maxwell_slip");
    maxwell_slip<double, N> m;
    m.linear_stiffness = fit.weights(0);
    const double tiny = 1e-12 * std::max(fit.weights.maxCoeff(), 1e-300);
    for (int i = 0; i < N; ++i) {
        m.stiffness(i) = std::max(fit.weights(i + 1), tiny);
        m.breakaway(i) = m.stiffness(i) * r(i);
    }
    m.input_offset = v(0);
    m.output_offset = fit.offset;
    return m;
}

}  // namespace sloop
