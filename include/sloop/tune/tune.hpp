#pragma once
// tune(loop, h, policy, lower, upper): the PID gains (kp, ki, kd) of a loop
// that minimize a cost -- the sampled ISE over h by default, or any user
// cost of the loop (an exact ISE) -- inside box bounds, searched by any
// Optimizer policy in a scaled space, never returning a loop whose cost is
// +inf or that a user constraint (a stability test) rejects.

#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/optim/concepts.hpp>
#include <sloop/tune/gain_scaling.hpp>
#include <sloop/tune/sampled_stability.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace sloop {

struct tune_options {
    gain_scaling scaling = gain_scaling::automatic;
};

// Accepts every loop: the cost alone decides (+inf rejects a candidate).
struct no_constraint {
    template <class L>
    constexpr bool operator()(const L&) const {
        return true;
    }
};

// Marks a cost that runs on double only (an exact ISE from a Lyapunov solve):
// the tuning objective is then not generic, and a gradient policy must be
// told to use finite differences.
template <class Cost>
struct value_only_cost {
    Cost cost;
};
template <class Cost>
[[nodiscard]] value_only_cost<Cost> value_only(Cost c) {
    return {std::move(c)};
}

template <class C>
struct tune_result {
    C controller;               // the start controller with the tuned kp, ki, kd
    double cost = 0.0;          // cost of the tuned loop, in the cost's units
    double start_cost = 0.0;    // cost of the start gains (the loop's, clamped into the bounds; +inf if infeasible)
    long evaluations = 0;       // cost evaluations, the start's included
    double seconds = 0.0;       // wall time of the whole tuning
    bool converged = false;     // the policy's verdict
    stop_reason reason = stop_reason::tolerance;
};

template <class C>
concept TunablePid = requires(const C& c) {
    c.kp;
    c.ki;
    c.kd;
    c.template cast<double>();
};

namespace detail {

template <class L>
using tuned_controller_t = decltype(std::declval<const L&>().controller.template cast<double>());

// Scaled gains -> the normalized cost J / J_start, on any scalar.
template <class L, class Cost, class Constraint>
struct gain_objective {
    const L& loop;
    const Cost& cost;
    const Constraint& feasible;
    const gain_map<3>& map;
    double scale;

    template <class S>
    [[nodiscard]] auto controller(const vector<S, 3>& g) const {
        auto c = loop.controller.template cast<S>();
        c.kp = g(0);
        c.ki = g(1);
        c.kd = g(2);
        return c;
    }

    template <class S>
    [[nodiscard]] S operator()(const vector<S, 3>& z) const {
        const vector<S, 3> g = map.to_gains(z);
        const double inf = std::numeric_limits<double>::infinity();
        const vector<double, 3> gv(value_of(g(0)), value_of(g(1)), value_of(g(2)));
        // A policy's non-finite trial point is a rejected candidate, not a
        // bad user parameter: the loop's checks would throw on it.
        if (!all_finite(gv)) return S(inf);
        if (!feasible(loop.with_controller(controller(gv)))) return S(inf);
        const S j = cost(loop.with_controller(controller(g)));
        if (!is_finite(j)) return S(inf);
        return j / scale;
    }
};

template <class L, class Cost, class Constraint>
struct value_only_objective {
    gain_objective<L, Cost, Constraint> inner;
    [[nodiscard]] double operator()(const vector<double, 3>& z) const { return inner(z); }
};

// Generic: the objective is offered on every scalar (dual numbers included).
template <bool Generic, class L, class Cost, class Constraint, class Policy>
auto tune_impl(const L& loop, const Cost& cost, const Policy& policy, const vector<double, 3>& lower,
               const vector<double, 3>& upper, const tune_options& opt, const Constraint& feasible) {
    using C = tuned_controller_t<L>;
    const auto start_time = std::chrono::steady_clock::now();
    // The start loop is the user's: its blocks (start gains, tf, limits) are
    // checked once here, so a bad one is an error and not a cost of +inf.
    loop.validate();
    const gain_map<3> map(lower, upper, opt.scaling);
    const box<3> zbox = map.scaled_box();

    const C c0 = loop.controller.template cast<double>();
    const vector<double, 3> g0(value_of(c0.kp), value_of(c0.ki), value_of(c0.kd));
    const gain_objective<L, Cost, Constraint> unit{loop, cost, feasible, map, 1.0};

    // The start: the loop's gains clamped into the bounds. When those are
    // infeasible (unstable once sampled, say), walk from them towards the
    // lower corner of the box (gains shrinking), then try the centre.
    long evaluations = 0;
    vector<double, 3> z0 = map.to_scaled(g0);
    const double j_start = unit(z0);
    ++evaluations;
    double j0 = j_start;
    const auto usable = [](double j) { return std::isfinite(j) && j > 0.0; };
    for (int k = 1; k <= 12 && !usable(j0); ++k) {
        const vector<double, 3> z = zbox.lower + (map.to_scaled(g0) - zbox.lower) * std::pow(0.5, k);
        j0 = unit(z);
        ++evaluations;
        if (usable(j0)) z0 = z;
    }
    if (!usable(j0)) {
        z0 = 0.5 * (zbox.lower + zbox.upper);
        j0 = unit(z0);
        ++evaluations;
        if (!usable(j0))
            throw std::domain_error(
                "tune: no feasible start found (the start gains, gains shrunk towards the lower bounds and the "
                "centre of the bounds all give cost +inf or zero, or are rejected by the constraint); give start "
                "gains that stabilise the loop");
    }
    // Normalizing by the start cost makes the policy's value tolerances relative.
    const gain_objective<L, Cost, Constraint> scaled{loop, cost, feasible, map, j0};

    tune_result<C> res{unit.controller(map.to_gains(z0)), j0, j_start, evaluations, 0.0, false, stop_reason::tolerance};
    const auto accept = [&](const auto& r) {
        res.evaluations += r.evaluations;
        res.converged = r.converged;
        res.reason = r.reason;
        // The policy's point is re-checked in the user's units; it must beat the start.
        const vector<double, 3> g = map.to_gains(vector<double, 3>(r.x));
        const double j = unit(map.to_scaled(g));
        ++res.evaluations;
        if (std::isfinite(j) && j < res.cost) {
            res.controller = unit.controller(g);
            res.cost = j;
        }
    };
    if constexpr (Generic) {
        accept(policy.minimize(scaled, z0, zbox));
    } else {
        const value_only_objective<L, Cost, Constraint> vo{scaled};
        accept(policy.minimize(vo, z0, zbox));
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return res;
}

}  // namespace detail

// Any cost of the loop: cost(loop) -> scalar, called on loops whose
// controller runs on double (and on dual numbers, if the cost is generic,
// which gives a gradient policy exact gradients). feasible(loop) -> bool is
// checked first on the double loop (a stability test).
template <ClosedLoop L, class Cost, class Policy, class Constraint = no_constraint>
    requires TunablePid<typename L::controller_type> && Optimizer<Policy, detail::probe_objective, 3> &&
             (!std::is_same_v<Cost, horizon<double>>)
[[nodiscard]] auto tune(const L& loop, const Cost& cost, const Policy& policy, const vector<double, 3>& lower,
                        const vector<double, 3>& upper, tune_options opt = {}, Constraint feasible = {}) {
    return detail::tune_impl<true>(loop, cost, policy, lower, upper, opt, feasible);
}

template <ClosedLoop L, class Cost, class Policy, class Constraint = no_constraint>
    requires TunablePid<typename L::controller_type> && Optimizer<Policy, detail::probe_objective, 3>
[[nodiscard]] auto tune(const L& loop, const value_only_cost<Cost>& cost, const Policy& policy,
                        const vector<double, 3>& lower, const vector<double, 3>& upper, tune_options opt = {},
                        Constraint feasible = {}) {
    return detail::tune_impl<false>(loop, cost.cost, policy, lower, upper, opt, feasible);
}

// Both constraints must accept the loop.
template <class A, class B>
struct both_constraints {
    A a;
    B b;
    template <class L>
    bool operator()(const L& l) const {
        return a(l) && b(l);
    }
};

// The sampled ISE over h (the benchmarked kernel), the paper's eq. 8. Around
// a linear plant the sampled loop must also be stable in the small-signal
// sense (sampled_stability): a saturating drive would otherwise let an
// unstable loop limit-cycle at a finite cost.
template <ClosedLoop L, class Policy, class Constraint = no_constraint>
    requires TunablePid<typename L::controller_type> && Optimizer<Policy, detail::probe_objective, 3>
[[nodiscard]] auto tune(const L& loop, const horizon<double>& h, const Policy& policy, const vector<double, 3>& lower,
                        const vector<double, 3>& upper, tune_options opt = {}, Constraint feasible = {}) {
    h.validate();
    const auto cost = [h](const auto& l) { return ise(l, h); };
    if constexpr (LinearPlant<typename L::plant_type> && L::plant_type::inputs == 1) {
        const both_constraints<sampled_stability, Constraint> c{sampled_stability{h.dt}, feasible};
        return detail::tune_impl<true>(loop, cost, policy, lower, upper, opt, c);
    } else {
        return detail::tune_impl<true>(loop, cost, policy, lower, upper, opt, feasible);
    }
}

}  // namespace sloop
