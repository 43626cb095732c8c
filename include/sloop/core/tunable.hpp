#pragma once
// Tunable: a controller whose tunable parameters form a fixed-size vector.
// It says how many there are (parameter_count), reads them (parameters())
// and builds the same controller with other values on any scalar
// (with_parameters(v)), dual numbers included, which is what lets tune
// differentiate a cost through the controller exactly. pid models it with
// (kp, ki, kd); a user's controller models it with its own parameters
// (docs/extending.md, docs/concepts/tunable.md).

#include <sloop/core/concepts.hpp>
#include <sloop/core/dual.hpp>

#include <concepts>
#include <type_traits>

namespace sloop {

template <class C>
concept HasParameters = requires(const C& c) {
    { C::parameter_count } -> std::convertible_to<int>;
    { c.parameters() } -> std::convertible_to<vector<scalar_t<C>, C::parameter_count>>;
} && (C::parameter_count > 0);

// with_parameters on scalar T gives a controller on T.
template <class C, class T>
concept HasParametersOn = HasParameters<C> && requires(const C& c, const vector<T, C::parameter_count>& v) {
    { c.with_parameters(v) } -> Controller;
    requires std::same_as<scalar_t<std::remove_cvref_t<decltype(c.with_parameters(v))>>, T>;
};

template <class C>
concept Tunable = Controller<C> && HasParameters<C> && HasParametersOn<C, double> &&
                  HasParametersOn<C, dual<double, C::parameter_count>>;

template <Tunable C>
inline constexpr int parameter_count_v = C::parameter_count;

}  // namespace sloop
