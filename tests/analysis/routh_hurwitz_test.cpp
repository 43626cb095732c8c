// Routh-Hurwitz and Jury against textbook examples with known root counts
// and against the numeric roots (companion-matrix eigenvalues).
#include <catch2/catch.hpp>

#include <sloop/analysis/jury.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>

#include <Eigen/Eigenvalues>

#include <vector>

using namespace sloop;

namespace {

struct counts {
    int rhp = 0, on_axis = 0, inside = 0;
};

// Roots of a polynomial (highest first) from its companion matrix.
template <std::size_t M>
counts numeric_counts(const std::array<double, M>& c) {
    const int n = static_cast<int>(M) - 1;
    Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
    for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
    for (int i = 0; i < n; ++i) comp(i, n - 1) = -c[M - 1 - static_cast<std::size_t>(i)] / c[0];
    const Eigen::VectorXcd r = comp.eigenvalues();
    counts k;
    for (int i = 0; i < n; ++i) {
        const double scale = std::max(1.0, std::abs(r(i)));
        if (r(i).real() > 1e-7 * scale) ++k.rhp;
        else if (std::abs(r(i).real()) <= 1e-7 * scale) ++k.on_axis;
        if (std::abs(r(i)) < 1.0 - 1e-9) ++k.inside;
    }
    return k;
}

// Coefficients of prod (s - r_i), highest first.
template <std::size_t M>
std::array<double, M> from_roots(const std::vector<std::complex<double>>& roots) {
    std::vector<std::complex<double>> c{1.0};
    for (auto r : roots) {
        std::vector<std::complex<double>> d(c.size() + 1, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            d[i] += c[i];
            d[i + 1] -= r * c[i];
        }
        c = d;
    }
    std::array<double, M> out{};
    for (std::size_t i = 0; i < M; ++i) out[i] = c[i].real();
    return out;
}

}  // namespace

TEST_CASE("Routh-Hurwitz: zero in the first column (epsilon method)", "[routh]") {
    // Ogata / Nise: s^5 + 2s^4 + 2s^3 + 4s^2 + 11s + 10, two roots in the RHP.
    const std::array<double, 6> p{1, 2, 2, 4, 11, 10};
    const auto r = routh_hurwitz(p);
    CHECK(r.epsilon_used);
    CHECK(r.rhp == 2);
    CHECK(r.on_axis == 0);
    CHECK(numeric_counts(p).rhp == 2);
}

TEST_CASE("Routh-Hurwitz: row of zeros (auxiliary polynomial)", "[routh]") {
    // Nise, ex. 6.5: s^5 + 7s^4 + 6s^3 + 42s^2 + 8s + 56 = (s + 7)(s^2 + 2)(s^2 + 4):
    // four roots on the axis, none in the RHP.
    const std::array<double, 6> p{1, 7, 6, 42, 8, 56};
    const auto r = routh_hurwitz(p);
    CHECK(r.auxiliary_used);
    CHECK(r.rhp == 0);
    CHECK(r.on_axis == 4);
    CHECK_FALSE(r.stable);
    // s^4 + 1: zero row at once, roots at 45 degrees: 2 RHP, 0 on axis.
    const auto q = routh_hurwitz(std::array<double, 5>{1, 0, 0, 0, 1});
    CHECK(q.rhp == 2);
    CHECK(q.on_axis == 0);
    // (s^2 + 1)(s - 1)(s + 2): aux row and one RHP root.
    const auto pr = from_roots<5>({{0, 1}, {0, -1}, {1, 0}, {-2, 0}});
    const auto rr = routh_hurwitz(pr);
    CHECK(rr.rhp == 1);
    CHECK(rr.on_axis == 2);
}

TEST_CASE("Routh-Hurwitz: negative leading coefficient, roots at zero, degree drop", "[routh]") {
    const auto a = routh_hurwitz(std::array<double, 4>{-1, -6, -11, -6});  // -(s+1)(s+2)(s+3)
    CHECK(a.stable);
    const auto b = routh_hurwitz(std::array<double, 4>{1, 1, 0, 0});  // s^2 (s + 1)
    CHECK(b.on_axis == 2);
    CHECK(b.rhp == 0);
    CHECK_FALSE(b.stable);
    const auto c = routh_hurwitz(std::array<double, 4>{0, 1, 3, 2});  // leading zero dropped
    CHECK(c.degree == 2);
    CHECK(c.stable);
    // Table entries of s^3 + 2s^2 + 3s + 4 (hand computed): row s^1 = (2*3 - 4)/2 = 1.
    const auto d = routh_hurwitz(std::array<double, 4>{1, 2, 3, 4});
    CHECK(d.table[2][0] == Approx(1.0));
    CHECK(d.table[3][0] == Approx(4.0));
    CHECK(d.stable);
}

TEST_CASE("Routh-Hurwitz agrees with numeric roots on polynomials built from roots", "[routh]") {
    using c = std::complex<double>;
    const std::vector<std::vector<c>> sets = {
        {{-1, 0}, {-2, 3}, {-2, -3}, {-0.5, 0}, {-7, 0}},
        {{0.3, 0}, {-2, 3}, {-2, -3}, {-0.5, 0}, {-7, 0}},
        {{-1, 0}, {0.2, 5}, {0.2, -5}, {-4, 0}, {3, 0}},
        {{-1e3, 0}, {-2, 0}, {-9e4, 0}, {-50, 400}, {-50, -400}},
        {{1, 1}, {1, -1}, {2, 2}, {2, -2}, {-1, 0}},
    };
    for (const auto& s : sets) {
        const auto p = from_roots<6>(s);
        const auto r = routh_hurwitz(p);
        const auto n = numeric_counts(p);
        CHECK(r.rhp == n.rhp);
        CHECK(r.on_axis == n.on_axis);
        CHECK(r.stable == (n.rhp == 0 && n.on_axis == 0));
    }
}

TEST_CASE("Jury agrees with numeric roots", "[jury]") {
    using c = std::complex<double>;
    const std::vector<std::vector<c>> sets = {
        {{0.5, 0}, {-0.3, 0.4}, {-0.3, -0.4}, {0.99, 0}},
        {{0.5, 0}, {-0.3, 0.4}, {-0.3, -0.4}, {1.01, 0}},
        {{0.9, 0.43}, {0.9, -0.43}, {0.0, 0}, {-0.2, 0}},
        {{0.999999, 0}, {0.1, 0}, {0.2, 0.1}, {0.2, -0.1}},
    };
    for (const auto& s : sets) {
        const auto p = from_roots<5>(s);
        bool inside = true;
        for (auto z : s) inside = inside && std::abs(z) < 1.0;
        CHECK(jury(p).stable == inside);
        CHECK((numeric_counts(p).inside == 4) == jury(p).stable);
    }
    CHECK_FALSE(jury(std::array<double, 3>{1, 0, 1}).stable);  // roots +-j on the circle
}
