#pragma once
// Observer-based state feedback with integral action, run once per sample:
//   e[k]    = r[k] - y[k]
//   u[k]    = -K xh[k] + Ki z[k]
//   z[k+1]  = z[k] + dt e[k]                       (forward Euler, as pid)
//   xh[k+1] = Ad xh[k] + Bd u[k] + L (y[k] - C xh[k])   (predictor observer)
// on the plant's sampled model (Ad, Bd, C). With K and Ki from dlqr on the
// model augmented by the integrator and L from kalman_gain it is the LQG
// tracking controller (lqg_tracking below); any other K, Ki, L (pole
// placement, a Luenberger observer) fits the same block.

#include <sloop/blocks/state_space.hpp>
#include <sloop/control/lqr.hpp>
#include <sloop/core/concepts.hpp>

#include <stdexcept>

namespace sloop {

template <class S, int Nx>
struct state_feedback {
    using scalar_type = S;
    static constexpr int inputs = 1, outputs = 1;
    static constexpr int states = Nx;
    matrix<S, Nx, Nx> Ad = matrix<S, Nx, Nx>::Zero();  // the model, sampled at the loop's dt
    matrix<S, Nx, 1> Bd = matrix<S, Nx, 1>::Zero();
    matrix<S, 1, Nx> C = matrix<S, 1, Nx>::Zero();
    matrix<S, 1, Nx> K = matrix<S, 1, Nx>::Zero();   // state gain
    S ki = S(0);                                     // integral gain
    matrix<S, Nx, 1> L = matrix<S, Nx, 1>::Zero();  // observer gain

    struct state_type {
        vector<S, Nx> xh = vector<S, Nx>::Zero();
        S z = S(0);
    };
    [[nodiscard]] state_type initial_state() const { return {}; }

    [[nodiscard]] vector<S, 1> step(state_type& s, const vector<S, 1>& r, const vector<S, 1>& y, S dt,
                                    const limits<S, 1>&) const {
        const S e = r(0) - y(0);
        const S u = -(K * s.xh)(0) + ki * s.z;
        const S innovation = y(0) - (C * s.xh)(0);
        s.z += dt * e;
        s.xh = Ad * s.xh + Bd * u + L * innovation;
        return vector<S, 1>::Constant(u);
    }

    void validate() const {
        detail::require_finite_entries("state_feedback", "Ad", Ad, "a finite entry (the model's state matrix)");
        detail::require_finite_entries("state_feedback", "Bd", Bd, "a finite entry (the model's input matrix)");
        detail::require_finite_entries("state_feedback", "C", C, "a finite entry (the model's output matrix)");
        detail::require_finite_entries("state_feedback", "K", K, "a finite entry (the state gain)");
        detail::require_finite("state_feedback", "ki", ki, "a finite value (the integral gain)");
        detail::require_finite_entries("state_feedback", "L", L, "a finite entry (the observer gain)");
    }

    template <class T>
    [[nodiscard]] state_feedback<T, Nx> cast() const {
        return {Ad.template cast<T>(), Bd.template cast<T>(), C.template cast<T>(), K.template cast<T>(), T(ki),
                L.template cast<T>()};
    }
};

// The LQG tracking controller of a single-input single-output sampled model
// (what zoh(plant, dt) or identification returns): K and Ki minimize
// sum x'Qx + q_integral z^2 + r u^2 over the model augmented by the
// integral of the error (dlqr), L is the steady-state Kalman predictor for
// process noise W and measurement noise v (kalman_gain). The model must be
// sampled at the dt the loop runs at.
template <int Nx>
[[nodiscard]] state_feedback<double, Nx> lqg_tracking(const discrete_state_space<double, Nx, 1, 1>& model,
                                                      const matrix<double, Nx, Nx>& Q, double q_integral, double r,
                                                      const matrix<double, Nx, Nx>& W, double v) {
    model.validate();
    if (model.D(0, 0) != 0.0)
        throw std::invalid_argument("lqg_tracking: the model has feedthrough (D != 0); the observer of "
                                    "state_feedback assumes y = C x");
    constexpr int Na = Nx + 1;
    // Augmented: [x; z][k+1] = [Ad 0; -dt C 1] [x; z] + [Bd; -dt D] u.
    matrix<double, Na, Na> Aa = matrix<double, Na, Na>::Zero();
    matrix<double, Na, 1> Ba = matrix<double, Na, 1>::Zero();
    Aa.template topLeftCorner<Nx, Nx>() = model.A;
    Aa.template block<1, Nx>(Nx, 0) = -model.dt * model.C;
    Aa(Nx, Nx) = 1.0;
    Ba.template head<Nx>() = model.B;
    Ba(Nx) = -model.dt * model.D(0, 0);
    matrix<double, Na, Na> Qa = matrix<double, Na, Na>::Zero();
    Qa.template topLeftCorner<Nx, Nx>() = Q;
    Qa(Nx, Nx) = q_integral;
    const auto reg = dlqr<Na, 1>(Aa, Ba, Qa, matrix<double, 1, 1>::Constant(r));
    const auto obs = kalman_gain<Nx, 1>(model.A, model.C, W, matrix<double, 1, 1>::Constant(v));
    state_feedback<double, Nx> c;
    c.Ad = model.A;
    c.Bd = model.B;
    c.C = model.C;
    c.K = reg.K.template leftCols<Nx>();
    c.ki = -reg.K(0, Nx);  // u = -K_a [x; z] = -K x + ki z
    c.L = obs.L;
    return c;
}

}  // namespace sloop
