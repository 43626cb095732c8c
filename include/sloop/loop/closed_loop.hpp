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

template <Reference R, Controller C, StaticBlock D, Plant P>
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
};

template <Reference R, Controller C, StaticBlock D, Plant P>
[[nodiscard]] closed_loop_t<R, C, D, P> closed_loop(R reference, C controller, D drive, P plant) {
    closed_loop_t<R, C, D, P> loop{std::move(reference), std::move(controller), std::move(drive), std::move(plant)};
    loop.validate();
    return loop;
}

// Without a drive chain the command goes straight to the plant.
template <Reference R, Controller C, Plant P>
[[nodiscard]] auto closed_loop(R reference, C controller, P plant) {
    using D = identity<scalar_t<C>, C::outputs>;
    closed_loop_t<R, C, D, P> loop{std::move(reference), std::move(controller), D{}, std::move(plant)};
    loop.validate();
    return loop;
}

template <class L>
concept ClosedLoop = requires {
    typename L::reference_type;
    typename L::controller_type;
    typename L::drive_type;
    typename L::plant_type;
} && std::is_same_v<std::remove_cvref_t<L>, closed_loop_t<typename L::reference_type, typename L::controller_type,
                                                          typename L::drive_type, typename L::plant_type>>;

}  // namespace sloop
