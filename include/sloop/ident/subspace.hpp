#pragma once
// The machinery N4SID and MOESP share: the block Hankel matrix of the data,
// its LQ factor (Householder QR of the transpose, never the normal
// equations), the weighted projection whose SVD gives the extended
// observability matrix, A and C from its shift structure, then B, D and x0
// by least squares on the simulated output (ident/bd_x0.hpp).

#include <sloop/blocks/state_space.hpp>
#include <sloop/ident/bd_x0.hpp>
#include <sloop/ident/data.hpp>
#include <sloop/ident/fit.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sloop {

// The weights of the projection whose SVD gives the extended observability
// matrix (Van Overschee & De Moor's unifying theorem, Automatica 32(12), 1996;
// MATLAB's n4sid calls the choice N4Weight). All three see the same subspace
// on ideal data; they differ in how noise and coloured inputs bias it.
enum class subspace_weighting {
    none,   // the plain oblique projection of Yf along Uf on the past (W1 = W2 = I)
    moesp,  // W2 removes the future inputs: Yf projected on the complement of Uf
    cva,    // canonical variates: W1 = (Yf P Yf')^(-1/2) as well, P that projector
    automatic,  // all three from one LQ factor; keep the smallest simulation error
};

[[nodiscard]] constexpr std::string_view to_string(subspace_weighting w) {
    switch (w) {
        case subspace_weighting::none: return "none";
        case subspace_weighting::moesp: return "moesp";
        case subspace_weighting::cva: return "cva";
        case subspace_weighting::automatic: return "automatic";
    }
    return "unknown";
}

struct subspace_options {
    // Block rows i of the Hankel matrix (SLICOT's NOBR, Octave's 's'); 0 takes
    // the rule of Octave's control package: min(2 Nx, Nx + 10), capped at
    // floor((N + 1) / (2 (Nu + Ny + 1))) so that the Hankel matrix is tall.
    int block_rows = 0;
    bool feedthrough = false;  // estimate D (Octave's n4sid does; MATLAB's default does not)
    bool estimate_x0 = true;   // false: the record starts at rest, x0 = 0
    double dt = 1.0;           // sample time stored in the model
    double rcond = 0.0;        // relative rank threshold of the pseudo-inverses; 0: machine precision
    // n4sid only (moesp always weighs as MOESP). No weighting wins on every
    // record: on the DaISy robot arm (order 4) the plain projection gives an
    // unstable model and CVA fits 96 %; on the P-885 piezo record the plain
    // one fits best. automatic, the default, computes the three models from
    // the one LQ factor and keeps the one whose simulated output is closest
    // to the data (the criterion fit_percent reports). Where the future
    // outputs are noise-free, CVA's weight does not exist and MOESP's is used.
    subspace_weighting weighting = subspace_weighting::automatic;
};

template <int Nx, int Nu, int Ny>
struct subspace_result {
    discrete_state_space<double, Nx, Nu, Ny> model;
    vector<double, Nx> x0 = vector<double, Nx>::Zero();  // estimated initial state
    Eigen::VectorXd singular_values;                     // of the weighted projection, i*Ny of them
    int block_rows = 0;
    subspace_weighting weighting = subspace_weighting::moesp;  // the one used (never automatic)
    // An unstable model is returned, not thrown, so that it can be seen:
    // stable is false when A has an eigenvalue on or outside the unit circle.
    // Its simulated output grows without bound over a long record (the fit
    // of fit_percent is then -inf or far below 0), so its B, D and x0 are
    // fitted on the first fitted_samples samples only, over which A^k grows
    // by at most about 1e6; a stable model is fitted on the whole record.
    // fitted_samples is 0 (and B, D, x0 are 0) if even that prefix overflowed.
    bool stable = true;
    double spectral_radius = 0.0;  // largest |eigenvalue| of A
    Eigen::Index fitted_samples = 0;
};

namespace detail {

inline int max_block_rows(Eigen::Index n, Eigen::Index nu, Eigen::Index ny) {
    return static_cast<int>((n + 1) / (2 * (nu + ny + 1)));
}

inline int choose_block_rows(int requested, int order, Eigen::Index n, Eigen::Index nu, Eigen::Index ny,
                             const char* who) {
    const int cap = max_block_rows(n, nu, ny);
    const int i = requested > 0 ? requested : std::min(std::min(2 * order, order + 10), cap);
    if (requested < 0) throw std::invalid_argument(std::string(who) + ": block_rows must be positive (or 0 for the default)");
    if (i > cap)
        throw std::invalid_argument(std::string(who) + ": " + std::to_string(i) + " block rows need at least " +
                                    std::to_string(2 * i * (nu + ny + 1) - 1) + " samples, the record has " +
                                    std::to_string(n));
    if (i <= order)
        throw std::invalid_argument(std::string(who) + ": the order (" + std::to_string(order) +
                                    ") must be smaller than the number of block rows (" + std::to_string(i) +
                                    "); give more block rows or a longer record");
    return i;
}

// Per-channel RMS, so that volts and micrometres weigh alike in the SVD.
inline Eigen::VectorXd channel_rms(const Eigen::MatrixXd& m, const char* who, const char* what) {
    Eigen::VectorXd s = (m.colwise().squaredNorm() / static_cast<double>(m.rows())).cwiseSqrt().transpose();
    for (Eigen::Index j = 0; j < s.size(); ++j)
        if (!(s(j) > 0.0))
            throw std::invalid_argument(std::string(who) + ": " + what + " channel " + std::to_string(j) +
                                        " is identically zero");
    return s;
}

struct projection {
    Eigen::MatrixXd left;           // left singular vectors of the weighted projection
    Eigen::VectorXd singular_values;
    Eigen::MatrixXd unweight;       // W1^-1 (empty: W1 = I); the observability matrix is W1^-1 U1 S1^(1/2)
};

// The lower-triangular factor L of H = L Q' for the block Hankel matrix H of
// the scaled data us (N x m), ys (N x l), rows ordered [Uf; Up; Yp; Yf] so
// that the past Wp = [Up; Yp] is one contiguous block. Templates although
// only MatrixXd reaches them: the QR and the SVDs are then instantiated by the
// translation units that identify, not by every one that includes sloop.hpp
// (they cost the compiler tens of seconds).
template <class DU, class DY>
Eigen::MatrixXd hankel_lq(const Eigen::MatrixBase<DU>& us, const Eigen::MatrixBase<DY>& ys, int i) {
    const Eigen::Index m = us.cols(), l = ys.cols();
    const Eigen::Index j = us.rows() - 2 * i + 1;
    const Eigen::Index mi = m * i, li = l * i, r = 2 * (mi + li);
    Eigen::MatrixXd ht(j, r);  // the block Hankel matrix, transposed
    for (Eigen::Index t = 0; t < j; ++t) {
        for (Eigen::Index k = 0; k < i; ++k) {
            ht.block(t, k * m, 1, m) = us.row(t + i + k);
            ht.block(t, mi + k * m, 1, m) = us.row(t + k);
            ht.block(t, 2 * mi + k * l, 1, l) = ys.row(t + k);
            ht.block(t, 2 * mi + li + k * l, 1, l) = ys.row(t + i + k);
        }
    }
    ht /= std::sqrt(static_cast<double>(j));
    Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(ht);  // in place: the Hankel matrix can be large
    return qr.matrixQR().topRows(r).template triangularView<Eigen::Upper>().toDenseMatrix().transpose();
}

// The SVD of the projection weighted as asked (not automatic), from L.
template <class DL>
projection weighted_projection(const Eigen::MatrixBase<DL>& lower, Eigen::Index m, Eigen::Index l, int i,
                               subspace_weighting weighting, double rcond) {
    const Eigen::Index mi = m * i, li = l * i;
    const Eigen::Index p1 = mi, p2 = mi + li, p3 = li;
    const Eigen::MatrixXd l32 = lower.block(p1 + p2, p1, p3, p2);
    Eigen::MatrixXd o, unweight;
    if (weighting == subspace_weighting::none) {
        // Oblique projection of Yf along Uf on Wp: L32 L22^+ [L21 L22].
        // L22^+ by a complete orthogonal decomposition: the same minimum-norm
        // solve as through its SVD, at a tenth of the cost.
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod22(lower.block(p1, p1, p2, p2));
        if (rcond > 0.0) cod22.setThreshold(rcond);
        const Eigen::MatrixXd coeff = cod22.solve(l32.transpose()).transpose();  // L32 L22^+
        o = coeff * lower.block(p1, 0, p2, p1 + p2);
    } else {
        o = l32;  // Yf projected on the complement of Uf, restricted to the past
        if (weighting == subspace_weighting::cva) {
            // [L32 L33] F' = Yf P / sqrt(j): its SVD U S V' gives (Yf P Yf' / j)^(1/2) = U S U'.
            const Eigen::MatrixXd f = lower.block(p1 + p2, p1, p3, p2 + p3);
            Eigen::JacobiSVD<Eigen::MatrixXd> sf(f, Eigen::ComputeThinU);
            const Eigen::VectorXd& sv = sf.singularValues();
            if (sv(p3 - 1) > 1e-8 * sv(0)) {
                o = sf.matrixU() * sv.cwiseInverse().asDiagonal() * sf.matrixU().transpose() * l32;
                unweight = sf.matrixU() * sv.asDiagonal() * sf.matrixU().transpose();
            }
        }
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(o, Eigen::ComputeThinU);
    return {svd.matrixU(), svd.singularValues(), unweight};
}

// One weighting from L to a scaled model (A, C from the shift structure;
// B, D, x0 by least squares on the simulated output) and its mean squared
// simulation error on the scaled data.
template <int Nx, int Nu, int Ny>
struct scaled_candidate {
    matrix<double, Nx, Nx> a;
    matrix<double, Ny, Nx> c;
    bd_x0_estimate<Nx, Nu, Ny> e;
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
        r.e = estimate_bd_x0<Nx, Nu, Ny>(r.a, r.c, us.topRows(r.fitted_samples), ys.topRows(r.fitted_samples),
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
