#pragma once
// dual<T, N>: a forward-mode automatic-differentiation scalar, a value and a
// fixed-size gradient with respect to N seeded inputs, no heap. Any kernel
// written generically over its scalar yields exact gradients when run on it;
// Eigen sees it through NumTraits, so matrices of dual work.

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <limits>
#include <ostream>

namespace sloop {

template <class T, int N>
class dual {
    static_assert(N > 0, "dual<T, N>: the number of partial derivatives N must be positive");

public:
    using value_type = T;
    static constexpr int size = N;

    constexpr dual() = default;
    // Implicit, so that constants and double parameters mix with dual ones.
    constexpr dual(T v) : v_(v) {}  // NOLINT(google-explicit-constructor)
    constexpr dual(T v, const std::array<T, N>& g) : v_(v), g_(g) {}

    // The i-th independent variable at value v: its gradient is the unit vector e_i.
    [[nodiscard]] static constexpr dual variable(T v, int i) {
        dual d(v);
        d.g_[static_cast<std::size_t>(i)] = T(1);
        return d;
    }

    [[nodiscard]] constexpr T value() const { return v_; }
    [[nodiscard]] constexpr const std::array<T, N>& gradient() const { return g_; }
    [[nodiscard]] constexpr T derivative(int i) const { return g_[static_cast<std::size_t>(i)]; }

    // ---- compound assignment ---------------------------------------------
    constexpr dual& operator+=(const dual& b) {
        v_ += b.v_;
        for (int i = 0; i < N; ++i) g_[i] += b.g_[i];
        return *this;
    }
    constexpr dual& operator-=(const dual& b) {
        v_ -= b.v_;
        for (int i = 0; i < N; ++i) g_[i] -= b.g_[i];
        return *this;
    }
    constexpr dual& operator*=(const dual& b) {
        for (int i = 0; i < N; ++i) g_[i] = g_[i] * b.v_ + v_ * b.g_[i];
        v_ *= b.v_;
        return *this;
    }
    constexpr dual& operator/=(const dual& b) {
        v_ /= b.v_;
        for (int i = 0; i < N; ++i) g_[i] = (g_[i] - v_ * b.g_[i]) / b.v_;
        return *this;
    }
    constexpr dual& operator+=(T b) { v_ += b; return *this; }
    constexpr dual& operator-=(T b) { v_ -= b; return *this; }
    constexpr dual& operator*=(T b) {
        v_ *= b;
        for (auto& gi : g_) gi *= b;
        return *this;
    }
    constexpr dual& operator/=(T b) {
        v_ /= b;
        for (auto& gi : g_) gi /= b;
        return *this;
    }

    // ---- arithmetic (hidden friends: found by ADL, convert int/double) -----
    friend constexpr dual operator+(const dual& a) { return a; }
    friend constexpr dual operator-(const dual& a) {
        dual r;
        r.v_ = -a.v_;
        for (int i = 0; i < N; ++i) r.g_[i] = -a.g_[i];
        return r;
    }
    friend constexpr dual operator+(dual a, const dual& b) { return a += b; }
    friend constexpr dual operator-(dual a, const dual& b) { return a -= b; }
    friend constexpr dual operator*(dual a, const dual& b) { return a *= b; }
    friend constexpr dual operator/(dual a, const dual& b) { return a /= b; }
    friend constexpr dual operator+(dual a, T b) { return a += b; }
    friend constexpr dual operator-(dual a, T b) { return a -= b; }
    friend constexpr dual operator*(dual a, T b) { return a *= b; }
    friend constexpr dual operator/(dual a, T b) { return a /= b; }
    friend constexpr dual operator+(T a, dual b) { return b += a; }
    friend constexpr dual operator-(T a, const dual& b) { return dual(a) -= b; }
    friend constexpr dual operator*(T a, dual b) { return b *= a; }
    friend constexpr dual operator/(T a, const dual& b) {
        dual r;
        r.v_ = a / b.v_;
        const T k = -r.v_ / b.v_;
        for (int i = 0; i < N; ++i) r.g_[i] = k * b.g_[i];
        return r;
    }

    // ---- comparisons act on the value only ----------------------------------
    friend constexpr bool operator==(const dual& a, const dual& b) { return a.v_ == b.v_; }
    friend constexpr bool operator!=(const dual& a, const dual& b) { return a.v_ != b.v_; }
    friend constexpr bool operator<(const dual& a, const dual& b) { return a.v_ < b.v_; }
    friend constexpr bool operator<=(const dual& a, const dual& b) { return a.v_ <= b.v_; }
    friend constexpr bool operator>(const dual& a, const dual& b) { return a.v_ > b.v_; }
    friend constexpr bool operator>=(const dual& a, const dual& b) { return a.v_ >= b.v_; }
    friend constexpr bool operator==(const dual& a, T b) { return a.v_ == b; }
    friend constexpr bool operator!=(const dual& a, T b) { return a.v_ != b; }
    friend constexpr bool operator<(const dual& a, T b) { return a.v_ < b; }
    friend constexpr bool operator<=(const dual& a, T b) { return a.v_ <= b; }
    friend constexpr bool operator>(const dual& a, T b) { return a.v_ > b; }
    friend constexpr bool operator>=(const dual& a, T b) { return a.v_ >= b; }
    friend constexpr bool operator==(T a, const dual& b) { return a == b.v_; }
    friend constexpr bool operator!=(T a, const dual& b) { return a != b.v_; }
    friend constexpr bool operator<(T a, const dual& b) { return a < b.v_; }
    friend constexpr bool operator<=(T a, const dual& b) { return a <= b.v_; }
    friend constexpr bool operator>(T a, const dual& b) { return a > b.v_; }
    friend constexpr bool operator>=(T a, const dual& b) { return a >= b.v_; }

    // ---- std-like math, found by ADL (write `using std::sqrt; sqrt(x)`) -------
    // chain(a, f(a), f'(a)): the value f(a) with gradient f'(a) * grad(a).
    friend constexpr dual chain(const dual& a, T fa, T dfa) {
        dual r;
        r.v_ = fa;
        for (int i = 0; i < N; ++i) r.g_[i] = dfa * a.g_[i];
        return r;
    }
    friend dual abs(const dual& a) { return a.v_ < T(0) ? -a : a; }
    friend dual fabs(const dual& a) { return abs(a); }
    friend dual sqrt(const dual& a) {
        using std::sqrt;
        const T s = sqrt(a.v_);
        return chain(a, s, T(0.5) / s);
    }
    friend dual cbrt(const dual& a) {
        using std::cbrt;
        const T c = cbrt(a.v_);
        return chain(a, c, T(1) / (T(3) * c * c));
    }
    friend dual exp(const dual& a) {
        using std::exp;
        const T e = exp(a.v_);
        return chain(a, e, e);
    }
    friend dual expm1(const dual& a) {
        using std::exp;
        using std::expm1;
        return chain(a, expm1(a.v_), exp(a.v_));
    }
    friend dual log(const dual& a) {
        using std::log;
        return chain(a, log(a.v_), T(1) / a.v_);
    }
    friend dual log10(const dual& a) {
        using std::log;
        using std::log10;
        return chain(a, log10(a.v_), T(1) / (a.v_ * log(T(10))));
    }
    friend dual log1p(const dual& a) {
        using std::log1p;
        return chain(a, log1p(a.v_), T(1) / (T(1) + a.v_));
    }
    friend dual sin(const dual& a) {
        using std::cos;
        using std::sin;
        return chain(a, sin(a.v_), cos(a.v_));
    }
    friend dual cos(const dual& a) {
        using std::cos;
        using std::sin;
        return chain(a, cos(a.v_), -sin(a.v_));
    }
    friend dual tan(const dual& a) {
        using std::tan;
        const T t = tan(a.v_);
        return chain(a, t, T(1) + t * t);
    }
    friend dual asin(const dual& a) {
        using std::asin;
        using std::sqrt;
        return chain(a, asin(a.v_), T(1) / sqrt(T(1) - a.v_ * a.v_));
    }
    friend dual acos(const dual& a) {
        using std::acos;
        using std::sqrt;
        return chain(a, acos(a.v_), -T(1) / sqrt(T(1) - a.v_ * a.v_));
    }
    friend dual atan(const dual& a) {
        using std::atan;
        return chain(a, atan(a.v_), T(1) / (T(1) + a.v_ * a.v_));
    }
    friend dual atan2(const dual& y, const dual& x) {
        using std::atan2;
        const T d = x.v_ * x.v_ + y.v_ * y.v_;
        dual r;
        r.v_ = atan2(y.v_, x.v_);
        for (int i = 0; i < N; ++i) r.g_[i] = (x.v_ * y.g_[i] - y.v_ * x.g_[i]) / d;
        return r;
    }
    friend dual sinh(const dual& a) {
        using std::cosh;
        using std::sinh;
        return chain(a, sinh(a.v_), cosh(a.v_));
    }
    friend dual cosh(const dual& a) {
        using std::cosh;
        using std::sinh;
        return chain(a, cosh(a.v_), sinh(a.v_));
    }
    friend dual tanh(const dual& a) {
        using std::tanh;
        const T t = tanh(a.v_);
        return chain(a, t, T(1) - t * t);
    }
    friend dual pow(const dual& a, T p) {
        using std::pow;
        const T ap = pow(a.v_, p);
        // p * a^(p-1) written without dividing by a, which may be zero.
        return chain(a, ap, p == T(0) ? T(0) : p * pow(a.v_, p - T(1)));
    }
    friend dual pow(T a, const dual& p) {
        using std::log;
        using std::pow;
        const T ap = pow(a, p.v_);
        return chain(p, ap, a == T(0) ? T(0) : ap * log(a));
    }
    friend dual pow(const dual& a, const dual& p) {
        using std::log;
        using std::pow;
        const T ap = pow(a.v_, p.v_);
        const T da = p.v_ == T(0) ? T(0) : p.v_ * pow(a.v_, p.v_ - T(1));
        const T dp = a.v_ > T(0) ? ap * log(a.v_) : T(0);
        dual r;
        r.v_ = ap;
        for (int i = 0; i < N; ++i) r.g_[i] = da * a.g_[i] + dp * p.g_[i];
        return r;
    }
    friend dual hypot(const dual& a, const dual& b) { return sqrt(a * a + b * b); }
    // Piecewise-constant functions: zero gradient almost everywhere.
    friend dual floor(const dual& a) {
        using std::floor;
        return dual(floor(a.v_));
    }
    friend dual ceil(const dual& a) {
        using std::ceil;
        return dual(ceil(a.v_));
    }
    friend dual round(const dual& a) {
        using std::round;
        return dual(round(a.v_));
    }
    friend const dual& min(const dual& a, const dual& b) { return b.v_ < a.v_ ? b : a; }
    friend const dual& max(const dual& a, const dual& b) { return a.v_ < b.v_ ? b : a; }
    friend dual fmin(const dual& a, const dual& b) { return b.v_ < a.v_ || a.v_ != a.v_ ? b : a; }
    friend dual fmax(const dual& a, const dual& b) { return a.v_ < b.v_ || a.v_ != a.v_ ? b : a; }
    friend bool isfinite(const dual& a) {
        using std::isfinite;
        return isfinite(a.v_);
    }
    friend bool isnan(const dual& a) {
        using std::isnan;
        return isnan(a.v_);
    }
    friend bool isinf(const dual& a) {
        using std::isinf;
        return isinf(a.v_);
    }
    // Eigen's squaredNorm and friends on real scalars.
    friend dual abs2(const dual& a) { return a * a; }

    friend std::ostream& operator<<(std::ostream& os, const dual& a) {
        os << a.v_ << " [";
        for (int i = 0; i < N; ++i) os << (i ? ", " : "") << a.g_[i];
        return os << ']';
    }

private:
    T v_ = T(0);
    std::array<T, N> g_{};
};

// x as a vector of independent variables: element i carries gradient e_i.
template <class Derived>
[[nodiscard]] auto seed(const Eigen::MatrixBase<Derived>& x) {
    using T = typename Derived::Scalar;
    constexpr int n = Derived::SizeAtCompileTime;
    static_assert(n != Eigen::Dynamic && Derived::ColsAtCompileTime == 1,
                  "seed(x): x must be a fixed-size column vector");
    Eigen::Matrix<dual<T, n>, n, 1> d;
    for (int i = 0; i < n; ++i) d(i) = dual<T, n>::variable(x(i), i);
    return d;
}

// The gradient of a dual as an Eigen vector.
template <class T, int N>
[[nodiscard]] Eigen::Matrix<T, N, 1> gradient_of(const dual<T, N>& d) {
    Eigen::Matrix<T, N, 1> g;
    for (int i = 0; i < N; ++i) g(i) = d.derivative(i);
    return g;
}

}  // namespace sloop

// Limits of the underlying scalar, so that generic code asking for
// numeric_limits<S>::infinity() (saturation defaults) gets a dual back.
template <class T, int N>
class std::numeric_limits<sloop::dual<T, N>> : public std::numeric_limits<T> {
public:
    static constexpr sloop::dual<T, N> min() noexcept { return std::numeric_limits<T>::min(); }
    static constexpr sloop::dual<T, N> max() noexcept { return std::numeric_limits<T>::max(); }
    static constexpr sloop::dual<T, N> lowest() noexcept { return std::numeric_limits<T>::lowest(); }
    static constexpr sloop::dual<T, N> epsilon() noexcept { return std::numeric_limits<T>::epsilon(); }
    static constexpr sloop::dual<T, N> infinity() noexcept { return std::numeric_limits<T>::infinity(); }
    static constexpr sloop::dual<T, N> quiet_NaN() noexcept { return std::numeric_limits<T>::quiet_NaN(); }
};

namespace Eigen {

template <class T, int N>
struct NumTraits<sloop::dual<T, N>> : NumTraits<T> {
    using Real = sloop::dual<T, N>;
    using NonInteger = sloop::dual<T, N>;
    using Nested = sloop::dual<T, N>;
    using Literal = T;
    enum {
        IsComplex = 0,
        IsInteger = 0,
        IsSigned = 1,
        RequireInitialization = 1,
        ReadCost = (N + 1) * NumTraits<T>::ReadCost,
        AddCost = (N + 1) * NumTraits<T>::AddCost,
        MulCost = (2 * N + 1) * NumTraits<T>::MulCost
    };
    static inline Real epsilon() { return NumTraits<T>::epsilon(); }
    static inline Real dummy_precision() { return NumTraits<T>::dummy_precision(); }
    static inline Real highest() { return NumTraits<T>::highest(); }
    static inline Real lowest() { return NumTraits<T>::lowest(); }
    static inline Real infinity() { return NumTraits<T>::infinity(); }
    static inline Real quiet_NaN() { return NumTraits<T>::quiet_NaN(); }
    static inline int digits10() { return NumTraits<T>::digits10(); }
};

// Mixed dual x plain products and sums (a dual matrix times a double one).
template <class T, int N, class Op>
struct ScalarBinaryOpTraits<sloop::dual<T, N>, T, Op> {
    using ReturnType = sloop::dual<T, N>;
};
template <class T, int N, class Op>
struct ScalarBinaryOpTraits<T, sloop::dual<T, N>, Op> {
    using ReturnType = sloop::dual<T, N>;
};

}  // namespace Eigen
