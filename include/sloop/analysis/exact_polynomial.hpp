#pragma once
// Exact arithmetic for the analysis layer's counting questions: a small
// arbitrary-precision integer, polynomials over it, Sturm sequences, root
// counts in the half-planes and isolation of positive real roots.
//
// Every finite double is an integer times a power of two, so a polynomial
// with double coefficients is, after one common power-of-two scaling, a
// polynomial with integer coefficients: the counts computed here are exact
// for the coefficients as given (whatever rounding produced them). Not a
// simulation kernel: it allocates, and the functions are not templates, so
// a translation unit compiles them once whatever the loop sizes.

#include <sloop/analysis/big_int.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sloop::detail::exact {

// Polynomials over big_int, lowest degree first, no high zero coefficients
// (the zero polynomial is empty).
using big_poly = std::vector<big_int>;

inline void trim_poly(big_poly& p) {
    while (!p.empty() && p.back().is_zero()) p.pop_back();
}
[[nodiscard]] inline int poly_degree(const big_poly& p) { return static_cast<int>(p.size()) - 1; }

// The exact integers k_i = x_i 2^-e (one common e) of finite doubles x_i.
[[nodiscard]] inline std::vector<big_int> scaled_integers(const double* x, int count) {
    std::vector<std::int64_t> mant(static_cast<std::size_t>(count), 0);
    std::vector<int> expo(static_cast<std::size_t>(count), 0);
    int emin = 0;
    bool any = false;
    for (int k = 0; k < count; ++k) {
        if (!std::isfinite(x[k])) throw std::invalid_argument("exact polynomial: a coefficient is not finite");
        if (x[k] == 0.0) continue;
        int e = 0;
        const double f = std::frexp(x[k], &e);  // |f| in [0.5, 1), exact for subnormals too
        std::int64_t m = static_cast<std::int64_t>(std::ldexp(f, 53));
        e -= 53;
        // the smallest integers: small integer coefficients stay small
        const int tz = std::countr_zero(static_cast<std::uint64_t>(m < 0 ? -m : m));
        m /= std::int64_t(1) << tz;
        e += tz;
        mant[static_cast<std::size_t>(k)] = m;
        expo[static_cast<std::size_t>(k)] = e;
        emin = any ? std::min(emin, e) : e;
        any = true;
    }
    std::vector<big_int> out(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (mant[i] != 0) out[i] = big_int(mant[i]).shifted_left(static_cast<std::size_t>(expo[i] - emin));
    }
    return out;
}

// Divides by the positive gcd of the coefficients (signs and roots unchanged).
inline void make_primitive(big_poly& p) {
    trim_poly(p);
    if (p.empty()) return;
    big_int g;
    for (const auto& c : p) {
        if (c.is_zero()) continue;
        g = g.is_zero() ? c.abs() : gcd(g, c);
        if (g.is_one_magnitude()) return;
    }
    big_int q, r;
    for (auto& c : p) {
        big_int::divmod(c, g, q, r);
        c = std::move(q);
    }
}

[[nodiscard]] inline big_poly derivative(const big_poly& p) {
    big_poly d;
    for (std::size_t k = 1; k < p.size(); ++k) d.push_back(p[k] * big_int(static_cast<std::int64_t>(k)));
    trim_poly(d);
    return d;
}

// Pseudo-division: lc(b)^(deg a - deg b + 1) a = quotient b + remainder,
// deg remainder < deg b, all with integer coefficients (deg b >= 0).
struct pseudo_division {
    big_poly quotient, remainder;
};

[[nodiscard]] inline pseudo_division pseudo_divide(big_poly a, const big_poly& b) {
    pseudo_division out;
    trim_poly(a);
    const int db = poly_degree(b);
    const big_int& lb = b.back();
    int da = poly_degree(a);
    if (da >= db) out.quotient.assign(static_cast<std::size_t>(da - db + 1), big_int{});
    for (int step = da - db; step >= 0; --step, --da) {
        // a <- lb a - a_da x^step b: the x^da term cancels
        const big_int top = da > poly_degree(a) ? big_int{} : a[static_cast<std::size_t>(da)];
        for (auto& c : a) c = c * lb;
        for (auto& c : out.quotient) c = c * lb;
        if (!top.is_zero()) {
            for (int k = 0; k <= db; ++k) {
                auto& c = a[static_cast<std::size_t>(k + step)];
                c = c - top * b[static_cast<std::size_t>(k)];
            }
            out.quotient[static_cast<std::size_t>(step)] = top;
        }
        if (static_cast<int>(a.size()) > da) a.resize(static_cast<std::size_t>(da));
        trim_poly(a);
    }
    trim_poly(a);
    trim_poly(out.quotient);
    out.remainder = std::move(a);
    return out;
}

[[nodiscard]] inline big_poly pseudo_remainder(big_poly a, const big_poly& b) {
    return pseudo_divide(std::move(a), b).remainder;
}

// |x|^k, k >= 0
[[nodiscard]] inline big_int power(const big_int& x, int k) {
    big_int r(1), b = x.abs();
    for (; k > 0; k >>= 1) {
        if (k & 1) r = r * b;
        if (k > 1) b = b * b;
    }
    return r;
}

// a / d for a d known to divide a
[[nodiscard]] inline big_int exact_quotient(const big_int& a, const big_int& d) {
    big_int q, r;
    big_int::divmod(a, d, q, r);
    if (!r.is_zero()) throw std::logic_error("exact polynomial: a subresultant division was not exact (internal error)");
    return q;
}

// A generalized Sturm sequence f0, f1, f_{k+1} = -c_k rem(f_{k-1}, f_k) with
// c_k > 0; it ends at the gcd of f0 and f1 (up to a constant). f1 may be zero
// (the sequence is then f0 alone). The pseudo-remainders are divided by the
// subresultant factors g h^delta (Collins; Cohen, A Course in Computational
// Algebraic Number Theory, algorithm 3.3.1), which keeps the integers as
// small as the subresultants without a gcd per step. Only magnitudes enter
// the divisors, so the signs can be set for Sturm's rule.
[[nodiscard]] inline std::vector<big_poly> sturm_sequence(big_poly f0, big_poly f1) {
    make_primitive(f0);
    make_primitive(f1);
    std::vector<big_poly> s;
    s.push_back(std::move(f0));
    if (f1.empty()) return s;
    s.push_back(std::move(f1));
    big_int g(1), h(1);
    for (;;) {
        const big_poly& a = s[s.size() - 2];
        const big_poly& b = s.back();
        if (poly_degree(b) == 0) break;
        const int delta = poly_degree(a) - poly_degree(b);
        big_poly r = pseudo_remainder(a, b);
        if (r.empty()) break;
        // prem = lc(b)^(delta+1) rem: the multiplier's sign must not flip the remainder
        const bool negate = !(b.back().sign() < 0 && (delta + 1) % 2 == 1);
        const big_int divisor = g * power(h, delta);
        for (auto& c : r) {
            c = exact_quotient(c, divisor);
            if (negate) c = -c;
        }
        g = b.back().abs();
        // h <- h^(1 - delta) g^delta
        h = delta == 1 ? g : exact_quotient(power(g, delta), power(h, delta - 1));
        s.push_back(std::move(r));
    }
    return s;
}

[[nodiscard]] inline int sign_at_infinity(const big_poly& p, bool positive) {
    if (p.empty()) return 0;
    const int s = p.back().sign();
    return (positive || poly_degree(p) % 2 == 0) ? s : -s;
}

// Sign of p(m 2^t), m > 0.
[[nodiscard]] inline int sign_at(const big_poly& p, const big_int& m, long t) {
    if (p.empty()) return 0;
    const int d = poly_degree(p);
    if (t >= 0) {
        const big_int x = m.shifted_left(static_cast<std::size_t>(t));
        big_int acc = p.back();
        for (int k = d - 1; k >= 0; --k) acc = acc * x + p[static_cast<std::size_t>(k)];
        return acc.sign();
    }
    // 2^(-t d) p(m 2^t) = sum p_k m^k 2^(-t (d - k)), by Horner
    const auto e = static_cast<std::size_t>(-t);
    big_int acc = p.back();
    for (int k = d - 1; k >= 0; --k)
        acc = acc * m + p[static_cast<std::size_t>(k)].shifted_left(e * static_cast<std::size_t>(d - k));
    return acc.sign();
}

inline int count_changes(const std::vector<int>& signs) {
    int c = 0, last = 0;
    for (int s : signs) {
        if (s == 0) continue;
        if (last != 0 && s != last) ++c;
        last = s;
    }
    return c;
}

[[nodiscard]] inline int changes_at_infinity(const std::vector<big_poly>& seq, bool positive) {
    std::vector<int> s;
    for (const auto& p : seq) s.push_back(sign_at_infinity(p, positive));
    return count_changes(s);
}

[[nodiscard]] inline int changes_at(const std::vector<big_poly>& seq, const big_int& m, long t) {
    std::vector<int> s;
    for (const auto& p : seq) s.push_back(sign_at(p, m, t));
    return count_changes(s);
}

[[nodiscard]] inline int changes_at_zero(const std::vector<big_poly>& seq) {
    std::vector<int> s;
    for (const auto& p : seq) s.push_back(p.empty() ? 0 : p[0].sign());
    return count_changes(s);
}

// A degree gap in a remainder sequence: a Routh table meets a zero first
// entry in a non-zero row there (the epsilon case).
[[nodiscard]] inline bool has_degree_gap(const std::vector<big_poly>& seq) {
    for (std::size_t i = 1; i < seq.size(); ++i)
        if (poly_degree(seq[i]) < poly_degree(seq[i - 1]) - 1) return true;
    return false;
}

// Real roots of p counted with multiplicity, and the degrees of the chain
// g1 = p, g2 = gcd(g1, g1'), ... (each > 0) that the count walks through.
struct real_root_tally {
    int real_roots = 0;
    std::vector<int> chain_degrees;
    bool degree_gap = false;
};

[[nodiscard]] inline real_root_tally real_roots_with_multiplicity(big_poly g) {
    real_root_tally t;
    make_primitive(g);
    while (poly_degree(g) > 0) {
        t.chain_degrees.push_back(poly_degree(g));
        auto seq = sturm_sequence(g, derivative(g));
        t.degree_gap = t.degree_gap || has_degree_gap(seq);
        // distinct real roots of g (Sturm's theorem holds for a non-square-free g too)
        t.real_roots += changes_at_infinity(seq, false) - changes_at_infinity(seq, true);
        g = std::move(seq.back());  // gcd(g, g'): the roots of multiplicity >= 2, once less
    }
    return t;
}

// Root counts of a real polynomial c[0] s^n + ... + c[n] (c[0] != 0), exact
// for the doubles given: in the open right half-plane and on the imaginary
// axis, both with multiplicity.
struct half_plane_counts {
    int rhp = 0;
    int on_axis = 0;
    // Degrees (in s) of the auxiliary polynomials a Routh table meets: the
    // factor of roots symmetric about the origin, then gcds with derivatives.
    std::vector<int> auxiliary_degrees;
    // The table has a zero first entry in a non-zero row (a degree gap of
    // the remainder sequence).
    bool degree_gap = false;
};

[[nodiscard]] inline half_plane_counts exact_half_plane_counts(const double* c, int n) {
    half_plane_counts out;
    if (n < 0 || c[0] == 0.0) throw std::invalid_argument("exact_half_plane_counts: a leading coefficient is needed");
    // roots at s = 0
    int zeros = 0;
    while (n > 0 && c[n] == 0.0) {
        --n;
        ++zeros;
    }
    out.on_axis = zeros;
    if (n == 0) return out;
    const std::vector<big_int> k = scaled_integers(c, n + 1);
    // p(j w) = R(w) + j I(w): the coefficient of s^m (index n - m) goes to w^m times j^m.
    big_poly re(static_cast<std::size_t>(n + 1)), im(static_cast<std::size_t>(n + 1));
    for (int m = 0; m <= n; ++m) {
        const big_int& v = k[static_cast<std::size_t>(n - m)];
        const bool minus = (m / 2) % 2 == 1;
        (m % 2 == 0 ? re : im)[static_cast<std::size_t>(m)] = minus ? -v : v;
    }
    trim_poly(re);
    trim_poly(im);
    const bool odd = n % 2 == 1;
    // f0 has degree n: I for odd n, R for even n.
    const auto seq = odd ? sturm_sequence(im, re) : sturm_sequence(re, im);
    out.degree_gap = has_degree_gap(seq);
    const int index = changes_at_infinity(seq, false) - changes_at_infinity(seq, true);
    const big_poly& g = seq.back();  // gcd(R, I): the roots s with -s also a root
    const int dg = poly_degree(g);
    const int m = n - dg;  // roots of the rest, none on the axis
    // The argument of p(j w) turns by pi (left - right) over the real line;
    // by Sturm it is the Cauchy index of R/I (odd n) or -I/R (even n).
    const int left_minus_right = odd ? index : -index;
    if ((m - left_minus_right) % 2 != 0 || left_minus_right > m || -left_minus_right > m)
        throw std::logic_error("exact_half_plane_counts: inconsistent Cauchy index (internal error)");
    out.rhp = (m - left_minus_right) / 2;
    if (dg > 0) {
        // g(w) is even; its real roots are the axis roots of p, the others
        // come in pairs s, -s, one of each pair in the right half-plane.
        const real_root_tally t = real_roots_with_multiplicity(g);
        out.on_axis += t.real_roots;
        out.rhp += (dg - t.real_roots) / 2;
        out.auxiliary_degrees = t.chain_degrees;
        out.degree_gap = out.degree_gap || t.degree_gap;
    }
    return out;
}

// The positive real roots of q (distinct, each to about 2^-62 relative), by
// exact Sturm bisection: none is missed, however the roots are scaled.
[[nodiscard]] inline std::vector<long double> positive_real_roots(big_poly q) {
    std::vector<long double> roots;
    trim_poly(q);
    std::size_t low = 0;
    while (low < q.size() && q[low].is_zero()) ++low;  // roots at 0 are not positive
    q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(low));
    if (poly_degree(q) < 1) return roots;
    {
        // Square-free part: at a multiple root every member of the Sturm
        // sequence vanishes, and a bisection point may land on one.
        const auto first = sturm_sequence(q, derivative(q));
        if (poly_degree(first.back()) > 0) {
            q = pseudo_divide(q, first.back()).quotient;
            make_primitive(q);
        }
    }
    const auto seq = sturm_sequence(q, derivative(q));
    const int total = changes_at_zero(seq) - changes_at_infinity(seq, true);
    if (total <= 0) return roots;
    // Cauchy bounds from bit lengths: every positive root lies in (2^-lo, 2^hi).
    const int d = poly_degree(q);
    long lmax_top = 0, lmax_bottom = 0;
    for (int k = 0; k < d; ++k) lmax_top = std::max(lmax_top, static_cast<long>(q[static_cast<std::size_t>(k)].bit_length()));
    for (int k = 1; k <= d; ++k)
        lmax_bottom = std::max(lmax_bottom, static_cast<long>(q[static_cast<std::size_t>(k)].bit_length()));
    const long hi = std::max(0L, lmax_top - static_cast<long>(q.back().bit_length()) + 1) + 1;
    const long lo = -(std::max(0L, lmax_bottom - static_cast<long>(q.front().bit_length()) + 1) + 1);
    const big_int one(1);
    auto v_pow2 = [&](long e) { return changes_at(seq, one, e); };
    // Linear phase on (ma 2^t, mb 2^t] holding `count` distinct roots.
    auto linear = [&](auto&& self, big_int ma, big_int mb, long t, int count, int depth) -> void {
        if (count <= 0) return;
        big_int mid = ma + mb;  // midpoint at scale 2^(t-1)
        ma = ma.shifted_left(1);
        mb = mb.shifted_left(1);
        --t;
        // Stop when the bracket is 2^-62 of its position: a double resolves no more.
        const bool narrow = ma.bit_length() >= 64 + (mb - ma).bit_length();
        if (count == 1 && narrow) {
            long e = 0;
            const long double m = mid.approx(e);
            roots.push_back(std::ldexp(m, static_cast<int>(e + t)));
            return;
        }
        if (depth > 400) {
            // distinct roots closer than 2^-300 relative: one stands for all
            long e = 0;
            const long double m = mid.approx(e);
            roots.push_back(std::ldexp(m, static_cast<int>(e + t)));
            return;
        }
        const int va = changes_at(seq, ma, t), vm = changes_at(seq, mid, t);
        const int left = va - vm;
        self(self, ma, mid, t, left, depth + 1);
        self(self, mid, mb, t, count - left, depth + 1);
    };
    auto geometric = [&](auto&& self, long a, long b, int count) -> void {
        if (count <= 0) return;
        if (b - a >= 2) {
            const long m = a + (b - a) / 2;
            const int left = v_pow2(a) - v_pow2(m);
            self(self, a, m, left);
            self(self, m, b, count - left);
            return;
        }
        linear(linear, big_int(1), big_int(2), a, count, 0);
    };
    geometric(geometric, lo, hi, v_pow2(lo) - v_pow2(hi));
    std::sort(roots.begin(), roots.end());
    return roots;
}

// The Schur-Cohn-Jury recursion in exact integers on c[0] z^n + ... + c[n]
// (c[0] != 0): true when every root lies strictly inside the unit circle.
// The k-th reflection coefficient (last / lead of the k-th reduced
// polynomial) goes to reflection[k], rounded, up to the step that decides.
// In double the recursion divides by 1 - k^2, which loses every digit for a
// root close to the circle; here only the coefficients' own rounding counts.
[[nodiscard]] inline bool exact_schur_cohn(const double* c, int n, double* reflection) {
    big_poly a;  // highest first here
    {
        const std::vector<big_int> k = scaled_integers(c, n + 1);
        a.assign(k.begin(), k.end());
    }
    auto ratio = [](const big_int& x, const big_int& y) {
        long ex = 0, ey = 0;
        const long double mx = x.approx(ex), my = y.approx(ey);
        const long double r = std::ldexp(mx / my, static_cast<int>(std::clamp(ex - ey, -20000L, 20000L)));
        return static_cast<double>(x.sign() * y.sign() < 0 ? -r : r);
    };
    for (int step = 0, m = n; m > 0; ++step, --m) {
        const big_int& lead = a[0];
        const big_int& last = a[static_cast<std::size_t>(m)];
        if (lead.is_zero()) return false;
        reflection[step] = last.is_zero() ? 0.0 : ratio(last, lead);
        // |last| < |lead| exactly
        if ((last.abs() - lead.abs()).sign() >= 0) return false;
        // lead a_i - last a_(m-i), i < m: the reduced polynomial times lead
        big_poly b(static_cast<std::size_t>(m));
        for (int i = 0; i < m; ++i)
            b[static_cast<std::size_t>(i)] = lead * a[static_cast<std::size_t>(i)] - last * a[static_cast<std::size_t>(m - i)];
        make_primitive(b);  // works on any order: content only
        b.resize(static_cast<std::size_t>(m));
        a = std::move(b);
    }
    return true;
}

}  // namespace sloop::detail::exact
