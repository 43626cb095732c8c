#pragma once
// A small arbitrary-precision signed integer for the exact counts of the
// analysis layer (analysis/exact_polynomial.hpp): magnitudes of up to 256
// bits live inline, larger ones on the heap. Not a kernel type: it is used
// only where rounding would change a verdict.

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

// Limbs of a magnitude: up to 256 bits held inline (no allocation for the
// small integers most tables need), a heap vector beyond.
class limb_vector {
public:
    using limb = std::uint32_t;
    limb_vector() = default;
    limb_vector(std::size_t n, limb v) { assign(n, v); }
    [[nodiscard]] std::size_t size() const { return n_; }
    [[nodiscard]] bool empty() const { return n_ == 0; }
    [[nodiscard]] limb& operator[](std::size_t k) { return heap_ ? big_[k] : small_[k]; }
    [[nodiscard]] const limb& operator[](std::size_t k) const { return heap_ ? big_[k] : small_[k]; }
    [[nodiscard]] limb back() const { return (*this)[n_ - 1]; }
    void resize(std::size_t m, limb v = 0) {
        if (!heap_ && m > inline_limbs) {
            big_.assign(small_.begin(), small_.begin() + static_cast<std::ptrdiff_t>(n_));
            heap_ = true;
        }
        if (heap_) {
            big_.resize(m, v);
        } else {
            for (std::size_t k = n_; k < m; ++k) small_[k] = v;
        }
        n_ = m;
    }
    void assign(std::size_t m, limb v) {
        n_ = 0;
        if (heap_) big_.clear();
        resize(m, v);
    }
    void push_back(limb v) { resize(n_ + 1, v); }
    void pop_back() {
        --n_;
        if (heap_) big_.pop_back();
    }

private:
    static constexpr std::size_t inline_limbs = 8;
    std::array<limb, inline_limbs> small_{};
    std::vector<limb> big_;
    std::size_t n_ = 0;
    bool heap_ = false;
};

// Sign and magnitude, magnitude in base 2^32 limbs, least significant first,
// without high zero limbs (zero is the empty magnitude).
class big_int {
public:
    using limb = std::uint32_t;
    using wide = std::uint64_t;

    big_int() = default;
    explicit big_int(std::int64_t v) {
        neg_ = v < 0;
        // magnitude of v without overflow at INT64_MIN
        wide m = neg_ ? wide(0) - static_cast<wide>(v) : static_cast<wide>(v);
        while (m != 0) {
            mag_.push_back(static_cast<limb>(m));
            m >>= 32;
        }
    }

    [[nodiscard]] bool is_zero() const { return mag_.empty(); }
    [[nodiscard]] int sign() const { return mag_.empty() ? 0 : (neg_ ? -1 : 1); }
    [[nodiscard]] std::size_t bit_length() const {
        if (mag_.empty()) return 0;
        return 32 * (mag_.size() - 1) + static_cast<std::size_t>(std::bit_width(mag_.back()));
    }
    [[nodiscard]] std::size_t limbs() const { return mag_.size(); }

    [[nodiscard]] big_int operator-() const {
        big_int r = *this;
        if (!r.is_zero()) r.neg_ = !r.neg_;
        return r;
    }
    [[nodiscard]] big_int abs() const {
        big_int r = *this;
        r.neg_ = false;
        return r;
    }

    friend big_int operator+(const big_int& a, const big_int& b) { return add_signed(a, b, false); }
    friend big_int operator-(const big_int& a, const big_int& b) { return add_signed(a, b, true); }
    friend big_int operator*(const big_int& a, const big_int& b) {
        big_int r;
        if (a.is_zero() || b.is_zero()) return r;
        r.mag_ = mul_mag(a.mag_, b.mag_);
        r.neg_ = a.neg_ != b.neg_;
        return r;
    }

    // this * 2^bits, bits >= 0
    [[nodiscard]] big_int shifted_left(std::size_t bits) const {
        big_int r;
        if (is_zero()) return r;
        const std::size_t whole = bits / 32, part = bits % 32;
        r.mag_.assign(whole, 0);
        limb carry = 0;
        for (std::size_t k = 0; k < mag_.size(); ++k) {
            const limb v = mag_[k];
            if (part == 0) {
                r.mag_.push_back(v);
            } else {
                r.mag_.push_back(static_cast<limb>((v << part) | carry));
                carry = static_cast<limb>(v >> (32 - part));
            }
        }
        if (carry != 0) r.mag_.push_back(carry);
        r.neg_ = neg_;
        return r;
    }

    // Truncated division: a = q b + r with |r| < |b|, r of the sign of a.
    static void divmod(const big_int& a, const big_int& b, big_int& q, big_int& r) {
        if (b.is_zero()) throw std::domain_error("big_int: division by zero");
        q = big_int{};
        r = big_int{};
        if (cmp_mag(a.mag_, b.mag_) < 0) {
            r = a;
            return;
        }
        divmod_mag(a.mag_, b.mag_, q.mag_, r.mag_);
        q.neg_ = !q.mag_.empty() && (a.neg_ != b.neg_);
        r.neg_ = !r.mag_.empty() && a.neg_;
    }

    // Non-negative greatest common divisor (Euclid).
    friend big_int gcd(big_int a, big_int b) {
        a.neg_ = false;
        b.neg_ = false;
        big_int q, r;
        while (!b.is_zero()) {
            divmod(a, b, q, r);
            a = std::move(b);
            b = std::move(r);
            b.neg_ = false;
        }
        return a;
    }

    [[nodiscard]] bool is_one_magnitude() const { return mag_.size() == 1 && mag_[0] == 1; }

    // |this| ~ m * 2^e with m in [0.5, 1) (0 for zero); the top 64 bits are kept.
    [[nodiscard]] long double approx(long& e) const {
        if (is_zero()) {
            e = 0;
            return 0.0L;
        }
        const std::size_t bl = bit_length();
        // top 64 bits (or all of them)
        const std::size_t drop = bl > 64 ? bl - 64 : 0;
        wide top = 0;
        for (std::size_t k = bl; k-- > drop;) {
            const limb v = mag_[k / 32];
            top = (top << 1) | ((v >> (k % 32)) & 1u);
        }
        e = static_cast<long>(bl);
        return std::ldexp(static_cast<long double>(top), -static_cast<int>(bl - drop));
    }

private:
    limb_vector mag_;
    bool neg_ = false;

    static int cmp_mag(const limb_vector& a, const limb_vector& b) {
        if (a.size() != b.size()) return a.size() < b.size() ? -1 : 1;
        for (std::size_t k = a.size(); k-- > 0;)
            if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
        return 0;
    }
    static void trim(limb_vector& m) {
        while (!m.empty() && m.back() == 0) m.pop_back();
    }
    static limb_vector add_mag(const limb_vector& a, const limb_vector& b) {
        const limb_vector& l = a.size() >= b.size() ? a : b;
        const limb_vector& s = a.size() >= b.size() ? b : a;
        limb_vector r(l.size() + 1, 0);
        wide carry = 0;
        for (std::size_t k = 0; k < l.size(); ++k) {
            const wide t = wide(l[k]) + (k < s.size() ? wide(s[k]) : 0) + carry;
            r[k] = static_cast<limb>(t);
            carry = t >> 32;
        }
        r[l.size()] = static_cast<limb>(carry);
        trim(r);
        return r;
    }
    // a - b for |a| >= |b|
    static limb_vector sub_mag(const limb_vector& a, const limb_vector& b) {
        limb_vector r(a.size(), 0);
        wide borrow = 0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            const wide sub = (k < b.size() ? wide(b[k]) : 0) + borrow;
            const wide av = a[k];
            r[k] = static_cast<limb>(av - sub);
            borrow = av < sub ? 1 : 0;
        }
        trim(r);
        return r;
    }
    static limb_vector mul_mag(const limb_vector& a, const limb_vector& b) {
        limb_vector r(a.size() + b.size(), 0);
        for (std::size_t i = 0; i < a.size(); ++i) {
            wide carry = 0;
            const wide ai = a[i];
            for (std::size_t j = 0; j < b.size(); ++j) {
                const wide t = ai * b[j] + r[i + j] + carry;  // < 2^64: (2^32-1)^2 + 2 (2^32-1)
                r[i + j] = static_cast<limb>(t);
                carry = t >> 32;
            }
            std::size_t k = i + b.size();
            while (carry != 0) {
                const wide t = wide(r[k]) + carry;
                r[k] = static_cast<limb>(t);
                carry = t >> 32;
                ++k;
            }
        }
        trim(r);
        return r;
    }
    static big_int add_signed(const big_int& a, const big_int& b, bool negate_b) {
        const bool bn = negate_b ? !b.neg_ : b.neg_;
        big_int r;
        if (b.is_zero()) return a;
        if (a.is_zero()) {
            r = b;
            r.neg_ = bn;
            return r;
        }
        if (a.neg_ == bn) {
            r.mag_ = add_mag(a.mag_, b.mag_);
            r.neg_ = a.neg_;
            return r;
        }
        const int c = cmp_mag(a.mag_, b.mag_);
        if (c == 0) return r;
        if (c > 0) {
            r.mag_ = sub_mag(a.mag_, b.mag_);
            r.neg_ = a.neg_;
        } else {
            r.mag_ = sub_mag(b.mag_, a.mag_);
            r.neg_ = bn;
        }
        return r;
    }
    // Long division of magnitudes, |u| >= |v| > 0 (Knuth's algorithm D, base 2^32).
    static void divmod_mag(const limb_vector& u, const limb_vector& v, limb_vector& q,
                           limb_vector& r) {
        const std::size_t n = v.size(), m = u.size() - n;
        q.assign(m + 1, 0);
        if (n == 1) {
            wide rem = 0;
            for (std::size_t k = u.size(); k-- > 0;) {
                const wide cur = (rem << 32) | u[k];
                q[k] = static_cast<limb>(cur / v[0]);
                rem = cur % v[0];
            }
            r.assign(1, static_cast<limb>(rem));
            trim(q);
            trim(r);
            return;
        }
        // Normalize so that the divisor's top limb has its high bit set:
        // then each estimated quotient limb is at most 2 too large.
        const int s = std::countl_zero(v.back());
        limb_vector vn(n, 0), un(u.size() + 1, 0);
        for (std::size_t k = n; k-- > 0;)
            vn[k] = static_cast<limb>((wide(v[k]) << s) | (s != 0 && k > 0 ? wide(v[k - 1]) >> (32 - s) : 0));
        un[u.size()] = s != 0 ? static_cast<limb>(wide(u.back()) >> (32 - s)) : 0;
        for (std::size_t k = u.size(); k-- > 0;)
            un[k] = static_cast<limb>((wide(u[k]) << s) | (s != 0 && k > 0 ? wide(u[k - 1]) >> (32 - s) : 0));
        const wide base = wide(1) << 32;
        for (std::size_t j = m + 1; j-- > 0;) {
            const wide num = (wide(un[j + n]) << 32) | un[j + n - 1];
            wide qhat = num / vn[n - 1];
            wide rhat = num % vn[n - 1];
            while (qhat >= base || qhat * vn[n - 2] > ((rhat << 32) | un[j + n - 2])) {
                --qhat;
                rhat += vn[n - 1];
                if (rhat >= base) break;
            }
            // un[j .. j+n] -= qhat * vn
            wide mul_carry = 0;
            wide borrow = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const wide p = qhat * vn[i] + mul_carry;
                mul_carry = p >> 32;
                const wide sub = (p & 0xffffffffu) + borrow;
                const wide cur = un[i + j];
                un[i + j] = static_cast<limb>(cur - sub);
                borrow = cur < sub ? 1 : 0;
            }
            const wide sub = mul_carry + borrow;
            const wide cur = un[j + n];
            un[j + n] = static_cast<limb>(cur - sub);
            if (cur < sub) {
                // qhat was one too large: add the divisor back
                --qhat;
                wide carry = 0;
                for (std::size_t i = 0; i < n; ++i) {
                    const wide t = wide(un[i + j]) + vn[i] + carry;
                    un[i + j] = static_cast<limb>(t);
                    carry = t >> 32;
                }
                un[j + n] = static_cast<limb>(wide(un[j + n]) + carry);
            }
            q[j] = static_cast<limb>(qhat);
        }
        r.assign(n, 0);
        for (std::size_t k = 0; k < n; ++k)
            r[k] = static_cast<limb>((wide(un[k]) >> s) | (s != 0 ? (wide(un[k + 1]) << (32 - s)) & 0xffffffffu : 0));
        trim(q);
        trim(r);
    }
};

}  // namespace sloop::detail::exact
