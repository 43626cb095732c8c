#pragma once
// Exact frequency response of a linear loop closed_loop(r, pid<double>,
// linear drive, state_space plant): the plant, the PID as it is realized and
// the loop transfer L = C * drive * P, continuous (s = j w) or as the loop
// runs when sampled at dt (z = exp(j w dt), exact ZOH plant, pid::step's own
// recursion). The plant is reduced to Hessenberg form once; each frequency
// then costs one O(n^2) complex solve on the stack.

#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/loop/small_signal.hpp>
#include <sloop/sim/discretize.hpp>

#include <Eigen/Eigenvalues>  // HessenbergDecomposition only; no eigenvalue solver is instantiated

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace sloop {

using complex_double = std::complex<double>;

namespace detail {

// A continuous frequency: finite and > 0 rad/s (w = 0 is the DC gain, which
// is infinite for every loop with an integrator; margins never need it).
inline void require_frequency(std::string_view who, double w) {
    if (!(w > 0.0) || !std::isfinite(w))
        throw parameter_error(who, "w", w, "a positive finite frequency (rad/s)");
}

// A frequency of a loop sampled at dt: in (0, pi/dt], the Nyquist band
// (above it z = exp(j w dt) repeats the band, so a larger w is a mistake).
inline void require_sampled_frequency(std::string_view who, double w, double dt) {
    require_sample_time(who, "dt", dt);
    const double nyquist = std::numbers::pi / dt;
    if (!(w > 0.0) || !(w <= nyquist))
        throw parameter_error(who, "w", w,
                              "a frequency in (0, pi/dt] = (0, " + format_number(nyquist) + "] rad/s (the Nyquist band)");
}

// z - 1 for z = exp(j w dt), without the cancellation of exp(j w dt) - 1
// when w dt is small (the integrator and the difference live on it).
inline complex_double z_minus_one(double w, double dt) {
    const double h = 0.5 * w * dt;
    const double s = std::sin(h);
    return {-2.0 * s * s, std::sin(w * dt)};
}

}  // namespace detail

// c (x I - H)^{-1} b + d for an upper Hessenberg H, a SISO realization in
// Hessenberg coordinates. x is s = j w for a continuous plant, z for a
// sampled one; `delayed_feedthrough` adds d / x instead of d (the sampled
// loop reads y_k = C x_k + D v_{k-1}: see loop/run.hpp).
template <int N>
struct hessenberg_realization {
    matrix<double, N, N> H = matrix<double, N, N>::Zero();
    vector<double, N> b = vector<double, N>::Zero();
    matrix<double, 1, N> c = matrix<double, 1, N>::Zero();
    double d = 0.0;
    bool delayed_feedthrough = false;

    // One pass of Gaussian elimination with partial pivoting between the two
    // rows each column touches (backward stable for Hessenberg matrices),
    // then one step of iterative refinement with the residual in long
    // double: the output c x of a stiff plant can be a small difference of
    // large components of x (the Table 1 plant near w = 1e6..1e7 loses 2e-12
    // without it, 1e-15 with it). An exactly singular pivot (x on a pole)
    // gives an infinite response.
    [[nodiscard]] complex_double operator()(complex_double x) const {
        using cl = std::complex<long double>;
        Eigen::Matrix<complex_double, N, N> m = (-H).template cast<complex_double>();
        m.diagonal().array() += x;
        bool swapped[N > 1 ? N - 1 : 1] = {};
        for (int k = 0; k + 1 < N; ++k) {
            if (std::abs(m(k + 1, k)) > std::abs(m(k, k))) {
                for (int j = k; j < N; ++j) std::swap(m(k, j), m(k + 1, j));
                swapped[k] = true;
            }
            if (m(k + 1, k) == complex_double(0.0)) continue;
            const complex_double l = m(k + 1, k) / m(k, k);
            m(k + 1, k) = l;  // kept for the second solve
            for (int j = k + 1; j < N; ++j) m(k + 1, j) -= l * m(k, j);
        }
        for (int i = 0; i < N; ++i)
            if (m(i, i) == complex_double(0.0)) return {std::numeric_limits<double>::infinity(), 0.0};
        const auto solve = [&](Eigen::Matrix<complex_double, N, 1>& v) {
            for (int k = 0; k + 1 < N; ++k) {
                if (swapped[k]) std::swap(v(k), v(k + 1));
                v(k + 1) -= m(k + 1, k) * v(k);
            }
            for (int i = N - 1; i >= 0; --i) {
                complex_double acc = v(i);
                for (int j = i + 1; j < N; ++j) acc -= m(i, j) * v(j);
                v(i) = acc / m(i, i);
            }
        };
        Eigen::Matrix<complex_double, N, 1> v = b.template cast<complex_double>();
        solve(v);
        // r = b - (x I - H) v, accumulated in long double.
        Eigen::Matrix<complex_double, N, 1> r;
        for (int i = 0; i < N; ++i) {
            cl acc = cl(b(i)) - cl(x) * cl(v(i));
            for (int j = i > 0 ? i - 1 : 0; j < N; ++j) acc += static_cast<long double>(H(i, j)) * cl(v(j));
            r(i) = complex_double(acc);
        }
        solve(r);
        cl y = 0.0L;
        for (int i = 0; i < N; ++i) y += static_cast<long double>(c(i)) * (cl(v(i)) + cl(r(i)));
        return complex_double(y) + (delayed_feedthrough ? d / x : complex_double(d));
    }
};

// (A, b, c, d) to Hessenberg coordinates: A = Q H Q^T, so c (xI - A)^{-1} b =
// (c Q) (xI - H)^{-1} (Q^T b). A 1x1 or 2x2 A is already Hessenberg and is
// kept as it is, exactly.
template <int N>
[[nodiscard]] hessenberg_realization<N> to_hessenberg(const matrix<double, N, N>& A, const vector<double, N>& b,
                                                      const matrix<double, 1, N>& c, double d) {
    hessenberg_realization<N> r;
    r.d = d;
    if constexpr (N <= 2) {
        r.H = A;
        r.b = b;
        r.c = c;
    } else {
        const Eigen::HessenbergDecomposition<matrix<double, N, N>> hd(A);
        const matrix<double, N, N> q = hd.matrixQ();
        r.H = hd.matrixH();
        r.b = q.transpose() * b;
        r.c = c * q;
    }
    return r;
}

// ---- the controller --------------------------------------------------------

// kp + ki/s + kd s/(tf s + 1) at s = j w; tf = 0 is the ideal derivative.
[[nodiscard]] inline complex_double controller_transfer(const pid<double>& c, double w) {
    c.validate();
    detail::require_frequency("controller_transfer", w);
    const complex_double s{0.0, w};
    return c.kp + c.ki / s + c.kd * s / (c.filter_time * s + 1.0);
}

// pid::step with the drive unlimited is linear: u_k = kp e_k + I_k + d_k,
// I_{k+1} = I_k + ki dt e_k (forward Euler), (tf + dt) d_k = tf d_{k-1} +
// kd (e_k - e_{k-1}) (backward Euler). Its z-transform:
//   C(z) = kp + ki dt / (z - 1) + kd (z - 1) / ((tf + dt) z - tf).
// Anti-windup never acts on an unlimited drive, and derivative_on::measurement
// changes the path from r, not the loop gain seen from the error.
[[nodiscard]] inline complex_double controller_transfer(const pid<double>& c, double w, double dt) {
    c.validate();
    detail::require_sampled_frequency("controller_transfer", w, dt);
    const complex_double zm1 = detail::z_minus_one(w, dt);
    // (tf + dt) z - tf = (tf + dt)(z - 1) + dt, accurate when z is near 1.
    return c.kp + c.ki * dt / zm1 + c.kd * zm1 / ((c.filter_time + dt) * zm1 + dt);
}

// ---- the plant -------------------------------------------------------------

template <int Nx>
[[nodiscard]] complex_double plant_transfer(const state_space<double, Nx, 1, 1>& p, double w) {
    p.validate();
    detail::require_frequency("plant_transfer", w);
    const auto r = to_hessenberg<Nx>(p.A, p.B, p.C, p.D(0, 0));
    return r(complex_double{0.0, w});
}

// The plant as the sampled loop sees it: exact ZOH over dt, output read one
// sample after the input it depends on through D (loop/run.hpp).
template <int Nx>
[[nodiscard]] complex_double plant_transfer(const state_space<double, Nx, 1, 1>& p, double w, double dt) {
    p.validate();
    detail::require_sampled_frequency("plant_transfer", w, dt);
    const auto d = zoh(p, dt);
    auto r = to_hessenberg<Nx>(d.A, d.B, d.C, d.D(0, 0));
    r.delayed_feedthrough = true;
    return r(std::polar(1.0, w * dt));
}

// ---- the loop --------------------------------------------------------------

template <class L>
concept FrequencyLoop = ClosedLoop<L> && LinearPlant<typename L::plant_type> &&
                        std::is_same_v<typename L::controller_type, pid<double>> &&
                        std::is_same_v<scalar_t<typename L::plant_type>, double>;

// The loop's response cached for many frequencies: build it once (one
// Hessenberg reduction, and one ZOH for the sampled form), then call it.
// A linear drive (gain, identity, series of gains) enters by its linear map;
// a saturating one by its small-signal gain (drive_gain, the middle of its
// linear range), as tune and sampled_stability take it.
template <int Nx>
class frequency_response {
public:
    template <FrequencyLoop L>
    explicit frequency_response(const L& loop) : frequency_response(loop, 0.0, "frequency_response") {}
    template <FrequencyLoop L>
    frequency_response(const L& loop, double dt) : frequency_response(loop, dt, "frequency_response") {
        detail::require_sample_time("frequency_response", "dt", dt);
    }

    // Used by the free functions, which check dt under their own name first;
    // what is checked here (the loop's blocks) names the block.
    template <FrequencyLoop L>
    frequency_response(const L& loop, double dt, [[maybe_unused]] std::string_view who)
        : controller_(loop.controller), dt_(dt) {
        static_assert(L::plant_type::states == Nx, "frequency_response<Nx>: Nx must be the plant's state count");
        static_assert(L::plant_type::outputs == 1, "frequency_response: the plant must have one output");
        loop.validate();
        using D = typename L::drive_type;
        constexpr int Nu = L::plant_type::inputs;
        static_assert(LinearStaticBlock<D> || Nu == 1,
                      "frequency_response: a nonlinear drive is analysed by its small-signal gain, which is "
                      "defined for a single-input plant only (loop/small_signal.hpp)");
        {
            // A saturating drive is analysed by its small-signal gain, as tune
            // does (small_signal_loop): the same numbers as passing
            // small_signal_loop(loop) here.
            matrix<double, Nu, 1> k;
            if constexpr (LinearStaticBlock<D>)
                k = loop.drive.linear_map().template cast<double>();
            else
                k(0, 0) = drive_gain(loop.drive);
            const auto& p = loop.plant;
            if (dt_ > 0.0) {
                const state_space<double, Nx, Nu, 1> ss{p.A, p.B, p.C, p.D};
                const auto d = zoh(ss, dt_);
                plant_ = to_hessenberg<Nx>(d.A, d.B * k, d.C, (d.D * k)(0, 0));
                plant_.delayed_feedthrough = true;
            } else {
                plant_ = to_hessenberg<Nx>(p.A, p.B * k, p.C, (p.D * k)(0, 0));
            }
        }
    }

    [[nodiscard]] bool sampled() const { return dt_ > 0.0; }
    [[nodiscard]] double dt() const { return dt_; }
    // The top of the band: pi/dt when sampled, +inf when continuous.
    [[nodiscard]] double max_frequency() const {
        return sampled() ? std::numbers::pi / dt_ : std::numeric_limits<double>::infinity();
    }
    [[nodiscard]] const pid<double>& controller() const { return controller_; }

    // The unchecked evaluations (w is trusted: margins and bode call them on
    // their own grids). drive * P at w.
    [[nodiscard]] complex_double plant_at(double w) const {
        return plant_(sampled() ? std::polar(1.0, w * dt_) : complex_double{0.0, w});
    }
    [[nodiscard]] complex_double controller_at(double w) const {
        const pid<double>& c = controller_;
        if (sampled()) {
            const complex_double zm1 = detail::z_minus_one(w, dt_);
            return c.kp + c.ki * dt_ / zm1 + c.kd * zm1 / ((c.filter_time + dt_) * zm1 + dt_);
        }
        const complex_double s{0.0, w};
        return c.kp + c.ki / s + c.kd * s / (c.filter_time * s + 1.0);
    }
    [[nodiscard]] complex_double loop_at(double w) const { return controller_at(w) * plant_at(w); }

    // The checked evaluations: L, S = 1/(1 + L), T = L/(1 + L).
    [[nodiscard]] complex_double operator()(double w) const {
        check(w, "frequency_response");
        return loop_at(w);
    }
    [[nodiscard]] complex_double sensitivity(double w) const {
        check(w, "frequency_response::sensitivity");
        return 1.0 / (1.0 + loop_at(w));
    }
    [[nodiscard]] complex_double complementary_sensitivity(double w) const {
        check(w, "frequency_response::complementary_sensitivity");
        const complex_double l = loop_at(w);
        return l / (1.0 + l);
    }

    // |T| at DC: 1 when the loop has an integrator (controller or plant),
    // else |L(0)/(1 + L(0))|; what the -3 dB bandwidth is measured against.
    [[nodiscard]] double dc_complementary_gain() const {
        if (controller_.ki != 0.0) return 1.0;
        const complex_double p0 = plant_(sampled() ? complex_double{1.0, 0.0} : complex_double{0.0, 0.0});
        const complex_double l0 = controller_.kp * p0;
        if (!std::isfinite(std::abs(l0))) return 1.0;
        return std::abs(l0 / (1.0 + l0));
    }

    void check(double w, std::string_view who) const {
        if (sampled())
            detail::require_sampled_frequency(who, w, dt_);
        else
            detail::require_frequency(who, w);
    }

private:
    hessenberg_realization<Nx> plant_{};
    pid<double> controller_;
    double dt_ = 0.0;  // 0: continuous
};

template <FrequencyLoop L>
frequency_response(const L&) -> frequency_response<L::plant_type::states>;
template <FrequencyLoop L>
frequency_response(const L&, double) -> frequency_response<L::plant_type::states>;

// L(j w) of the loop, continuous.
template <FrequencyLoop L>
[[nodiscard]] complex_double loop_transfer(const L& loop, double w) {
    detail::require_frequency("loop_transfer", w);
    const frequency_response<L::plant_type::states> f(loop, 0.0, "loop_transfer");
    return f.loop_at(w);
}

// L(exp(j w dt)) of the loop as it runs sampled at dt.
template <FrequencyLoop L>
[[nodiscard]] complex_double loop_transfer(const L& loop, double w, double dt) {
    detail::require_sampled_frequency("loop_transfer", w, dt);
    const frequency_response<L::plant_type::states> f(loop, dt, "loop_transfer");
    return f.loop_at(w);
}

}  // namespace sloop
