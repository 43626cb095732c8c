#pragma once
// The concepts every block satisfies: Plant, Controller, Reference and
// StaticBlock, each built from named parts so that a compiler error names the
// part that is missing rather than a line deep inside a kernel.

#include <sloop/core/types.hpp>

#include <concepts>
#include <type_traits>

namespace sloop {

// ---- parts shared by every block -------------------------------------------

template <class B>
concept HasScalar = requires { typename B::scalar_type; };

template <class B>
concept HasState = requires(const B& b) {
    typename B::state_type;
    { b.initial_state() } -> std::convertible_to<typename B::state_type>;
};

// Input and output counts are compile-time ints, as Eigen's dimensions are.
template <class B>
concept HasSignalSizes = requires {
    { B::inputs } -> std::convertible_to<int>;
    { B::outputs } -> std::convertible_to<int>;
} && (B::inputs > 0) && (B::outputs > 0);

template <class B>
using scalar_t = typename B::scalar_type;

// A block on scalar K: the block itself when it is already on K (no copy),
// else its cast<K>() (a loop runs on dual numbers for exact gradients).
template <class K, class T>
decltype(auto) cast_scalar(const T& block) {
    if constexpr (std::is_same_v<scalar_t<T>, K>) {
        return (block);
    } else {
        return block.template cast<K>();
    }
}

template <class B>
using input_t = vector<scalar_t<B>, B::inputs>;

template <class B>
using output_t = vector<scalar_t<B>, B::outputs>;

// ---- plants ----------------------------------------------------------------

template <class P>
concept HasStateCount = requires {
    { P::states } -> std::convertible_to<int>;
} && (P::states >= 0);

// Output equation y = h(x, u).
template <class P>
concept HasOutputMap = requires(const P& p, const typename P::state_type& x, const input_t<P>& u) {
    { p.output(x, u) } -> std::convertible_to<output_t<P>>;
};

// Continuous-time dynamics dx/dt = f(x, u); a nonlinear plant is advanced by
// a fixed-step integrator between controller samples.
template <class P>
concept HasDynamics = requires(const P& p, const typename P::state_type& x, const input_t<P>& u) {
    { p.derivative(x, u) } -> std::convertible_to<typename P::state_type>;
};

template <class P>
concept Plant = HasScalar<P> && HasSignalSizes<P> && HasStateCount<P> && HasState<P> &&
                HasOutputMap<P> && HasDynamics<P>;

// A fixed-size Eigen matrix of exactly R x C: a concept on the declared
// type, not on convertibility (Eigen converts any size to any size and only
// asserts at run time).
template <class M, int R, int C>
concept MatrixOfSize = requires {
    { std::remove_cvref_t<M>::RowsAtCompileTime } -> std::convertible_to<int>;
    { std::remove_cvref_t<M>::ColsAtCompileTime } -> std::convertible_to<int>;
} && (std::remove_cvref_t<M>::RowsAtCompileTime == R) && (std::remove_cvref_t<M>::ColsAtCompileTime == C);

// A linear plant exposes its matrices, which lets the loop advance it exactly
// (zero-order hold) and lets analysis form the closed loop in closed form.
// Each is checked for its size by name, so that a B of the wrong height is
// reported here as HasInputMatrix, not deep inside a stepper.
template <class P>
concept HasStateMatrix = requires(const P& p) {
    { p.A } -> MatrixOfSize<P::states, P::states>;
};
template <class P>
concept HasInputMatrix = requires(const P& p) {
    { p.B } -> MatrixOfSize<P::states, P::inputs>;
};
template <class P>
concept HasOutputMatrix = requires(const P& p) {
    { p.C } -> MatrixOfSize<P::outputs, P::states>;
};
template <class P>
concept HasFeedthroughMatrix = requires(const P& p) {
    { p.D } -> MatrixOfSize<P::outputs, P::inputs>;
};
template <class P>
concept HasStateSpaceMatrices =
    HasStateMatrix<P> && HasInputMatrix<P> && HasOutputMatrix<P> && HasFeedthroughMatrix<P> && requires(const P& p) {
        { p.A } -> std::convertible_to<matrix<scalar_t<P>, P::states, P::states>>;
        { p.B } -> std::convertible_to<matrix<scalar_t<P>, P::states, P::inputs>>;
        { p.C } -> std::convertible_to<matrix<scalar_t<P>, P::outputs, P::states>>;
        { p.D } -> std::convertible_to<matrix<scalar_t<P>, P::outputs, P::inputs>>;
    };

template <class P>
concept LinearPlant = Plant<P> && HasStateSpaceMatrices<P>;

// A discrete-time plant x[k+1] = f(x[k], u[k]), y[k] = h(x[k], u[k]) at its
// own sample time dt (what identification returns): a loop running at that
// sample time advances it exactly, one next() per controller sample.
template <class P>
concept HasDiscreteDynamics = requires(const P& p, const typename P::state_type& x, const input_t<P>& u) {
    { p.next(x, u) } -> std::convertible_to<typename P::state_type>;
    { p.dt } -> std::convertible_to<scalar_t<P>>;
};

template <class P>
concept DiscretePlant = HasScalar<P> && HasSignalSizes<P> && HasStateCount<P> && HasState<P> &&
                        HasOutputMap<P> && HasDiscreteDynamics<P>;

template <class P>
concept LinearDiscretePlant = DiscretePlant<P> && HasStateSpaceMatrices<P>;

// What a closed loop can hold: a continuous plant (advanced between samples
// by zero-order hold or an integrator) or a discrete one at the loop's dt.
template <class P>
concept LoopPlant = Plant<P> || DiscretePlant<P>;

// ---- controllers -----------------------------------------------------------

// One sample of a digital controller: from reference r and measurement y,
// emit the command and advance the internal state; `range` is where the
// drive chain acts linearly on that command (for anti-windup).
template <class C>
concept HasControlStep = requires(const C& c, typename C::state_type& s, const input_t<C>& r, const input_t<C>& y, scalar_t<C> dt,
                                  const limits<scalar_t<C>, C::outputs>& range) {
    { c.step(s, r, y, dt, range) } -> std::convertible_to<output_t<C>>;
};

// Controllers take reference and measurement of the same size (inputs) and
// produce the command (outputs).
template <class C>
concept Controller = HasScalar<C> && HasSignalSizes<C> && HasState<C> && HasControlStep<C>;

// ---- references ------------------------------------------------------------

template <class R>
concept HasValueAt = requires(const R& r, scalar_t<R> t) {
    { r.value(t) } -> std::convertible_to<scalar_t<R>>;
};

template <class R>
concept Reference = HasScalar<R> && HasValueAt<R>;

// ---- static blocks (gain, saturation, their series) -------------------------

template <class B>
concept HasApply = requires(const B& b, const input_t<B>& u) {
    { b(u) } -> std::convertible_to<output_t<B>>;
};

template <class B>
concept HasInputLimits = requires(const B& b) {
    { b.input_limits() } -> std::convertible_to<limits<scalar_t<B>, B::inputs>>;
};

template <class B>
concept StaticBlock = HasScalar<B> && HasSignalSizes<B> && HasApply<B> && HasInputLimits<B>;

// A static block that is linear (a gain): what analysis of a linear loop needs.
template <class B>
concept LinearStaticBlock = StaticBlock<B> && requires(const B& b) {
    { b.linear_map() } -> std::convertible_to<matrix<scalar_t<B>, B::outputs, B::inputs>>;
};

}  // namespace sloop
