// SPDX-License-Identifier: MIT
// Specimen builders: counts by count, mass and height against hand computation; layers in order
// and without overlap; bad layers rejected naming the parameter.
#include <granulartriax/confinement/radial_body_force.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/triaxial/specimen.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;
using triaxial::amount_basis;
using paper_protocol = triaxial::triaxial_protocol<confinement::radial_body_force>;

TEST_CASE("plan_specimen turns count, mass and height into particle counts") {
  const auto paper = material::paper_table_1();
  const real pi = std::numbers::pi;
  triaxial::specimen_params p;
  p.material = paper.glass;
  p.layers = {{.diameter = 5e-3, .share = 0.5}, {.diameter = 3e-3, .share = 0.5}};

  p.basis = amount_basis::count;
  p.amount = 1000;
  auto plan = triaxial::plan_specimen(p, paper.table);
  REQUIRE(plan.size() == 2);
  CHECK(plan[0].count == 500);
  CHECK(plan[1].count == 500);

  p.basis = amount_basis::mass;
  p.amount = 0.5;  // kg: 0.25 kg of each; a 3 mm bead weighs 2500 pi/6 (3e-3)^3 = 3.534e-5 kg
  plan = triaxial::plan_specimen(p, paper.table);
  CHECK(plan[1].count == static_cast<std::size_t>(std::llround(0.25 / (2500 * pi / 6 * 27e-9))));
  CHECK(plan[0].count == static_cast<std::size_t>(std::llround(0.25 / (2500 * pi / 6 * 125e-9))));

  p.basis = amount_basis::height;
  p.amount = 0.08;  // 40 mm of each at packing fraction 0.6 in a 19 mm mould
  plan = triaxial::plan_specimen(p, paper.table);
  const real layer_volume = pi * 0.019 * 0.019 * 0.04 * 0.6;
  CHECK(plan[1].count == static_cast<std::size_t>(std::llround(layer_volume / (pi / 6 * 27e-9))));
}

TEST_CASE("a size distribution uses the mean volume of its diameters") {
  // Diameters uniform in [a, b]: E[d^3] = (b^4 - a^4) / (4 (b - a)).
  const real a = 2e-3, b = 4e-3;
  CHECK(triaxial::mean_sphere_volume(a, b) == Approx(std::numbers::pi / 6 * (256e-12 - 16e-12) / (4 * 2e-3)));
  CHECK(triaxial::mean_sphere_volume(a, a) == Approx(std::numbers::pi / 6 * 8e-9));
}

TEST_CASE("insert_specimen stacks the layers bottom to top without overlap, inside the mould") {
  const auto paper = material::paper_table_1();
  triaxial::specimen_params p;
  p.material = paper.glass;
  p.basis = amount_basis::count;
  p.amount = 400;
  p.mould_radius = 0.01;
  p.layers = {{.diameter = 4e-3, .share = 0.5}, {.diameter = 2e-3, .diameter_max = 3e-3, .share = 0.5}};
  const auto ps = triaxial::insert_specimen(p, paper.table);
  REQUIRE(ps.size() == 400);
  real top_of_bottom = 0, bottom_of_top = 1e9;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto& q = ps[i];
    CHECK(std::hypot(q.position.x(), q.position.y()) + q.radius <= p.mould_radius);
    CHECK(q.position.z() - q.radius >= 0);
    if (q.species == 0) {
      CHECK(q.radius == 2e-3);
      top_of_bottom = std::max(top_of_bottom, q.position.z() + q.radius);
    } else {
      CHECK(q.radius >= 1e-3);
      CHECK(q.radius <= 1.5e-3);
      bottom_of_top = std::min(bottom_of_top, q.position.z() - q.radius);
    }
    for (std::size_t j = 0; j < i; ++j)
      REQUIRE((q.position - ps[j].position).norm() > q.radius + ps[j].radius);
  }
  CHECK(bottom_of_top > top_of_bottom);
}

TEST_CASE("bad specimens are rejected, naming the parameter") {
  const auto paper = material::paper_table_1();
  triaxial::specimen_params p;
  p.material = paper.glass;
  p.layers = {{.diameter = 3e-3, .share = 0.7}, {.diameter = 5e-3, .share = 0.7}};
  CHECK_THROWS_WITH(triaxial::plan_specimen(p, paper.table), Catch::Contains("shares add up to 1.4"));
  p.layers = {{.diameter = -3e-3}};
  CHECK_THROWS_WITH(triaxial::plan_specimen(p, paper.table),
                    Catch::Contains("layer 1: diameter must be positive"));
  p.layers = {{.diameter = 3e-3, .diameter_max = 2e-3}};
  CHECK_THROWS_WITH(triaxial::plan_specimen(p, paper.table), Catch::Contains("diameter_max"));
  p.layers = {};
  CHECK_THROWS_WITH(triaxial::plan_specimen(p, paper.table), Catch::Contains("layers is empty"));
  p.layers = {{.diameter = 3e-3}};
  p.amount = 0;
  CHECK_THROWS_WITH(triaxial::plan_specimen(p, paper.table), Catch::Contains("amount must be positive"));
}

TEST_CASE("triaxial_protocol: max_overlap reaches the simulation, and a value outside (0, 1) is refused") {
  triaxial::triaxial_params p;
  p.max_overlap = 0.3;
  const paper_protocol test(p);
  CHECK(test.sim().params().max_overlap == 0.3);
  for (const double bad : {0.0, 1.0, -0.1, std::nan("")}) {
    p.max_overlap = bad;
    CHECK_THROWS_WITH(paper_protocol(p), Catch::Contains("max_overlap must lie in (0, 1)"));
  }
}
