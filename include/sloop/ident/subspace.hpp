#pragma once
// The subspace identification that N4SID and MOESP share, from the weighted
// projection (ident/subspace_projection.hpp): A and C from the shift
// structure of the extended observability matrix, then B, D and x0 by least
// squares on the simulated output (ident/fit_input_matrices.hpp), the
// candidate weightings compared by their simulation error; and the singular
// values for order selection. The entry points are n4sid (ident/n4sid.hpp)
// and moesp (ident/moesp.hpp).

#include <sloop/blocks/state_space.hpp>
#include <sloop/ident/data.hpp>
#include <sloop/ident/fit.hpp>
#include <sloop/ident/fit_input_matrices.hpp>
#include <sloop/ident/subspace_options.hpp>
#include <sloop/ident/subspace_projection.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace sloop {

namespace detail {

// One weighting from L to a scaled model (A, C from the shift structure;
// B, D, x0 by least squares on the simulated output) and its mean squared
// simulation error on the scaled data.
template <int Nx, int Nu, int Ny>
struct scaled_candidate {
    matrix<double, Nx, Nx> a;
    matrix<double, Ny, Nx> c;
    fit_input_matrices_result<Nx, Nu, Ny> e;
    Eigen::VectorXd singular_values;
    double error = 0.0;  // mean squared simulation error over the whole record
    double spectral_radius = 0.0;
    Eigen::Index fitted_samples = 0;
    [[nodiscard]] bool stable() const { return spectral_radius < 1.0; }
};

// The candidate to keep: a stable model beats an unstable one whatever
// their errors; then the smaller simulation error; then (both diverge) the
// smaller spectral radius.
template <int Nx, int Nu, int Ny>
bool better(const scaled_candidate<Nx, Nu, Ny>& a, const scaled_candidate<Nx, Nu, Ny>& b) {
    if (a.stable() != b.stable()) return a.stable();
    if (a.error != b.error) return a.error < b.error;
    return a.spectral_radius < b.spectral_radius;
}

// The spectral radius as lim ||A^m||^(1/m) (Gelfand), m = 2^64 by repeated
// squaring of A / ||A|| with the logarithms of the norms summed, so nothing
// overflows. ||A^m|| >= rho^m, and ||A^m|| / rho^m grows at most like a
// power of m, so at m = 2^64 the estimate is rho to rounding. Products only:
// an eigensolver per order (EigenSolver<4x4>, <8x8>) took the compile time of
// tests/ident/real_data_test.cpp from 48 to 103 s.
template <int N>
double spectral_radius(const matrix<double, N, N>& a) {
    matrix<double, N, N> p = a;
    double log_rho = 0.0, weight = 1.0;  // log_rho = sum_k ln ||p_k^2|| / 2^k
    for (int k = 0; k <= 64; ++k) {
        const double norm = p.cwiseAbs().colwise().sum().maxCoeff();
        if (!(norm > 0.0)) return 0.0;  // a power of A vanished: nilpotent
        log_rho += std::log(norm) * weight;
        p /= norm;
        p = (p * p).eval();
        weight *= 0.5;
    }
    return std::exp(log_rho);
}

// Samples over which B, D, x0 of a model with spectral radius rho are fitted:
// the whole record when it is stable; when not, the prefix over which rho^k
// stays below 1e6 (past it the simulated output, and with it the least
// squares, is ruled by the growth alone), but no fewer than four samples
// per parameter and two Hankel depths.
inline Eigen::Index fit_length(double rho, Eigen::Index n, Eigen::Index parameters, int block_rows) {
    if (!(rho > 1.0)) return n;
    const double growth = std::log(1e6) / std::log(rho);
    const Eigen::Index floor = std::min<Eigen::Index>(n, 4 * parameters + 2 * block_rows);
    if (!(growth < static_cast<double>(n))) return n;
    return std::max(floor, static_cast<Eigen::Index>(growth));
}

template <int Nx, int Nu, int Ny>
scaled_candidate<Nx, Nu, Ny> identify_weighted(const Eigen::MatrixXd& lower, const Eigen::MatrixXd& us,
                                               const Eigen::MatrixXd& ys, int i, subspace_weighting weighting,
                                               const subspace_options& opt, const char* who) {
    const projection p = weighted_projection(lower, Nu, Ny, i, weighting, opt.rcond);
    const Eigen::VectorXd& s = p.singular_values;
    if (!(s(Nx - 1) > 1e-13 * s(0)))
        throw std::domain_error(std::string(who) + ": the data support fewer than " + std::to_string(Nx) +
                                " states (singular value " + std::to_string(Nx) +
                                " is zero); the input is not exciting enough or the order is too high");
    Eigen::MatrixXd gamma = p.left.leftCols(Nx) * s.head(Nx).cwiseSqrt().asDiagonal();
    if (p.unweight.size() > 0) gamma = (p.unweight * gamma).eval();
    const Eigen::Index rows = Ny * (i - 1);
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> shift(gamma.topRows(rows));
    scaled_candidate<Nx, Nu, Ny> r;
    r.a = shift.solve(gamma.bottomRows(rows));
    r.c = gamma.topRows(Ny);
    if (!all_finite(r.a) || !all_finite(r.c))
        throw std::domain_error(std::string(who) + ": the shift equations gave a non-finite A or C");
    r.spectral_radius = spectral_radius<Nx>(r.a);
    const Eigen::Index parameters = (opt.estimate_x0 ? Nx : 0) + Nx * Nu + (opt.feedthrough ? Ny * Nu : 0);
    r.fitted_samples = fit_length(r.spectral_radius, us.rows(), parameters, i);
    try {
        r.e = fit_input_matrices<Nx, Nu, Ny>(r.a, r.c, us.topRows(r.fitted_samples), ys.topRows(r.fitted_samples),
                                             opt.feedthrough, opt.estimate_x0);
    } catch (const std::domain_error&) {
        // Only an unstable A can overflow the simulated responses: keep it,
        // flagged, with B = D = 0 and x0 = 0 rather than hide it.
        if (r.stable()) throw;
        r.e = {};
        r.fitted_samples = 0;
    }
    r.singular_values = s;
    discrete_state_space<double, Nx, Nu, Ny> scaled;
    scaled.A = r.a;
    scaled.B = r.e.B;
    scaled.C = r.c;
    scaled.D = r.e.D;
    const double sum = (ys - simulate_output(scaled, r.e.x0, us)).squaredNorm();
    r.error = std::isfinite(sum) ? sum / static_cast<double>(us.rows()) : std::numeric_limits<double>::infinity();
    return r;
}

template <int Nx, int Nu, int Ny, class DU, class DY>
subspace_result<Nx, Nu, Ny> subspace_identify(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y,
                                              const subspace_options& opt, subspace_weighting weighting,
                                              const char* who) {
    static_assert(Nx > 0 && Nu > 0 && Ny > 0, "the model order and the channel counts must be positive");
    static_assert(DU::ColsAtCompileTime == Eigen::Dynamic || DU::ColsAtCompileTime == Nu,
                  "the input must have one column per model input (rows are samples)");
    static_assert(DY::ColsAtCompileTime == Eigen::Dynamic || DY::ColsAtCompileTime == Ny,
                  "the output must have one column per model output (rows are samples)");
    detail::check_io(u, y, 2, who);
    if (u.cols() != Nu || y.cols() != Ny)
        throw std::invalid_argument(std::string(who) + ": the data have " + std::to_string(u.cols()) + " input and " +
                                    std::to_string(y.cols()) + " output columns, the model " + std::to_string(Nu) +
                                    " and " + std::to_string(Ny) + " (rows are samples)");
    detail::require_sample_time(who, "options.dt", opt.dt);
    const int i = choose_block_rows(opt.block_rows, Nx, u.rows(), Nu, Ny, who);
    const Eigen::MatrixXd ud = u.template cast<double>(), yd = y.template cast<double>();
    const Eigen::VectorXd su = channel_rms(ud, who, "input"), sy = channel_rms(yd, who, "output");
    const Eigen::MatrixXd us = ud * su.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd ys = yd * sy.cwiseInverse().asDiagonal();

    const Eigen::MatrixXd lower = hankel_lq(us, ys, i);
    subspace_weighting used = weighting;
    std::optional<scaled_candidate<Nx, Nu, Ny>> best;
    if (weighting != subspace_weighting::automatic) {
        best = identify_weighted<Nx, Nu, Ny>(lower, us, ys, i, weighting, opt, who);
    } else {
        // A weighting that fails (too few states supported) drops out, and
        // an unstable model loses to any stable one; if all fail, the first
        // error is reported.
        std::exception_ptr first_error;
        for (auto w : {subspace_weighting::moesp, subspace_weighting::cva, subspace_weighting::none}) {
            try {
                auto c = identify_weighted<Nx, Nu, Ny>(lower, us, ys, i, w, opt, who);
                if (!best || better(c, *best)) {
                    best = std::move(c);
                    used = w;
                }
            } catch (const std::exception&) {
                if (!first_error) first_error = std::current_exception();
            }
        }
        if (!best) std::rethrow_exception(first_error);
    }
    const matrix<double, Nx, Nx>& a = best->a;
    const matrix<double, Ny, Nx>& cs = best->c;
    const auto& e = best->e;
    const Eigen::VectorXd& s = best->singular_values;

    subspace_result<Nx, Nu, Ny> r;
    r.model.A = a;
    r.model.C = sy.asDiagonal() * cs;
    r.model.B = e.B * su.cwiseInverse().asDiagonal();
    r.model.D = sy.asDiagonal() * e.D * su.cwiseInverse().asDiagonal();
    r.model.dt = opt.dt;
    r.x0 = e.x0;
    r.singular_values = s;
    r.block_rows = i;
    r.weighting = used;
    r.stable = best->stable();
    r.spectral_radius = best->spectral_radius;
    r.fitted_samples = best->fitted_samples;
    return r;
}

}  // namespace detail

// Singular values of the weighted projection for order selection, before an
// order is chosen (block_rows = 0 takes min(15, the cap)). MOESP by default:
// its projection removes the future inputs, so the noise floor is flatter and
// the gap at the true order clearer than in the unweighted N4SID projection.
template <class DU, class DY>
[[nodiscard]] Eigen::VectorXd subspace_singular_values(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y,
                                                       subspace_options opt = {},
                                                       subspace_weighting weighting = subspace_weighting::moesp) {
    if (weighting == subspace_weighting::automatic)
        throw std::invalid_argument("subspace_singular_values: choose one weighting (automatic picks by a model's fit)");
    detail::check_io(u, y, 2, "subspace_singular_values");
    const int cap = detail::max_block_rows(u.rows(), u.cols(), y.cols());
    if (opt.block_rows == 0) opt.block_rows = std::min(15, cap);
    const int i = detail::choose_block_rows(opt.block_rows, 0, u.rows(), u.cols(), y.cols(), "subspace_singular_values");
    const Eigen::MatrixXd ud = u.template cast<double>(), yd = y.template cast<double>();
    const Eigen::MatrixXd us = ud * detail::channel_rms(ud, "subspace_singular_values", "input").cwiseInverse().asDiagonal();
    const Eigen::MatrixXd ys = yd * detail::channel_rms(yd, "subspace_singular_values", "output").cwiseInverse().asDiagonal();
    return detail::weighted_projection(detail::hankel_lq(us, ys, i), us.cols(), ys.cols(), i, weighting, opt.rcond)
        .singular_values;
}

}  // namespace sloop
