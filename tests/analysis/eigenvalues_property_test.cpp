// The shared eigen-solver of the analysis layer (its own Hessenberg
// reduction, then Eigen's Francis QR) on seeded random matrices: normal,
// stiff (graded over 14 decades, as the paper's closed loop), badly scaled
// (a diagonal similarity over 16 decades) and with repeated eigenvalues.
// Checked without trusting any eigen-solver: each returned value has a
// backward error (the smallest singular value of A - lambda I, relative to
// the norm of A) at rounding level, conjugate pairs are exact, and the sum
// of the values is the trace; then, as a second method, the values match
// Eigen's own EigenSolver one to one.

#include <sloop/analysis/eigenvalues.hpp>

#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

namespace analysis_eigenvalues_property_test {  // the names of this file stay its own in a unity build

using sloop::detail::shared_eigen_matrix;
using cmat = Eigen::MatrixXcd;

enum class kind { normal, stiff, badly_scaled, repeated };

shared_eigen_matrix random_matrix(std::mt19937_64& rng, int n, kind k) {
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    shared_eigen_matrix a(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) a(i, j) = g(rng);
    if (k == kind::stiff) {
        // a companion-like graded matrix: row i scaled by 10^(2i), as the
        // states of a stiff plant (position, velocity, ...) are
        for (int i = 0; i < n; ++i) a.row(i) *= std::pow(10.0, 14.0 * i / std::max(1, n - 1));
    } else if (k == kind::badly_scaled) {
        for (int i = 0; i < n; ++i) {
            const double d = std::pow(10.0, 16.0 * u(rng) - 8.0);
            a.row(i) /= d;
            a.col(i) *= d;
        }
    } else if (k == kind::repeated) {
        // S J S^-1 with a Jordan block of size 2 and a repeated real value
        shared_eigen_matrix j = shared_eigen_matrix::Zero(n, n);
        for (int i = 0; i < n; ++i) j(i, i) = -1.0 - (i / 2);
        for (int i = 0; i + 1 < n; i += 2) j(i, i + 1) = 1.0;
        const shared_eigen_matrix s = a + 3.0 * shared_eigen_matrix::Identity(n, n);
        a = s * j * s.inverse();
    }
    return a;
}

double smallest_singular_value(const shared_eigen_matrix& a, std::complex<double> z) {
    const int n = static_cast<int>(a.rows());
    cmat m = a.cast<std::complex<double>>();
    for (int i = 0; i < n; ++i) m(i, i) -= z;
    const Eigen::JacobiSVD<cmat> svd(m);
    return svd.singularValues()(n - 1);
}

TEST_CASE("shared eigenvalues: backward error, conjugate pairs, trace, and Eigen's values", "[analysis][eigen]") {
    std::mt19937_64 rng(20261218);
    const kind kinds[] = {kind::normal, kind::stiff, kind::badly_scaled, kind::repeated};
    const char* names[] = {"normal", "stiff", "badly scaled", "repeated"};
    double worst_backward[4] = {0, 0, 0, 0};
    for (int ki = 0; ki < 4; ++ki) {
        for (int trial = 0; trial < 150; ++trial) {
            const int n = 1 + trial % 10;
            const shared_eigen_matrix a = random_matrix(rng, n, kinds[ki]);
            std::vector<std::complex<double>> got(static_cast<std::size_t>(n));
            sloop::detail::shared_eigenvalues(a, got.data(), "test");
            // the balanced matrix is what the solver's accuracy is relative to
            shared_eigen_matrix b = a;
            (void)sloop::detail::balance_shared(b);
            const double norm = b.cwiseAbs().rowwise().sum().maxCoeff();
            std::complex<double> sum = 0.0;
            for (int i = 0; i < n; ++i) {
                const auto z = got[static_cast<std::size_t>(i)];
                REQUIRE(std::isfinite(z.real()));
                REQUIRE(std::isfinite(z.imag()));
                sum += z;
                // the backward error of z on the balanced matrix (a similarity of a)
                const double be = smallest_singular_value(b, z) / norm;
                worst_backward[ki] = std::max(worst_backward[ki], be);
                INFO(names[ki] << " n = " << n << " trial " << trial << " value " << z);
                CHECK(be <= 1e-13);
                if (z.imag() != 0.0) {
                    // pairs are adjacent and exact conjugates
                    const bool first = i + 1 < n && got[static_cast<std::size_t>(i + 1)] == std::conj(z);
                    const bool second = i > 0 && got[static_cast<std::size_t>(i - 1)] == std::conj(z);
                    CHECK((first || second));
                }
            }
            CHECK(std::abs(sum.imag()) <= 1e-12 * norm * n);
            CHECK(std::abs(sum.real() - b.trace()) <= 1e-12 * norm * n);
            // Eigen's EigenSolver on the same balanced matrix: the same values, one to one
            const Eigen::EigenSolver<shared_eigen_matrix> es(b, false);
            REQUIRE(es.info() == Eigen::Success);
            std::vector<bool> used(static_cast<std::size_t>(n), false);
            for (int i = 0; i < n; ++i) {
                const auto ref = es.eigenvalues()(i);
                int best = -1;
                double dist = 0.0;
                for (int j = 0; j < n; ++j) {
                    if (used[static_cast<std::size_t>(j)]) continue;
                    const double d = std::abs(got[static_cast<std::size_t>(j)] - ref);
                    if (best < 0 || d < dist) best = j, dist = d;
                }
                used[static_cast<std::size_t>(best)] = true;
                // a repeated value (a Jordan block) is sensitive as sqrt(eps)
                const double tol = kinds[ki] == kind::repeated ? 1e-6 * norm : 1e-9 * std::max(std::abs(ref), 1e-6 * norm);
                INFO(names[ki] << " n = " << n << " trial " << trial << " Eigen's " << ref);
                CHECK(dist <= tol);
            }
        }
    }
    for (int ki = 0; ki < 4; ++ki) UNSCOPED_INFO(names[ki] << ": worst backward error " << worst_backward[ki]);
    CHECK(worst_backward[0] <= 1e-13);
}

TEST_CASE("shared eigenvalues: the zero matrix, a 1x1 and a non-finite entry", "[analysis][eigen]") {
    std::complex<double> out[3];
    shared_eigen_matrix z = shared_eigen_matrix::Zero(3, 3);
    sloop::detail::shared_eigenvalues(z, out, "test");
    for (const auto& v : out) CHECK(v == std::complex<double>(0.0));
    shared_eigen_matrix one(1, 1);
    one << -3.5;
    sloop::detail::shared_eigenvalues(one, out, "test");
    CHECK(out[0] == std::complex<double>(-3.5));
    shared_eigen_matrix bad = shared_eigen_matrix::Identity(2, 2);
    bad(0, 1) = std::nan("");
    CHECK_THROWS_WITH(sloop::detail::shared_eigenvalues(bad, out, "who"), "who: the matrix has a non-finite entry");
}

}  // namespace analysis_eigenvalues_property_test
