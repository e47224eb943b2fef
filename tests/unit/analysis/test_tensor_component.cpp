// SPDX-License-Identifier: MIT
// Tests of analysis/tensor_component.hpp: names, parsing, extraction.
#include <granulartriax/analysis/tensor_component.hpp>

#include <catch2/catch.hpp>

#include <vector>

using namespace granulartriax;
using analysis::tensor_component;

TEST_CASE("tensor components by name", "[analysis][tensor_component]") {
  mat3 t;
  t << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  CHECK(analysis::component(t, tensor_component::xx) == 1);
  CHECK(analysis::component(t, tensor_component::yy) == 5);
  CHECK(analysis::component(t, tensor_component::zz) == 9);
  CHECK(analysis::component(t, tensor_component::xy) == 2);
  CHECK(analysis::component(t, tensor_component::yz) == 6);
  CHECK(analysis::component(t, tensor_component::zx) == 7);
  for (const auto c : analysis::all_tensor_components)
    CHECK(analysis::parse_tensor_component(analysis::name(c)) == c);
  CHECK(analysis::parse_tensor_component("E_zx") == tensor_component::zx);
  CHECK(analysis::parse_tensor_component("xz") == tensor_component::zx);
  CHECK(analysis::parse_tensor_component("Eyx") == tensor_component::xy);
  CHECK_FALSE(analysis::parse_tensor_component("zxx"));
  CHECK_FALSE(analysis::parse_tensor_component("ab"));
  const std::vector<mat3> v{t, 2 * t};
  CHECK(analysis::component_values(v, tensor_component::zx) == std::vector<real>{7, 14});
}
