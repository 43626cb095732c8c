#pragma once
// tune(loop, h, policy, lower, upper): the PID gains (kp, ki, kd) of a loop
// that minimize a cost -- the sampled ISE over h by default, or any user
// cost of the loop (an exact ISE) -- inside box bounds, searched by any
// Optimizer policy in a scaled space, never returning a loop whose cost is
// +inf or that a user constraint (a stability test) rejects.

#include <sloop/control/pid.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/core/tunable.hpp>
#include <sloop/optim/concepts.hpp>
#include <sloop/tune/gain_scaling.hpp>
#include <sloop/tune/sampled_stability.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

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
    C controller;               // the start controller with the tuned parameters
    double cost = 0.0;          // cost of the tuned loop, in the cost's units
    double start_cost = 0.0;    // cost of the start parameters (the loop's, clamped into the bounds; +inf if infeasible)
    long evaluations = 0;       // cost evaluations, the start's included
    double seconds = 0.0;       // wall time of the whole tuning
    bool converged = false;     // the policy's verdict
    stop_reason reason = stop_reason::tolerance;
};

// The shape tune took before Tunable: public kp, ki, kd and cast<T>(). Such a
// controller is tuned over (kp, ki, kd) as before.
template <class C>
concept TunablePid = requires(const C& c) {
    c.kp;
    c.ki;
    c.kd;
    c.template cast<double>();
};

// What tune accepts: a Tunable controller, or one of the older TunablePid shape.
template <class C>
concept TunableController = Tunable<C> || TunablePid<C>;

namespace detail {

// One access to the parameters of either shape.
template <class C>
struct tunable_access;

template <Tunable C>
struct tunable_access<C> {
    static constexpr int count = C::parameter_count;
    static vector<double, count> values(const C& c) {
        const auto p = c.parameters();
        vector<double, count> v;
        for (int i = 0; i < count; ++i) v(i) = value_of(p(i));
        return v;
    }
    template <class S>
    static auto with(const C& c, const vector<S, count>& p) {
        return c.with_parameters(p);
    }
};

template <class C>
    requires(!Tunable<C> && TunablePid<C>)
struct tunable_access<C> {
    static constexpr int count = 3;
    static vector<double, 3> values(const C& c) {
        return vector<double, 3>(value_of(c.kp), value_of(c.ki), value_of(c.kd));
    }
    template <class S>
    static auto with(const C& c, const vector<S, 3>& p) {
        auto r = c.template cast<S>();
        r.kp = p(0);
        r.ki = p(1);
        r.kd = p(2);
        return r;
    }
};

template <class L>
using tuned_access = tunable_access<typename L::controller_type>;

template <class L>
using tuned_controller_t =
    decltype(tuned_access<L>::with(std::declval<const L&>().controller, vector<double, tuned_access<L>::count>{}));

}  // namespace detail

// The bounds' type for a loop: one entry per tunable parameter of its controller.
template <class L>
using parameter_vector = vector<double, detail::tuned_access<L>::count>;

// A cost that also evaluates many parameter vectors of the loop's
// controller in one call (parallel/batch.hpp's batched(cost) does, in SIMD
// lanes and threads): a population policy then evaluates a generation as
// one batch through the tuning objective's evaluate_batch.
template <class Cost, class L>
concept ControllerBatchCost = requires(const Cost& c, const L& l, std::span<const parameter_vector<L>> ps,
                                       std::span<double> out) { c.evaluate_controllers(l, ps, out); };

namespace detail {

// Scaled parameters -> the normalized cost J / J_start, on any scalar.
template <class L, class Cost, class Constraint>
struct gain_objective {
    static constexpr int N = tuned_access<L>::count;
    const L& loop;
    const Cost& cost;
    const Constraint& feasible;
    const gain_map<N>& map;
    double scale;

    template <class S>
    [[nodiscard]] auto controller(const vector<S, N>& g) const {
        return tuned_access<L>::with(loop.controller, g);
    }

    template <class S>
    [[nodiscard]] S operator()(const vector<S, N>& z) const {
        const vector<S, N> g = map.to_gains(z);
        const double inf = std::numeric_limits<double>::infinity();
        vector<double, N> gv;
        for (int i = 0; i < N; ++i) gv(i) = value_of(g(i));
        // A policy's non-finite trial point is a rejected candidate, not a
        // bad user parameter: the loop's checks would throw on it.
        if (!all_finite(gv)) return S(inf);
        if (!feasible(loop.with_controller(controller(gv)))) return S(inf);
        const S j = cost(loop.with_controller(controller(g)));
        if (!is_finite(j)) return S(inf);
        return j / scale;
    }

    // The same values for many points, the feasible ones costed in one call.
    void evaluate_batch(std::span<const vector<double, N>> zs, std::span<double> values) const
        requires ControllerBatchCost<Cost, L>
    {
        const double inf = std::numeric_limits<double>::infinity();
        std::vector<vector<double, N>> gains;
        std::vector<std::size_t> where;
        gains.reserve(zs.size());
        where.reserve(zs.size());
        for (std::size_t i = 0; i < zs.size(); ++i) {
            const vector<double, N> g = map.to_gains(zs[i]);
            values[i] = inf;
            if (!all_finite(g) || !feasible(loop.with_controller(controller(g)))) continue;
            gains.push_back(g);
            where.push_back(i);
        }
        std::vector<double> j(gains.size());
        cost.evaluate_controllers(loop, std::span<const vector<double, N>>(gains), std::span<double>(j));
        for (std::size_t k = 0; k < j.size(); ++k) values[where[k]] = std::isfinite(j[k]) ? j[k] / scale : inf;
    }
};

template <class L, class Cost, class Constraint>
struct value_only_objective {
    static constexpr int N = tuned_access<L>::count;
    gain_objective<L, Cost, Constraint> inner;
    [[nodiscard]] double operator()(const vector<double, N>& z) const { return inner(z); }
    void evaluate_batch(std::span<const vector<double, N>> zs, std::span<double> values) const
        requires ControllerBatchCost<Cost, L>
    {
        inner.evaluate_batch(zs, values);
    }
};

// Generic: the objective is offered on every scalar (dual numbers included).
template <bool Generic, class L, class Cost, class Constraint, class Policy>
auto tune_impl(const L& loop, const Cost& cost, const Policy& policy, const parameter_vector<L>& lower,
               const parameter_vector<L>& upper, const tune_options& opt, const Constraint& feasible) {
    using C = tuned_controller_t<L>;
    constexpr int N = tuned_access<L>::count;
    using vec = vector<double, N>;
    const auto start_time = std::chrono::steady_clock::now();
    // The start loop is the user's: its blocks (start gains, tf, limits) are
    // checked once here, so a bad one is an error and not a cost of +inf.
    loop.validate();
    const gain_map<N> map(lower, upper, opt.scaling);
    const box<N> zbox = map.scaled_box();

    const vec g0 = tuned_access<L>::values(loop.controller);
    const gain_objective<L, Cost, Constraint> unit{loop, cost, feasible, map, 1.0};

    // The start: the loop's gains clamped into the bounds. When those are
    // infeasible (unstable once sampled, say), walk from them towards the
    // lower corner of the box (gains shrinking), then try the centre.
    long evaluations = 0;
    vec z0 = map.to_scaled(g0);
    const double j_start = unit(z0);
    ++evaluations;
    double j0 = j_start;
    const auto usable = [](double j) { return std::isfinite(j) && j > 0.0; };
    for (int k = 1; k <= 12 && !usable(j0); ++k) {
        const vec z = zbox.lower + (map.to_scaled(g0) - zbox.lower) * std::pow(0.5, k);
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
        const vec g = map.to_gains(vec(r.x));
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
    requires TunableController<typename L::controller_type> &&
             Optimizer<Policy, detail::probe_objective, detail::tuned_access<L>::count> &&
             (!std::is_same_v<Cost, horizon<double>>)
[[nodiscard]] auto tune(const L& loop, const Cost& cost, const Policy& policy, const parameter_vector<L>& lower,
                        const parameter_vector<L>& upper, tune_options opt = {}, Constraint feasible = {}) {
    return detail::tune_impl<true>(loop, cost, policy, lower, upper, opt, feasible);
}

template <ClosedLoop L, class Cost, class Policy, class Constraint = no_constraint>
    requires TunableController<typename L::controller_type> &&
             Optimizer<Policy, detail::probe_objective, detail::tuned_access<L>::count>
[[nodiscard]] auto tune(const L& loop, const value_only_cost<Cost>& cost, const Policy& policy,
                        const parameter_vector<L>& lower, const parameter_vector<L>& upper, tune_options opt = {},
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

// Bounds of another size than the controller's parameter count: a sentence
// at compile time (an Eigen vector of any size converts to any other and
// would only assert at run time).
template <ClosedLoop L, class Cost, class Policy, class Lo, class Up, class... Rest>
    requires TunableController<typename L::controller_type> &&
             (Lo::RowsAtCompileTime != detail::tuned_access<L>::count ||
              Up::RowsAtCompileTime != detail::tuned_access<L>::count)
void tune(const L&, const Cost&, const Policy&, const Eigen::MatrixBase<Lo>&, const Eigen::MatrixBase<Up>&, Rest&&...) {
    static_assert(Lo::RowsAtCompileTime == detail::tuned_access<L>::count &&
                      Up::RowsAtCompileTime == detail::tuned_access<L>::count,
                  "tune: lower and upper must have one entry per tunable parameter of the loop's controller "
                  "(parameter_vector<L>: 3 for a pid, kp, ki, kd; C::parameter_count for a Tunable controller)");
}

// The sampled ISE over h (the benchmarked kernel), the paper's eq. 8. Around
// a linear plant (continuous, or discrete as identified) the sampled loop
// must also be stable in the small-signal
// sense (sampled_stability): a saturating drive would otherwise let an
// unstable loop limit-cycle at a finite cost.
template <ClosedLoop L, class Policy, class Constraint = no_constraint>
    requires TunableController<typename L::controller_type> &&
             Optimizer<Policy, detail::probe_objective, detail::tuned_access<L>::count>
[[nodiscard]] auto tune(const L& loop, const horizon<double>& h, const Policy& policy, const parameter_vector<L>& lower,
                        const parameter_vector<L>& upper, tune_options opt = {}, Constraint feasible = {}) {
    h.validate();
    const auto cost = [h](const auto& l) { return ise(l, h); };
    using P = typename L::plant_type;
    if constexpr ((LinearPlant<P> || LinearDiscretePlant<P>) && P::inputs == 1 &&
                  std::is_same_v<detail::tuned_controller_t<L>, pid<double>>) {
        const both_constraints<sampled_stability, Constraint> c{sampled_stability{h.dt}, feasible};
        return detail::tune_impl<true>(loop, cost, policy, lower, upper, opt, c);
    } else {
        return detail::tune_impl<true>(loop, cost, policy, lower, upper, opt, feasible);
    }
}

}  // namespace sloop
