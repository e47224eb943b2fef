// SPDX-License-Identifier: MIT
// The protocols `granulartriax run` can run, one per confinement policy, by the name the config's
// confine.model gives: with_protocol() maps the name to a complete triaxial_protocol type once,
// and everything downstream is a template over it.
#pragma once

#include <granulartriax/confinement/follower_pressure.hpp>
#include <granulartriax/confinement/radial_body_force.hpp>
#include <granulartriax/confinement/servo_cylinder.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <cstddef>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace granulartriax::tool {

/// A confinement policy and the name configs give it.
template <class Confinement>
struct named_confinement {
  using type = Confinement;
  const char* name;
};

/// Every confinement the tool offers, in the order --help lists them.
inline constexpr std::tuple confinements{
    named_confinement<confinement::radial_body_force>{"radial_body_force"},
    named_confinement<confinement::follower_pressure>{"follower_pressure"},
    named_confinement<confinement::servo_cylinder>{"servo_cylinder"}};

/// The names of confinements, in order.
inline std::vector<std::string> confinement_names() {
  return std::apply([](const auto&... c) { return std::vector<std::string>{c.name...}; }, confinements);
}

/// The protocol the tool runs with confinement `C` (the paper's membrane and bond law).
template <class C>
using protocol_with = triaxial::triaxial_protocol<C>;

/// Calls `f(std::type_identity<P>{})` with P the protocol of the confinement named `name` and
/// returns what it returns (the same type for every protocol). Throws config_error naming
/// confine.model on an unknown name.
template <std::size_t I = 0, class F>
auto with_protocol(const std::string& name, F&& f)
    -> decltype(f(std::type_identity<protocol_with<confinement::radial_body_force>>{})) {
  if constexpr (I == std::tuple_size_v<std::decay_t<decltype(confinements)>>) {
    throw config_error("confine.model: unknown confinement \"" + name + "\"");
  } else {
    using C = typename std::decay_t<decltype(std::get<I>(confinements))>::type;
    if (name == std::get<I>(confinements).name) return f(std::type_identity<protocol_with<C>>{});
    return with_protocol<I + 1>(name, std::forward<F>(f));
  }
}

}  // namespace granulartriax::tool
