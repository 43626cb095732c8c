#pragma once
// Eigenvalues for the analysis layer through one shared Eigen solver (a
// dynamic-size matrix with a fixed maximum, so no heap), and monic
// polynomials from their roots. Every analysis header asks this one place:
// one EigenSolver instantiation per translation unit whatever the loop
// sizes (each instantiation costs seconds of compile time), instead of one
// per size.

#include <sloop/core/balance.hpp>
#include <sloop/core/types.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

namespace sloop::detail {

// The shared solver takes matrices up to 16 x 16 (a larger closed loop gets
// a solver of its own size; plant_transfer needs the plant to fit): its
// EigenSolver is 11 KB on the stack, where 32 would take 43 KB (tune calls
// it per evaluation, perhaps in a thread with a small stack).
inline constexpr int shared_eigen_capacity = 16;
using shared_eigen_matrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, shared_eigen_capacity, shared_eigen_capacity>;

// Power-of-two balancing of a shared matrix (core/balance.hpp): exact, so
// the eigenvalues are untouched and the small ones of a stiff matrix keep
// their digits. Returns the scaling d: m becomes diag(d)^-1 m diag(d). Not
// a template: compiled once.
inline Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, shared_eigen_capacity, 1> balance_shared(
    shared_eigen_matrix& m) {
    return balance_matrix(m);
}

// Reduces a to upper Hessenberg form by Householder reflections from both
// sides, one column at a time (a similarity: the eigenvalues are kept).
// Below the subdiagonal a is left zero.
inline void hessenberg_in_place(shared_eigen_matrix& a) {
    const Eigen::Index n = a.rows();
    std::array<double, shared_eigen_capacity> v{};
    for (Eigen::Index k = 0; k + 2 < n; ++k) {
        // the reflection that maps a(k+1:n, k) onto a multiple of e1
        double amax = 0.0;
        for (Eigen::Index i = k + 1; i < n; ++i) amax = std::max(amax, std::abs(a(i, k)));
        if (amax == 0.0) continue;
        double tail2 = 0.0;  // below the subdiagonal
        for (Eigen::Index i = k + 1; i < n; ++i) {
            v[static_cast<std::size_t>(i)] = a(i, k) / amax;
            if (i > k + 1) tail2 += v[static_cast<std::size_t>(i)] * v[static_cast<std::size_t>(i)];
        }
        if (tail2 == 0.0) continue;  // already Hessenberg in this column
        const double x0 = v[static_cast<std::size_t>(k + 1)];
        const double norm2 = tail2 + x0 * x0;
        const double alpha = x0 >= 0.0 ? -std::sqrt(norm2) : std::sqrt(norm2);
        v[static_cast<std::size_t>(k + 1)] = x0 - alpha;  // no cancellation: opposite signs
        const double vv = tail2 + v[static_cast<std::size_t>(k + 1)] * v[static_cast<std::size_t>(k + 1)];
        const double beta = 2.0 / vv;  // H = I - beta v v^T
        // from the left: rows k+1..n-1, columns k..n-1
        for (Eigen::Index j = k; j < n; ++j) {
            double d = 0.0;
            for (Eigen::Index i = k + 1; i < n; ++i) d += v[static_cast<std::size_t>(i)] * a(i, j);
            d *= beta;
            for (Eigen::Index i = k + 1; i < n; ++i) a(i, j) -= d * v[static_cast<std::size_t>(i)];
        }
        // from the right: every row, columns k+1..n-1
        for (Eigen::Index i = 0; i < n; ++i) {
            double d = 0.0;
            for (Eigen::Index j = k + 1; j < n; ++j) d += a(i, j) * v[static_cast<std::size_t>(j)];
            d *= beta;
            for (Eigen::Index j = k + 1; j < n; ++j) a(i, j) -= d * v[static_cast<std::size_t>(j)];
        }
        // the column is alpha e1 up to rounding: store it exactly so
        a(k + 1, k) = alpha * amax;
        for (Eigen::Index i = k + 2; i < n; ++i) a(i, k) = 0.0;
    }
}

// Eigenvalues of a (balanced here) into out[0..n). Instantiated once per
// translation unit whatever the loop sizes, and only in one that calls it
// (the defaulted template parameter: an inline non-template would build
// Eigen's solver in every file that includes this header).
//
// The steps are those of Eigen's EigenSolver without eigenvectors (scale by
// the largest entry, Hessenberg form, Eigen's Francis QR to the real Schur
// form, the eigenvalues of its 1x1 and 2x2 blocks), but the Hessenberg
// reduction is the plain unblocked Householder loop below: Eigen's blocked
// one and the orthogonal factor it builds, which a values-only solve never
// reads, were half of what a program calling this took to compile.
template <class = void>
void shared_eigenvalues(shared_eigen_matrix a, std::complex<double>* out, const char* who) {
    if (!a.allFinite()) throw std::domain_error(std::string(who) + ": the matrix has a non-finite entry");
    const Eigen::Index n = a.rows();
    if (n == 0) return;
    (void)balance_shared(a);
    const double scale = a.cwiseAbs().maxCoeff();
    if (scale < std::numeric_limits<double>::min()) {  // the zero matrix
        for (Eigen::Index i = 0; i < n; ++i) out[i] = 0.0;
        return;
    }
    a /= scale;
    hessenberg_in_place(a);
    Eigen::RealSchur<shared_eigen_matrix> rs(n);
    rs.computeFromHessenberg(a, a, false);
    if (rs.info() != Eigen::Success) throw std::runtime_error(std::string(who) + ": eigenvalues did not converge");
    const shared_eigen_matrix& t = rs.matrixT();
    for (Eigen::Index i = 0; i < n;) {
        if (i == n - 1 || t(i + 1, i) == 0.0) {
            out[i] = scale * t(i, i);
            ++i;
            continue;
        }
        // a standardized 2x2 block [a b; c d]: (a + d) / 2 +- sqrt(p^2 + b c)
        // with p = (a - d) / 2, formed scaled so that nothing overflows
        const double p = 0.5 * (t(i, i) - t(i + 1, i + 1));
        const double m = std::max({std::abs(p), std::abs(t(i + 1, i)), std::abs(t(i, i + 1))});
        const double pm = p / m, cm = t(i + 1, i) / m, bm = t(i, i + 1) / m;
        const double z = m * std::sqrt(std::abs(pm * pm + cm * bm));
        const double re = t(i + 1, i + 1) + p;
        out[i] = std::complex<double>(scale * re, scale * z);
        out[i + 1] = std::complex<double>(scale * re, -scale * z);
        i += 2;
    }
}

// Eigenvalues of the leading n x n block of a, balanced first.
template <int N>
[[nodiscard]] std::array<std::complex<double>, static_cast<std::size_t>(N)> balanced_eigenvalues(const matrix<double, N, N>& a,
                                                                                                int n, const char* who) {
    if (n < 0 || n > N) throw std::invalid_argument(std::string(who) + ": active size out of range");
    std::array<std::complex<double>, static_cast<std::size_t>(N)> out{};
    if constexpr (N <= shared_eigen_capacity) {
        shared_eigenvalues(a.topLeftCorner(n, n), out.data(), who);
    } else {
        // larger than the shared solver holds: a solver of this size
        matrix<double, N, N> b = matrix<double, N, N>::Zero();
        b.topLeftCorner(n, n) = a.topLeftCorner(n, n);
        if (!b.allFinite()) throw std::domain_error(std::string(who) + ": the matrix has a non-finite entry");
        balance_in_place<double, N>(b);
        using dm = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
        const Eigen::EigenSolver<dm> es(dm(b.topLeftCorner(n, n)), false);
        if (es.info() != Eigen::Success) throw std::runtime_error(std::string(who) + ": eigenvalues did not converge");
        for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = es.eigenvalues()(i);
    }
    return out;
}

// prod (s - r_i) highest first into out[0..n] (out[0] = 1), real arithmetic:
// real roots as (s - r), each pair r, conj(r) as (s^2 - 2 Re r s + |r|^2).
// Factors are multiplied from the smallest root up; with every root in the
// left half-plane all terms of a coefficient share one sign, so each
// coefficient keeps its relative accuracy however the roots are spread
// (the Faddeev-LeVerrier traces lose the small coefficients of a stiff matrix).
inline void monic_from_roots(const std::complex<double>* r, int n, double* out) {
    struct factor {
        double b, c;  // s + b (quadratic: false) or s^2 + b s + c
        bool quadratic;
        double size;
    };
    std::array<factor, 64> f{};
    if (n > 64) throw std::invalid_argument("monic_from_roots: at most 64 roots");
    int nf = 0;
    std::array<bool, 64> used{};
    for (int i = 0; i < n; ++i) {
        if (used[static_cast<std::size_t>(i)]) continue;
        used[static_cast<std::size_t>(i)] = true;
        const std::complex<double> z = r[i];
        if (z.imag() == 0.0) {
            f[static_cast<std::size_t>(nf++)] = {-z.real(), 0.0, false, std::abs(z.real())};
            continue;
        }
        // its conjugate partner: Eigen lists it next; search in case it does not
        int j = -1;
        for (int k = i + 1; k < n && j < 0; ++k)
            if (!used[static_cast<std::size_t>(k)] && r[k] == std::conj(z)) j = k;
        for (int k = i + 1; k < n && j < 0; ++k)
            if (!used[static_cast<std::size_t>(k)] && r[k].imag() * z.imag() < 0.0) j = k;
        if (j < 0) throw std::domain_error("monic_from_roots: a complex root without its conjugate");
        used[static_cast<std::size_t>(j)] = true;
        const double re = 0.5 * (z.real() + r[j].real()), im = 0.5 * (std::abs(z.imag()) + std::abs(r[j].imag()));
        f[static_cast<std::size_t>(nf++)] = {-2.0 * re, re * re + im * im, true, std::hypot(re, im)};
    }
    std::sort(f.begin(), f.begin() + nf, [](const factor& x, const factor& y) { return x.size < y.size; });
    // highest first: (s + b) q has coefficients q[i] + b q[i-1], (s^2 + b s + c) q
    // has q[i] + b q[i-1] + c q[i-2]; updated from the top so the old values are read
    std::array<double, 65> q{};
    q[0] = 1.0;
    int deg = 0;
    auto at = [&](int i) { return i >= 0 && i <= deg ? q[static_cast<std::size_t>(i)] : 0.0; };
    for (int k = 0; k < nf; ++k) {
        const factor& g = f[static_cast<std::size_t>(k)];
        const int top = deg + (g.quadratic ? 2 : 1);
        for (int i = top; i >= 0; --i)
            q[static_cast<std::size_t>(i)] = at(i) + g.b * at(i - 1) + (g.quadratic ? g.c * at(i - 2) : 0.0);
        deg = top;
    }
    for (int i = 0; i <= n; ++i) out[i] = q[static_cast<std::size_t>(i)];
}


using shared_eigen_vector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, shared_eigen_capacity, 1>;
using shared_eigen_row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, shared_eigen_capacity>;

// The numerator of c (sI - a)^-1 b + d times det(sI - a), highest first into
// num[0..deg] with its degree deg returned (num[0] its leading coefficient;
// all zero when no path leads from input to output): d prod (s - z) with the
// zeros z = eig(a - b c / d) when d != 0, else m prod (s - z) with m = c
// a^(r-1) b the first Markov parameter clear of its rounding (relative degree
// r) and the n - r zeros the eigenvalues of the zero dynamics a - b c a^r / m
// on the null space of c, c a, ..., c a^(r-1). From zeros and gain every
// coefficient keeps its relative accuracy where the Faddeev-LeVerrier traces
// cancel on a stiff plant. a should be balanced (b, c transformed with it).
template <class = void>
int transfer_numerator(const shared_eigen_matrix& a, const shared_eigen_vector& b, const shared_eigen_row& c,
                              double d, double* num) {
    const auto n = a.rows();
    std::array<std::complex<double>, shared_eigen_capacity> z{};
    for (Eigen::Index k = 0; k <= n; ++k) num[k] = 0.0;
    if (d != 0.0) {
        shared_eigenvalues(a - b * c / d, z.data(), "plant_transfer (zeros)");
        monic_from_roots(z.data(), static_cast<int>(n), num);
        for (Eigen::Index k = 0; k <= n; ++k) num[k] *= d;
        return static_cast<int>(n);
    }
    // relative degree: the first Markov parameter above its own rounding,
    // bounded by the same products in absolute values
    constexpr double u = std::numeric_limits<double>::epsilon() / 2;
    shared_eigen_vector v = b, av = b.cwiseAbs();
    const shared_eigen_matrix aa = a.cwiseAbs();
    const shared_eigen_row ac = c.cwiseAbs();
    int r = 0;
    double gain = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
        const double m = c.dot(v);
        const double bound = 4.0 * double(k + 2) * double(n) * u * ac.dot(av);
        if (std::abs(m) > bound) {
            r = static_cast<int>(k) + 1;
            gain = m;
            break;
        }
        v = (a * v).eval();
        av = (aa * av).eval();
    }
    if (r == 0) return 0;  // no path from input to output: numerator 0
    num[0] = gain;
    const int nz = static_cast<int>(n) - r;
    if (nz == 0) return 0;
    // O = [c; c a; ...; c a^(r-1)], rows normalized (only their null space matters)
    shared_eigen_matrix o(r, n);
    shared_eigen_row row = c;
    for (int k = 0; k < r; ++k) {
        const double s = row.cwiseAbs().maxCoeff();
        o.row(k) = row / (s > 0.0 ? s : 1.0);
        row = (row * a).eval();
    }
    const shared_eigen_matrix zd = a - b * row / gain;  // row is now c a^r
    // Gauss-Jordan with complete pivoting: pivot columns P, free columns F;
    // null vectors x_F = e_f, x_P = -R e_f. Unlike an orthogonal basis this
    // keeps the balanced scaling of a, so small zeros keep their digits.
    std::array<int, shared_eigen_capacity> piv{};
    std::array<bool, shared_eigen_capacity> is_piv{};
    for (int k = 0; k < r; ++k) {
        int bi = k, bj = -1;
        double best = -1.0;
        for (int i = k; i < r; ++i)
            for (Eigen::Index j = 0; j < n; ++j)
                if (!is_piv[static_cast<std::size_t>(j)] && std::abs(o(i, j)) > best) {
                    best = std::abs(o(i, j));
                    bi = i;
                    bj = static_cast<int>(j);
                }
        if (!(best > 0.0)) throw std::domain_error("plant_transfer: the output rows are dependent (internal error)");
        o.row(k).swap(o.row(bi));
        o.row(k) /= o(k, bj);
        for (int i = 0; i < r; ++i)
            if (i != k) o.row(i) -= o(i, bj) * o.row(k);
        piv[static_cast<std::size_t>(k)] = bj;
        is_piv[static_cast<std::size_t>(bj)] = true;
    }
    std::array<int, shared_eigen_capacity> fre{};
    int nf = 0;
    for (Eigen::Index j = 0; j < n; ++j)
        if (!is_piv[static_cast<std::size_t>(j)]) fre[static_cast<std::size_t>(nf++)] = static_cast<int>(j);
    shared_eigen_matrix restricted(nz, nz);
    for (int i = 0; i < nz; ++i)
        for (int j = 0; j < nz; ++j) {
            const int fi = fre[static_cast<std::size_t>(i)], fj = fre[static_cast<std::size_t>(j)];
            double v2 = zd(fi, fj);
            for (int k = 0; k < r; ++k) v2 -= zd(fi, piv[static_cast<std::size_t>(k)]) * o(k, fj);
            restricted(i, j) = v2;
        }
    shared_eigenvalues(restricted, z.data(), "plant_transfer (zeros)");
    monic_from_roots(z.data(), nz, num);
    for (int k = 0; k <= nz; ++k) num[k] *= gain;
    return nz;
}

}  // namespace sloop::detail
