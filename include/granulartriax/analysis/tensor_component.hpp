// SPDX-License-Identifier: MIT
// The six independent components of a symmetric 3x3 tensor (a strain), by name.
#pragma once

#include <granulartriax/core/types.hpp>

#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace granulartriax::analysis {

/// A component of a symmetric tensor; zx is the paper's shear component E_zx (= E_xz).
enum class tensor_component { xx, yy, zz, xy, yz, zx };

/// The six components in the order of the strain output columns E_xx, E_yy, E_zz, E_xy, E_yz, E_zx.
inline constexpr std::array<tensor_component, 6> all_tensor_components{
    tensor_component::xx, tensor_component::yy, tensor_component::zz,
    tensor_component::xy, tensor_component::yz, tensor_component::zx};

/// "xx", "yy", "zz", "xy", "yz" or "zx".
[[nodiscard]] constexpr std::string_view name(tensor_component c) noexcept {
  switch (c) {
  case tensor_component::xx:
    return "xx";
  case tensor_component::yy:
    return "yy";
  case tensor_component::zz:
    return "zz";
  case tensor_component::xy:
    return "xy";
  case tensor_component::yz:
    return "yz";
  case tensor_component::zx:
    return "zx";
  }
  return "?";
}

/// Row and column of the component in the tensor (the upper or lower one, as named).
[[nodiscard]] constexpr std::array<int, 2> indices(tensor_component c) noexcept {
  switch (c) {
  case tensor_component::xx:
    return {0, 0};
  case tensor_component::yy:
    return {1, 1};
  case tensor_component::zz:
    return {2, 2};
  case tensor_component::xy:
    return {0, 1};
  case tensor_component::yz:
    return {1, 2};
  case tensor_component::zx:
    return {2, 0};
  }
  return {0, 0};
}

/// The component named `s`: one of xx, yy, zz, xy, yz, zx, or the same indices swapped (yx, zy,
/// xz), optionally prefixed by "E_" or "E"; empty for anything else.
[[nodiscard]] constexpr std::optional<tensor_component> parse_tensor_component(std::string_view s) noexcept {
  if (s.starts_with("E_"))
    s.remove_prefix(2);
  else if (s.starts_with("E"))
    s.remove_prefix(1);
  if (s.size() != 2) return std::nullopt;
  for (const auto c : all_tensor_components) {
    const std::string_view n = name(c);
    if (s == n || (s[0] == n[1] && s[1] == n[0])) return c;
  }
  return std::nullopt;
}

/// Component `c` of `t`.
[[nodiscard]] inline real component(const mat3& t, tensor_component c) {
  const auto [i, j] = indices(c);
  return t(i, j);
}

/// Component `c` of every tensor of `t`, in order (NaN tensors give NaN).
[[nodiscard]] inline std::vector<real> component_values(std::span<const mat3> t, tensor_component c) {
  std::vector<real> out;
  out.reserve(t.size());
  for (const auto& m : t) out.push_back(component(m, c));
  return out;
}

}  // namespace granulartriax::analysis
