#pragma once
// The sampled-data recursion every loop kernel shares (architecture.md,
// meaning 2): at t_k = k dt the controller reads r(t_k) and the measurement,
// emits a command, the drive shapes it, and the plant advances over [t_k,
// t_k + dt) with that input held. An observer sees each sample. Fixed-size
// state only: no allocation, no virtual call.

#include <sloop/loop/closed_loop.hpp>
#include <sloop/sim/horizon.hpp>
#include <sloop/sim/stepper.hpp>

namespace sloop {

template <class K, int Ny, int Nc, int Nu>
struct sample {
    long long k;
    K t;
    const vector<K, Ny>& r;
    const vector<K, Ny>& y;
    const vector<K, Nc>& u;  // controller command
    const vector<K, Nu>& v;  // drive output, the plant's input
    const vector<K, Ny>& e;  // r - y
};

template <class L>
using sample_t = sample<typename L::scalar_type, L::measured, L::commands, L::actuated>;

struct run_options {
    rk4_options integrator{};
};

// Runs the loop over the horizon; obs(sample) is called once per sample.
// Returns false (and stops) as soon as the error is no longer finite (on
// lanes<T, N>: in no lane).
// Throws std::invalid_argument for a bad block parameter or horizon.
template <ClosedLoop L, class Observer>
bool run(const L& loop, const horizon<double>& h, Observer&& obs, run_options opt = {}) {
    using K = typename L::scalar_type;
    constexpr int Ny = L::measured, Nc = L::commands, Nu = L::actuated;
    // Once per run, not per step: a loop built by with_controller() (tuning)
    // or by hand is held to the same parameter checks as closed_loop(...).
    loop.validate();
    const long long n = h.steps();
    const auto stepper = make_stepper<K>(loop.plant, h.dt, opt.integrator);
    const auto& controller = cast_scalar<K>(loop.controller);
    const auto& drive = cast_scalar<K>(loop.drive);
    // The limits on the drive's own scalar, then on K: the same values, and
    // lanes (N loops at once) never meet the drive's scalar checks.
    const auto own_range = loop.drive.input_limits();
    const limits<K, Nc> range{own_range.lower.template cast<K>(), own_range.upper.template cast<K>()};
    const K dt = K(h.dt);

    auto x = stepper.initial_state();
    auto cs = controller.initial_state();
    vector<K, Nu> v = vector<K, Nu>::Zero();
    vector<K, Ny> r;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * h.dt;
        r(0) = K(loop.reference.value(static_cast<scalar_t<typename L::reference_type>>(t)));
        const vector<K, Ny> y = stepper.output(x, v);
        const vector<K, Ny> e = r - y;
        // On lanes the run goes on while any lane is finite; a diverged
        // lane carries inf or NaN on its own and its cost says so.
        if (!any_lane(finite_mask(e(0)))) return false;
        const vector<K, Nc> u = controller.step(cs, r, y, dt, range);
        v = drive(u);
        obs(sample<K, Ny, Nc, Nu>{k, K(t), r, y, u, v, e});
        stepper.advance(x, v);
    }
    return true;
}

}  // namespace sloop
