#pragma once
// The exact continuous-time closed loop of an all-linear loop (linear plant,
// linear drive, pid): d/dt xi = A xi + B r with the error, output and command
// as outputs, plus the state jump an ideal derivative on the error makes at
// each reference discontinuity (meaning 1 of a loop in architecture.md).

#include <sloop/control/pid.hpp>
#include <sloop/loop/closed_loop.hpp>

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace sloop {

// Which controller states the model carries. The loop's own model carries
// only the states its gains need; analysis that varies a gain away from zero
// forces the state back in so that the structure does not change under it.
struct linear_structure {
    bool force_integrator = false;
    bool force_filter = false;
    // With a filtered derivative and no plant feedthrough, make the filter's
    // state its output q (the filtered derivative) instead of its input
    // memory w. exact_ise asks for it: its long-double modal sums stay
    // accurate on stiff filters only in these coordinates (issue 14, item
    // 3). The double eigenvalues of closed_loop_poles are more accurate in
    // the w coordinates at very large kd / tf, so that stays the default.
    bool filter_output_state = false;
};

// Fixed maximum size N (plant states + integrator + derivative filter) and
// the active size n: states [0, n) are live, the rest are zero.
template <int N>
struct linear_loop_model {
    static constexpr int max_states = N;
    int n = 0;
    int plant_states = 0;
    int integrator_index = -1;  // -1 when absent
    int filter_index = -1;
    matrix<double, N, N> A = matrix<double, N, N>::Zero();
    vector<double, N> B = vector<double, N>::Zero();  // from the reference
    // error = ce xi + de r, output y = cy xi + dy r, command u = cu xi + du r
    matrix<double, 1, N> ce = matrix<double, 1, N>::Zero();
    matrix<double, 1, N> cy = matrix<double, 1, N>::Zero();
    matrix<double, 1, N> cu = matrix<double, 1, N>::Zero();
    double de = 0.0, dy = 0.0, du = 0.0;
    // xi jumps by jump * (r+ - r-) at a reference discontinuity: the impulse
    // an ideal derivative on the error puts into the plant, integrated exactly.
    vector<double, N> jump = vector<double, N>::Zero();
    bool ideal_derivative = false;
    // The filter state (filter_index) is the filtered derivative q rather
    // than the filter's input memory w (linear_closed_loop says when).
    bool filter_is_derivative = false;
};

// A pid<double> around a linear plant, whatever the drive: the structure
// that small_signal_loop (loop/small_signal.hpp) turns into a linear loop.
template <class L>
concept PidLoopAroundLinearPlant = ClosedLoop<L> && LinearPlant<typename L::plant_type> &&
                                   std::is_same_v<scalar_t<typename L::plant_type>, double> &&
                                   std::is_same_v<typename L::controller_type, pid<double>>;

// An all-linear PID loop (a linear drive too): what linear_closed_loop and
// the exact analysis take as it is.
template <class L>
concept LinearPidLoop = PidLoopAroundLinearPlant<L> && LinearStaticBlock<typename L::drive_type>;

template <class L>
inline constexpr int linear_loop_size = L::plant_type::states + 2;

namespace detail {

// The static checks live in a class body, so that they fire where a caller
// names the class (static_assert(detail::linear_loop_checks<L>::ok)), before the compiler goes
// on into the caller's own body: a saturating drive is reported by its
// sentence first, not as a missing linear_map() two lines later.
// What every linear analysis needs besides the plant: a linear drive and a
// pid<double> on a double plant.
template <class L>
struct linear_parts_checks {
    static_assert(LinearStaticBlock<typename L::drive_type>,
                  "linear loop analysis needs a linear drive (a gain or identity with linear_map()); a "
                  "saturation is not linear -- analyse the loop's small-signal model instead, "
                  "small_signal_loop(loop) of sloop/loop/small_signal.hpp");
    static_assert(std::is_same_v<typename L::controller_type, pid<double>>,
                  "linear loop analysis is implemented for a pid<double> controller");
    static_assert(std::is_same_v<scalar_t<typename L::plant_type>, double>,
                  "linear loop analysis runs in double: cast the plant to double first");
    static constexpr bool ok = true;
};

// The continuous (exact) analysis: a continuous linear plant.
template <class L>
struct linear_loop_checks {
    static_assert(ClosedLoop<L>, "linear loop analysis takes a closed_loop(...) value");
    static_assert(!DiscretePlant<typename L::plant_type>,
                  "the continuous-time analysis needs a continuous plant, and this loop's plant is discrete "
                  "(it runs at its own dt): use the sampled analysis (sampled_stable(loop, dt)), or convert "
                  "the model with d2c (ident/convert.hpp)");
    static_assert(DiscretePlant<typename L::plant_type> || LinearPlant<typename L::plant_type>,
                  "linear loop analysis needs a linear plant (one exposing A, B, C, D); a nonlinear "
                  "plant has no exact closed-loop state-space model");
    static constexpr bool ok = linear_parts_checks<L>::ok;
};

// The sampled analysis: a continuous linear plant (held by ZOH) or a linear
// discrete plant at its own dt.
template <class L>
struct sampled_loop_checks {
    static_assert(ClosedLoop<L>, "sampled loop analysis takes a closed_loop(...) value");
    static_assert(LinearPlant<typename L::plant_type> || LinearDiscretePlant<typename L::plant_type>,
                  "sampled loop analysis needs a linear plant (one exposing A, B, C, D), continuous or "
                  "discrete; a nonlinear plant has no exact closed-loop state-space model");
    static constexpr bool ok = linear_parts_checks<L>::ok;
};

// The pid's own checks (finite gains, tf >= 0, a known enum): std::invalid_argument naming the parameter.
inline void check_pid(const pid<double>& c) { c.validate(); }

}  // namespace detail

// The plant input per unit controller command (B G) and the feedthrough D G.
template <class L>
[[nodiscard]] auto loop_plant_input(const L& loop) {
    static_assert(detail::linear_loop_checks<L>::ok);
    using P = typename L::plant_type;
    const matrix<double, P::inputs, 1> g = loop.drive.linear_map().template cast<double>();
    const vector<double, P::states> b = loop.plant.B * g;
    const double d = (loop.plant.D * g)(0, 0);
    if (!all_finite(loop.plant.A) || !all_finite(b) || !all_finite(loop.plant.C) || !std::isfinite(d))
        throw std::invalid_argument("linear loop: the plant or drive has a non-finite entry");
    struct result {
        vector<double, P::states> b;
        double d;
    };
    return result{b, d};
}

// The exact closed loop. Throws std::domain_error when the loop is not
// well-posed (1 + T kd C B == 0 with an ideal derivative, 1 + K D == 0 with
// a direct feedthrough) or when an ideal derivative meets a plant with
// feedthrough (the command would contain the derivative of itself).
template <class L>
[[nodiscard]] linear_loop_model<linear_loop_size<L>> linear_closed_loop(const L& loop, linear_structure st = {}) {
    static_assert(detail::linear_loop_checks<L>::ok);
    constexpr int Nx = L::plant_type::states;
    constexpr int N = Nx + 2;
    const pid<double>& c = loop.controller;
    loop.validate();  // every block once, the pid included (a loop may be built by hand or by with_controller)
    const auto [b, d] = loop_plant_input(loop);
    const auto& A = loop.plant.A;
    const matrix<double, 1, Nx> C = loop.plant.C;

    linear_loop_model<N> m;
    m.plant_states = Nx;
    int n = Nx;
    if (c.ki != 0.0 || st.force_integrator) m.integrator_index = n++;
    const bool has_d = c.kd != 0.0 || st.force_filter;
    if (has_d && c.filter_time > 0.0) m.filter_index = n++;
    m.n = n;
    m.ideal_derivative = c.kd != 0.0 && c.filter_time == 0.0;
    const bool on_error = c.derivative == derivative_on::error;

    // Command u = ku xi + lu r, found by solving the algebraic loop through
    // the plant's feedthrough (or, for an ideal derivative, through C B).
    matrix<double, 1, N> ku = matrix<double, 1, N>::Zero();
    double lu = 0.0;
    const int zi = m.integrator_index, wi = m.filter_index;
    if (m.ideal_derivative) {
        if (d != 0.0)
            throw std::domain_error(
                "linear loop: an ideal derivative (tf == 0) with a plant feedthrough D != 0 is improper; "
                "give the derivative a filter (tf > 0)");
        const double cb = (C * b)(0, 0);
        const double den = 1.0 + c.kd * cb;
        if (!(std::abs(den) > 1e-12 * (1.0 + std::abs(c.kd * cb))))
            throw std::domain_error("linear loop: ideal derivative is not well-posed (1 + T kd C B == 0)");
        // u = kp e + ki z + kd d/dt(din), d/dt din = -C (A x + b u) between jumps
        ku.template head<Nx>() = -(c.kp * C + c.kd * C * A) / den;
        if (zi >= 0) ku(zi) = c.ki / den;
        lu = c.kp / den;
        if (on_error) m.jump.template head<Nx>() = b * (c.kd / den);
    } else if (wi >= 0 && d == 0.0 && st.filter_output_state) {
        // A filtered derivative and no feedthrough: the filter's state is its
        // output q, the filtered derivative of din (e or -y), so that
        // u = kp e + ki z + kd q. The textbook state w (tf w' = din - w,
        // u = (kp + kd/tf) e - (kd/tf) w + ...) puts kd/tf into the plant's
        // rows, where it cancels against the w column: at tf = 1e-8 on the
        // paper's plant those entries are 3e24 next to a plant entry of 2e7,
        // and the slow poles came out 6e-6 wrong in relative terms (issue 14,
        // item 3). With q the plant's rows hold kp and kd only; the stiffness
        // 1/tf sits on q's own row, where it belongs. q = (din - w)/tf, so
        // tf q' = d/dt(din) - q, d/dt(din) = -C x' between reference jumps,
        // and a jump of r by dr makes q jump by dr/tf when din = e.
        ku.template head<Nx>() = -c.kp * C;
        if (zi >= 0) ku(zi) = c.ki;
        ku(wi) = c.kd;
        lu = c.kp;
        m.filter_is_derivative = true;
    } else {
        // u = ke e + km (-y) + ki z + cw w, e = r - y, y = C x + d u
        const bool filt = wi >= 0;
        const double kdf = filt ? c.kd / c.filter_time : 0.0;
        const double ke = c.kp + (on_error ? kdf : 0.0);
        const double km = on_error ? 0.0 : kdf;
        const double den = 1.0 + (ke + km) * d;
        if (!(std::abs(den) > 1e-12 * (1.0 + std::abs((ke + km) * d))))
            throw std::domain_error("linear loop: the algebraic loop through the plant feedthrough is "
                                    "not well-posed (1 + K D == 0)");
        ku.template head<Nx>() = -(ke + km) * C / den;
        if (zi >= 0) ku(zi) = c.ki / den;
        if (filt) ku(wi) = -kdf / den;
        lu = ke / den;
    }
    m.cu = ku;
    m.du = lu;
    m.cy.template head<Nx>() = C;
    m.cy += d * ku;
    m.dy = d * lu;
    m.ce = -m.cy;
    m.de = 1.0 - m.dy;

    m.A.template topLeftCorner<Nx, N>() = b * ku;
    m.A.template topLeftCorner<Nx, Nx>() += A;
    m.B.template head<Nx>() = b * lu;
    if (zi >= 0) {
        m.A.row(zi) = m.ce;
        m.B(zi) = m.de;
    }
    if (wi >= 0 && m.filter_is_derivative) {
        // tf q' = -C x' - q (x' is the plant's rows of A and B just assembled)
        m.A.row(wi) = -(C * m.A.template topRows<Nx>()) / c.filter_time;
        m.A(wi, wi) -= 1.0 / c.filter_time;
        m.B(wi) = -(C * m.B.template head<Nx>())(0, 0) / c.filter_time;
        if (on_error) m.jump(wi) = 1.0 / c.filter_time;
    } else if (wi >= 0) {
        // tf w' = din - w, din = e or -y
        const matrix<double, 1, N> din = on_error ? m.ce : matrix<double, 1, N>(-m.cy);
        const double dr = on_error ? m.de : -m.dy;
        m.A.row(wi) = din / c.filter_time;
        m.A(wi, wi) -= 1.0 / c.filter_time;
        m.B(wi) = dr / c.filter_time;
    }
    if (!all_finite(m.A) || !all_finite(m.B))
        throw std::domain_error("linear loop: the closed-loop model is not finite (gains too large?)");
    return m;
}

}  // namespace sloop
