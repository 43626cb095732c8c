#pragma once
// lanes<T, N>: N values of T stepped by one instruction stream, a scalar
// type for running N independent loops (N candidate gain sets, N sampled
// plants) through the same generic kernels as double and dual numbers.
//
// It is built on libstdc++'s std::experimental::simd: N values are held in
// registers of the target's native width when N is a multiple of it (16
// doubles under AVX-512: two zmm, so one step of the recursion runs two
// independent dependency chains), else in the simd type that
// simd_abi::deduce_t picks for N (8 doubles under AVX-512: one zmm).
// std::experimental::simd was chosen over xsimd because it needs no
// dependency beyond the compiler, takes any lane count on any target, and
// brings the lane-wise masks and where() that the kernels' branches need
// (docs/parallel.md).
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
#include <type_traits>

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

namespace detail {
// How N lanes are stored: in registers of the target's native width when N
// is a multiple of it (N = 16 doubles under AVX-512: two zmm, each step of
// the recursion two independent chains), else in the one simd type that
// simd_abi::deduce_t picks for N (N = 8 under AVX-512: one zmm). libstdc++'s
// own fixed_size ABI for N = 16 keeps its masks as bitsets, and ran the ISE
// kernel slower than 8 lanes.
template <class T, int N>
struct lane_storage {
    using native = std::experimental::native_simd<T>;
    static constexpr int native_width = static_cast<int>(native::size());
    static constexpr bool chunked = N > native_width && N % native_width == 0;
    using chunk = std::conditional_t<chunked, native, std::experimental::simd<T, std::experimental::simd_abi::deduce_t<T, N>>>;
    static constexpr int width = static_cast<int>(chunk::size());
    static constexpr int chunks = N / width;
};
}  // namespace detail

template <class T, int N>
class lanes {
    static_assert(N > 0, "lanes<T, N>: the lane count N must be positive");
    using storage = detail::lane_storage<T, N>;
    static constexpr int W = storage::width;
    static constexpr int C = storage::chunks;

public:
    using value_type = T;
    using chunk_type = typename storage::chunk;
    using mask_type = lane_mask<T, N>;
    static constexpr int lane_count = N;

    SLOOP_LANE_INLINE lanes() : lanes(T(0)) {}
    // Implicit, so that constants and plain parameters mix with lanes (one value in every lane).
    SLOOP_LANE_INLINE lanes(T v) {  // NOLINT(google-explicit-constructor)
        for (int c = 0; c < C; ++c) v_[c] = chunk_type(v);
    }

    [[nodiscard]] SLOOP_LANE_INLINE static lanes from_array(const std::array<T, static_cast<std::size_t>(N)>& a) {
        lanes r;
        for (int c = 0; c < C; ++c) r.v_[c].copy_from(a.data() + c * W, std::experimental::element_aligned);
        return r;
    }
    [[nodiscard]] SLOOP_LANE_INLINE std::array<T, static_cast<std::size_t>(N)> to_array() const {
        std::array<T, static_cast<std::size_t>(N)> a{};
        for (int c = 0; c < C; ++c) v_[c].copy_to(a.data() + c * W, std::experimental::element_aligned);
        return a;
    }

    [[nodiscard]] SLOOP_LANE_INLINE T operator[](int i) const { return v_[i / W][static_cast<std::size_t>(i % W)]; }
    SLOOP_LANE_INLINE void set(int i, T x) { v_[i / W][static_cast<std::size_t>(i % W)] = x; }

    SLOOP_LANE_INLINE lanes& operator+=(const lanes& b) {
        for (int c = 0; c < C; ++c) v_[c] += b.v_[c];
        return *this;
    }
    SLOOP_LANE_INLINE lanes& operator-=(const lanes& b) {
        for (int c = 0; c < C; ++c) v_[c] -= b.v_[c];
        return *this;
    }
    SLOOP_LANE_INLINE lanes& operator*=(const lanes& b) {
        for (int c = 0; c < C; ++c) v_[c] *= b.v_[c];
        return *this;
    }
    SLOOP_LANE_INLINE lanes& operator/=(const lanes& b) {
        for (int c = 0; c < C; ++c) v_[c] /= b.v_[c];
        return *this;
    }

    friend SLOOP_LANE_INLINE lanes operator+(const lanes& a) { return a; }
    friend SLOOP_LANE_INLINE lanes operator-(const lanes& a) {
        return map(a, [](const chunk_type& x) { return chunk_type(-x); });
    }
    friend SLOOP_LANE_INLINE lanes operator+(lanes a, const lanes& b) { return a += b; }
    friend SLOOP_LANE_INLINE lanes operator-(lanes a, const lanes& b) { return a -= b; }
    friend SLOOP_LANE_INLINE lanes operator*(lanes a, const lanes& b) { return a *= b; }
    friend SLOOP_LANE_INLINE lanes operator/(lanes a, const lanes& b) { return a /= b; }

    friend SLOOP_LANE_INLINE mask_type operator==(const lanes& a, const lanes& b) {
        return compare(a, b, [](const chunk_type& x, const chunk_type& y) { return x == y; });
    }
    friend SLOOP_LANE_INLINE mask_type operator!=(const lanes& a, const lanes& b) {
        return compare(a, b, [](const chunk_type& x, const chunk_type& y) { return x != y; });
    }
    friend SLOOP_LANE_INLINE mask_type operator<(const lanes& a, const lanes& b) {
        return compare(a, b, [](const chunk_type& x, const chunk_type& y) { return x < y; });
    }
    friend SLOOP_LANE_INLINE mask_type operator<=(const lanes& a, const lanes& b) {
        return compare(a, b, [](const chunk_type& x, const chunk_type& y) { return x <= y; });
    }
    friend SLOOP_LANE_INLINE mask_type operator>(const lanes& a, const lanes& b) {
        return compare(a, b, [](const chunk_type& x, const chunk_type& y) { return x > y; });
    }
    friend SLOOP_LANE_INLINE mask_type operator>=(const lanes& a, const lanes& b) {
        return compare(a, b, [](const chunk_type& x, const chunk_type& y) { return x >= y; });
    }

    // Lane-wise select: a where m holds, b elsewhere (?: of each lane).
    friend SLOOP_LANE_INLINE lanes select(const mask_type& m, const lanes& a, const lanes& b) {
        lanes r = b;
        for (int c = 0; c < C; ++c) std::experimental::where(m.chunk(c), r.v_[c]) = a.v_[c];
        return r;
    }
    friend SLOOP_LANE_INLINE lanes clamp_to(const lanes& x, const lanes& lower, const lanes& upper) {
        return select(x < lower, lower, select(x > upper, upper, x));
    }
    // acc += inc in the lanes where m holds.
    friend SLOOP_LANE_INLINE void add_where(const mask_type& m, lanes& acc, const lanes& inc) {
        for (int c = 0; c < C; ++c) std::experimental::where(m.chunk(c), acc.v_[c]) += inc.v_[c];
    }

    friend SLOOP_LANE_INLINE lanes abs(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::abs(x); });
    }
    friend SLOOP_LANE_INLINE lanes sqrt(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::sqrt(x); });
    }
    friend SLOOP_LANE_INLINE lanes exp(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::exp(x); });
    }
    friend SLOOP_LANE_INLINE lanes log(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::log(x); });
    }
    friend SLOOP_LANE_INLINE lanes sin(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::sin(x); });
    }
    friend SLOOP_LANE_INLINE lanes cos(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::cos(x); });
    }
    friend SLOOP_LANE_INLINE lanes tanh(const lanes& a) {
        return map(a, [](const chunk_type& x) { return std::experimental::tanh(x); });
    }
    friend SLOOP_LANE_INLINE lanes min(const lanes& a, const lanes& b) { return select(b < a, b, a); }
    friend SLOOP_LANE_INLINE lanes max(const lanes& a, const lanes& b) { return select(a < b, b, a); }
    // Eigen's squaredNorm and friends on real scalars.
    friend SLOOP_LANE_INLINE lanes abs2(const lanes& a) { return a * a; }

    // Lane-wise finiteness (a kernel's divergence test), and the check of a
    // parameter: every lane finite.
    friend SLOOP_LANE_INLINE mask_type finite_mask(const lanes& a) {
        mask_type m;
        for (int c = 0; c < C; ++c) m.chunk(c) = std::experimental::isfinite(a.v_[c]);
        return m;
    }
    friend SLOOP_LANE_INLINE bool is_finite(const lanes& a) { return all_lanes(finite_mask(a)); }
    // One lane as a double, for the sentence of an error.
    friend SLOOP_LANE_INLINE double lane_value(const lanes& a, int i) { return static_cast<double>(a[i]); }

    friend std::ostream& operator<<(std::ostream& os, const lanes& a) {
        os << '[';
        for (int i = 0; i < N; ++i) os << (i ? ", " : "") << a[i];
        return os << ']';
    }

private:
    template <class F>
    SLOOP_LANE_INLINE static lanes map(const lanes& a, F f) {
        lanes r;
        for (int c = 0; c < C; ++c) r.v_[c] = f(a.v_[c]);
        return r;
    }
    template <class F>
    SLOOP_LANE_INLINE static mask_type compare(const lanes& a, const lanes& b, F f) {
        mask_type m;
        for (int c = 0; c < C; ++c) m.chunk(c) = f(a.v_[c], b.v_[c]);
        return m;
    }

    std::array<chunk_type, static_cast<std::size_t>(C)> v_;
};

template <class T, int N>
class lane_mask {
    using storage = detail::lane_storage<T, N>;
    static constexpr int W = storage::width;
    static constexpr int C = storage::chunks;
    using chunk_mask = typename storage::chunk::mask_type;
public:
    using chunk_mask_type = chunk_mask;
    static constexpr int lane_count = N;

    SLOOP_LANE_INLINE lane_mask() : lane_mask(false) {}
    SLOOP_LANE_INLINE explicit lane_mask(bool b) {
        for (int c = 0; c < C; ++c) m_[c] = chunk_mask(b);
    }

    [[nodiscard]] SLOOP_LANE_INLINE bool operator[](int i) const { return m_[i / W][static_cast<std::size_t>(i % W)]; }
    // The c-th register's mask (lanes c W .. c W + W - 1), for lanes' own operations.
    [[nodiscard]] SLOOP_LANE_INLINE chunk_mask& chunk(int c) { return m_[static_cast<std::size_t>(c)]; }
    [[nodiscard]] SLOOP_LANE_INLINE const chunk_mask& chunk(int c) const { return m_[static_cast<std::size_t>(c)]; }

    friend SLOOP_LANE_INLINE lane_mask operator&&(lane_mask a, const lane_mask& b) {
        for (int c = 0; c < C; ++c) a.m_[c] = a.m_[c] && b.m_[c];
        return a;
    }
    friend SLOOP_LANE_INLINE lane_mask operator||(lane_mask a, const lane_mask& b) {
        for (int c = 0; c < C; ++c) a.m_[c] = a.m_[c] || b.m_[c];
        return a;
    }
    friend SLOOP_LANE_INLINE lane_mask operator!(lane_mask a) {
        for (int c = 0; c < C; ++c) a.m_[c] = !a.m_[c];
        return a;
    }

    friend SLOOP_LANE_INLINE bool any_lane(const lane_mask& m) {
        bool r = false;
        for (int c = 0; c < C; ++c) r = r || std::experimental::any_of(m.m_[c]);
        return r;
    }
    friend SLOOP_LANE_INLINE bool all_lanes(const lane_mask& m) {
        bool r = true;
        for (int c = 0; c < C; ++c) r = r && std::experimental::all_of(m.m_[c]);
        return r;
    }

private:
    std::array<chunk_mask, static_cast<std::size_t>(C)> m_;
};

// lanes<double, N> runs on double arithmetic: a loop of it may hold double blocks.
template <class T, int N>
struct real_scalar<lanes<T, N>> {
    using type = T;
};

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
