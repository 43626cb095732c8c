#pragma once
// closed_loop(reference, controller, [drive,] plant): the composition of a
// reference, a digital controller, a static drive chain and a plant into one
// statically sized loop value. The sizes are checked here, once, with a
// sentence, so that a mismatch never surfaces inside a kernel; the blocks'
// parameters are checked here too (validate()), and again once at the start
// of every run, never per step.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>

#include <type_traits>
#include <utility>

namespace sloop {

template <Reference R, Controller C, StaticBlock D, LoopPlant P>
struct closed_loop_t {
    static_assert(C::outputs == D::inputs,
                  "closed_loop: the controller's command count (Controller::outputs) must equal the "
                  "drive's input count (inputs of the drive block)");
    static_assert(D::outputs == P::inputs,
                  "closed_loop: the drive's output count must equal the plant's input count "
                  "(Plant::inputs)");
    static_assert(C::inputs == P::outputs,
                  "closed_loop: the controller must measure as many signals as the plant outputs "
                  "(Controller::inputs == Plant::outputs)");
    static_assert(P::outputs == 1,
                  "closed_loop: references are scalar, so the loop must have one measured output");

    using reference_type = R;
    using controller_type = C;
    using drive_type = D;
    using plant_type = P;
    // The scalar the loop runs in: a double plant driven by a controller on
    // an automatic-differentiation scalar runs on that scalar.
    using scalar_type = std::common_type_t<scalar_t<C>, scalar_t<D>, scalar_t<P>>;

    static constexpr int measured = P::outputs;  // signals the controller sees
    static constexpr int commands = C::outputs;  // controller outputs
    static constexpr int actuated = P::inputs;   // plant inputs after the drive

    R reference;
    C controller;
    D drive;
    P plant;

    // Every block that can check its parameters does (docs/errors.md):
    // std::invalid_argument naming the block, the parameter and its value.
    // A user's own block without validate() is taken as it is.
    void validate() const {
        detail::validate_if_able(reference);
        detail::validate_if_able(controller);
        detail::validate_if_able(drive);
        detail::validate_if_able(plant);
    }

    // The same loop with another controller (what tuning varies). Not
    // validated here: tuning builds one per evaluation, and run() checks.
    template <Controller C2>
    [[nodiscard]] closed_loop_t<R, C2, D, P> with_controller(C2 c) const {
        return {reference, std::move(c), drive, plant};
    }
    template <Reference R2>
    [[nodiscard]] closed_loop_t<R2, C, D, P> with_reference(R2 r) const {
        return {std::move(r), controller, drive, plant};
    }
    // The same loop around another plant of the same sizes (a sampled plant
    // of a Monte Carlo set, N plants in lanes); checked as closed_loop checks.
    template <LoopPlant P2>
    [[nodiscard]] closed_loop_t<R, C, D, P2> with_plant(P2 p) const {
        static_assert(P2::inputs == P::inputs && P2::outputs == P::outputs,
                      "with_plant: the new plant must have the inputs and outputs of the loop's plant");
        closed_loop_t<R, C, D, P2> l{reference, controller, drive, std::move(p)};
        detail::validate_if_able(l.plant);
        return l;
    }
};

namespace detail {

// The checks of closed_loop(...), one sentence each, in the order a reader
// would check them. They are static_asserts in the one overload that matches
// by arity rather than constraints, so that a wrong block is reported by what
// it lacks (the compiler's note names the missing part, e.g. HasOutputMap)
// and not as "no matching function" with every overload listed.
template <class R, class C, class P>
constexpr bool check_loop_blocks() {
    static_assert(Reference<R>,
                  "closed_loop: the first argument must be a Reference (scalar_type and value(t); see "
                  "docs/concepts/reference.md)");
    static_assert(Controller<C>,
                  "closed_loop: the second argument must be a Controller (scalar_type, sizes, state and "
                  "step(s, r, y, dt, range); see docs/concepts/controller.md)");
    // A block with a sample time is judged as a discrete plant, any other as
    // a continuous one, so that the note names the part it lacks.
    if constexpr (requires(const P& p) { p.dt; })
        static_assert(DiscretePlant<P>,
                      "closed_loop: the last argument, a plant with its own dt, must be a DiscretePlant "
                      "(next(x, u), output(x, u), dt; see docs/concepts/plant.md)");
    else
        static_assert(Plant<P>,
                      "closed_loop: the last argument must be a Plant (derivative(x, u), output(x, u)) or a "
                      "DiscretePlant (next(x, u), output(x, u), dt); see docs/concepts/plant.md");
    return Reference<R> && Controller<C> && (Plant<P> || DiscretePlant<P>);
}

// Blocks on different arithmetic types would run silently on the wider one
// (a float plant under a double PID runs in double). Automatic
// differentiation is not a different type: dual<double, N> runs on double.
template <class C, class D, class P>
constexpr void check_loop_scalars() {
    using p = real_scalar_t<scalar_t<P>>;
    if constexpr (!std::is_same_v<real_scalar_t<scalar_t<C>>, p>)
        static_assert(std::is_same_v<real_scalar_t<scalar_t<C>>, p>,
                      "closed_loop: the controller and the plant run on different arithmetic types (e.g. a float "
                      "plant under a double pid); build both on one type, e.g. plant.template cast<double>() or "
                      "pid<float>");
    else
        static_assert(std::is_same_v<real_scalar_t<scalar_t<D>>, p>,
                      "closed_loop: the drive and the plant run on different arithmetic types; build the drive on "
                      "the plant's scalar, e.g. gain<float> for a float plant");
}

}  // namespace detail

template <class R, class C, class D, class P>
[[nodiscard]] auto closed_loop(R reference, C controller, D drive, P plant) {
    constexpr bool blocks = detail::check_loop_blocks<R, C, P>();
    static_assert(StaticBlock<D>,
                  "closed_loop: the third of four arguments, the drive, must be a StaticBlock (apply u -> v "
                  "and input_limits(); e.g. gain, saturation, series; see docs/concepts/static_block.md)");
    if constexpr (blocks && StaticBlock<D>) {
        detail::check_loop_scalars<C, D, P>();
        closed_loop_t<R, C, D, P> loop{std::move(reference), std::move(controller), std::move(drive),
                                       std::move(plant)};
        loop.validate();
        return loop;
    }
}

// Without a drive chain the command goes straight to the plant.
template <class R, class C, class P>
[[nodiscard]] auto closed_loop(R reference, C controller, P plant) {
    constexpr bool blocks = detail::check_loop_blocks<R, C, P>();
    if constexpr (blocks) {
        static_assert(C::outputs == P::inputs,
                      "closed_loop: without a drive the command goes straight to the plant, so the controller's "
                      "command count (Controller::outputs) must equal the plant's input count (Plant::inputs); "
                      "put a drive block between them with closed_loop(reference, controller, drive, plant)");
        using D = identity<scalar_t<C>, C::outputs>;
        detail::check_loop_scalars<C, D, P>();
        closed_loop_t<R, C, D, P> loop{std::move(reference), std::move(controller), D{}, std::move(plant)};
        loop.validate();
        return loop;
    }
}

namespace detail {
template <class L>
concept ClosedLoopValue = requires {
    typename L::reference_type;
    typename L::controller_type;
    typename L::drive_type;
    typename L::plant_type;
} && std::is_same_v<L, closed_loop_t<typename L::reference_type, typename L::controller_type,
                                     typename L::drive_type, typename L::plant_type>>;
}  // namespace detail

// A closed_loop(...) value, whatever its cv- and reference qualifiers.
template <class L>
concept ClosedLoop = detail::ClosedLoopValue<std::remove_cvref_t<L>>;

}  // namespace sloop
