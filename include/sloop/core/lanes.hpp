#pragma once
// lanes<T, N>: N values of T stepped by one instruction stream, a scalar
// type for running N independent loops (N candidate gain sets, N sampled
// plants) through the same generic kernels as double and dual numbers.
//
// It wraps libstdc++'s std::experimental::simd with the ABI that
// simd_abi::deduce_t picks for N values: one zmm register for 8 doubles
// under AVX-512, two ymm under AVX2, four xmm on plain x86-64. Chosen over
// xsimd because it needs no dependency beyond the compiler, takes any lane
// count on any target, and brings the lane-wise masks and where() that the
// kernels' branches need (docs/parallel.md).
//
// A comparison gives a lane_mask, never a bool: a kernel's branch is
// written select(mask, a, b) and runs lane by lane (types.hpp gives the
// same names for plain scalars, where select is ?:). value_of(lanes) does
// not compile on purpose, so that a branch on one lane's value cannot hide
// in a kernel. Eigen sees lanes through NumTraits, so fixed-size matrices
// of lanes step N state vectors at once.

#include <sloop/core/types.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <experimental/simd>
#include <limits>
#include <ostream>

// Every operation of a lane type is a few instructions on a register: it
// must be inlined wherever it is used. GCC stops inlining small functions
// once a translation unit is large (measured: a program instantiating
// lanes of 4, 8 and 16 ran its 8-lane ISE 1.7 times slower, its operators
// called with their 64-byte operands in memory), so they are forced.
#if defined(__GNUC__) || defined(__clang__)
#define SLOOP_LANE_INLINE __attribute__((always_inline))
#else
#define SLOOP_LANE_INLINE
#endif

namespace sloop {

template <class T, int N>
class lane_mask;

template <class T, int N>
class lanes {
    static_assert(N > 0, "lanes<T, N>: the lane count N must be positive");

public:
    using value_type = T;
    using simd_type = std::experimental::simd<T, std::experimental::simd_abi::deduce_t<T, N>>;
    using mask_type = lane_mask<T, N>;
    static constexpr int lane_count = N;

    SLOOP_LANE_INLINE lanes() : v_(T(0)) {}
    // Implicit, so that constants and plain parameters mix with lanes (one value in every lane).
    SLOOP_LANE_INLINE lanes(T v) : v_(v) {}  // NOLINT(google-explicit-constructor)
    SLOOP_LANE_INLINE explicit lanes(const simd_type& v) : v_(v) {}

    [[nodiscard]] SLOOP_LANE_INLINE static lanes from_array(const std::array<T, static_cast<std::size_t>(N)>& a) {
        lanes r;
        r.v_.copy_from(a.data(), std::experimental::element_aligned);
        return r;
    }
    [[nodiscard]] SLOOP_LANE_INLINE std::array<T, static_cast<std::size_t>(N)> to_array() const {
        std::array<T, static_cast<std::size_t>(N)> a{};
        v_.copy_to(a.data(), std::experimental::element_aligned);
        return a;
    }

    [[nodiscard]] SLOOP_LANE_INLINE T operator[](int i) const { return v_[static_cast<std::size_t>(i)]; }
    SLOOP_LANE_INLINE void set(int i, T x) { v_[static_cast<std::size_t>(i)] = x; }
    [[nodiscard]] SLOOP_LANE_INLINE const simd_type& simd() const { return v_; }

    SLOOP_LANE_INLINE lanes& operator+=(const lanes& b) {
        v_ += b.v_;
        return *this;
    }
    SLOOP_LANE_INLINE lanes& operator-=(const lanes& b) {
        v_ -= b.v_;
        return *this;
    }
    SLOOP_LANE_INLINE lanes& operator*=(const lanes& b) {
        v_ *= b.v_;
        return *this;
    }
    SLOOP_LANE_INLINE lanes& operator/=(const lanes& b) {
        v_ /= b.v_;
        return *this;
    }

    friend SLOOP_LANE_INLINE lanes operator+(const lanes& a) { return a; }
    friend SLOOP_LANE_INLINE lanes operator-(const lanes& a) { return lanes(-a.v_); }
    friend SLOOP_LANE_INLINE lanes operator+(const lanes& a, const lanes& b) { return lanes(a.v_ + b.v_); }
    friend SLOOP_LANE_INLINE lanes operator-(const lanes& a, const lanes& b) { return lanes(a.v_ - b.v_); }
    friend SLOOP_LANE_INLINE lanes operator*(const lanes& a, const lanes& b) { return lanes(a.v_ * b.v_); }
    friend SLOOP_LANE_INLINE lanes operator/(const lanes& a, const lanes& b) { return lanes(a.v_ / b.v_); }

    friend SLOOP_LANE_INLINE mask_type operator==(const lanes& a, const lanes& b) { return mask_type(a.v_ == b.v_); }
    friend SLOOP_LANE_INLINE mask_type operator!=(const lanes& a, const lanes& b) { return mask_type(a.v_ != b.v_); }
    friend SLOOP_LANE_INLINE mask_type operator<(const lanes& a, const lanes& b) { return mask_type(a.v_ < b.v_); }
    friend SLOOP_LANE_INLINE mask_type operator<=(const lanes& a, const lanes& b) { return mask_type(a.v_ <= b.v_); }
    friend SLOOP_LANE_INLINE mask_type operator>(const lanes& a, const lanes& b) { return mask_type(a.v_ > b.v_); }
    friend SLOOP_LANE_INLINE mask_type operator>=(const lanes& a, const lanes& b) { return mask_type(a.v_ >= b.v_); }

    // Lane-wise select: a where m holds, b elsewhere (?: of each lane).
    friend SLOOP_LANE_INLINE lanes select(const mask_type& m, const lanes& a, const lanes& b) {
        simd_type r = b.v_;
        std::experimental::where(m.simd(), r) = a.v_;
        return lanes(r);
    }

    friend SLOOP_LANE_INLINE lanes clamp_to(const lanes& x, const lanes& lower, const lanes& upper) {
        return select(x < lower, lower, select(x > upper, upper, x));
    }

    // acc += inc in the lanes where m holds.
    friend SLOOP_LANE_INLINE void add_where(const mask_type& m, lanes& acc, const lanes& inc) {
        std::experimental::where(m.simd(), acc.v_) += inc.v_;
    }

    friend SLOOP_LANE_INLINE lanes abs(const lanes& a) { return lanes(std::experimental::abs(a.v_)); }
    friend SLOOP_LANE_INLINE lanes sqrt(const lanes& a) { return lanes(std::experimental::sqrt(a.v_)); }
    friend SLOOP_LANE_INLINE lanes exp(const lanes& a) { return lanes(std::experimental::exp(a.v_)); }
    friend SLOOP_LANE_INLINE lanes log(const lanes& a) { return lanes(std::experimental::log(a.v_)); }
    friend SLOOP_LANE_INLINE lanes sin(const lanes& a) { return lanes(std::experimental::sin(a.v_)); }
    friend SLOOP_LANE_INLINE lanes cos(const lanes& a) { return lanes(std::experimental::cos(a.v_)); }
    friend SLOOP_LANE_INLINE lanes tanh(const lanes& a) { return lanes(std::experimental::tanh(a.v_)); }
    friend SLOOP_LANE_INLINE lanes min(const lanes& a, const lanes& b) { return lanes(std::experimental::min(a.v_, b.v_)); }
    friend SLOOP_LANE_INLINE lanes max(const lanes& a, const lanes& b) { return lanes(std::experimental::max(a.v_, b.v_)); }
    // Eigen's squaredNorm and friends on real scalars.
    friend SLOOP_LANE_INLINE lanes abs2(const lanes& a) { return a * a; }

    // Lane-wise finiteness (a kernel's divergence test), and the check of a
    // parameter: every lane finite.
    friend SLOOP_LANE_INLINE mask_type finite_mask(const lanes& a) { return mask_type(std::experimental::isfinite(a.v_)); }
    friend SLOOP_LANE_INLINE bool is_finite(const lanes& a) { return std::experimental::all_of(std::experimental::isfinite(a.v_)); }
    // One lane as a double, for the sentence of an error.
    friend SLOOP_LANE_INLINE double lane_value(const lanes& a, int i) { return static_cast<double>(a[i]); }

    friend std::ostream& operator<<(std::ostream& os, const lanes& a) {
        os << '[';
        for (int i = 0; i < N; ++i) os << (i ? ", " : "") << a[i];
        return os << ']';
    }

private:
    simd_type v_;
};

template <class T, int N>
class lane_mask {
public:
    using simd_mask_type = typename lanes<T, N>::simd_type::mask_type;
    static constexpr int lane_count = N;

    SLOOP_LANE_INLINE lane_mask() : m_(false) {}
    SLOOP_LANE_INLINE explicit lane_mask(bool b) : m_(b) {}
    SLOOP_LANE_INLINE explicit lane_mask(const simd_mask_type& m) : m_(m) {}

    [[nodiscard]] SLOOP_LANE_INLINE bool operator[](int i) const { return m_[static_cast<std::size_t>(i)]; }
    [[nodiscard]] SLOOP_LANE_INLINE const simd_mask_type& simd() const { return m_; }

    friend SLOOP_LANE_INLINE lane_mask operator&&(const lane_mask& a, const lane_mask& b) { return lane_mask(a.m_ && b.m_); }
    friend SLOOP_LANE_INLINE lane_mask operator||(const lane_mask& a, const lane_mask& b) { return lane_mask(a.m_ || b.m_); }
    friend SLOOP_LANE_INLINE lane_mask operator!(const lane_mask& a) { return lane_mask(!a.m_); }

    friend SLOOP_LANE_INLINE bool any_lane(const lane_mask& m) { return std::experimental::any_of(m.m_); }
    friend SLOOP_LANE_INLINE bool all_lanes(const lane_mask& m) { return std::experimental::all_of(m.m_); }

private:
    simd_mask_type m_;
};

// lanes<double, N> runs on double arithmetic: a loop of it may hold double blocks.
template <class T, int N>
struct real_scalar<lanes<T, N>> {
    using type = T;
};

// The N values of a lanes, and back; n < N fills the rest with the last value given.
template <class T, int N>
[[nodiscard]] lanes<T, N> pack_lanes(const T* values, int n) {
    lanes<T, N> r;
    for (int i = 0; i < N; ++i) r.set(i, values[i < n ? i : n - 1]);
    return r;
}

}  // namespace sloop

// Limits of the lane type, so that generic code asking for
// numeric_limits<S>::infinity() (saturation defaults) gets lanes back.
template <class T, int N>
class std::numeric_limits<sloop::lanes<T, N>> : public std::numeric_limits<T> {
public:
    static sloop::lanes<T, N> min() noexcept { return std::numeric_limits<T>::min(); }
    static sloop::lanes<T, N> max() noexcept { return std::numeric_limits<T>::max(); }
    static sloop::lanes<T, N> lowest() noexcept { return std::numeric_limits<T>::lowest(); }
    static sloop::lanes<T, N> epsilon() noexcept { return std::numeric_limits<T>::epsilon(); }
    static sloop::lanes<T, N> infinity() noexcept { return std::numeric_limits<T>::infinity(); }
    static sloop::lanes<T, N> quiet_NaN() noexcept { return std::numeric_limits<T>::quiet_NaN(); }
};

namespace Eigen {

template <class T, int N>
struct NumTraits<sloop::lanes<T, N>> : NumTraits<T> {
    using Real = sloop::lanes<T, N>;
    using NonInteger = sloop::lanes<T, N>;
    using Nested = sloop::lanes<T, N>;
    using Literal = sloop::lanes<T, N>;
    enum {
        IsComplex = 0,
        IsInteger = 0,
        IsSigned = 1,
        RequireInitialization = 1,
        ReadCost = NumTraits<T>::ReadCost,
        AddCost = NumTraits<T>::AddCost,
        MulCost = NumTraits<T>::MulCost
    };
    static inline Real epsilon() { return NumTraits<T>::epsilon(); }
    static inline Real dummy_precision() { return NumTraits<T>::dummy_precision(); }
    static inline Real highest() { return NumTraits<T>::highest(); }
    static inline Real lowest() { return NumTraits<T>::lowest(); }
    static inline Real infinity() { return NumTraits<T>::infinity(); }
    static inline Real quiet_NaN() { return NumTraits<T>::quiet_NaN(); }
    static inline int digits10() { return NumTraits<T>::digits10(); }
};

// Mixed lanes x plain products and sums (a lanes matrix times a double one).
template <class T, int N, class Op>
struct ScalarBinaryOpTraits<sloop::lanes<T, N>, T, Op> {
    using ReturnType = sloop::lanes<T, N>;
};
template <class T, int N, class Op>
struct ScalarBinaryOpTraits<T, sloop::lanes<T, N>, Op> {
    using ReturnType = sloop::lanes<T, N>;
};

}  // namespace Eigen
