// SPDX-License-Identifier: MIT
// The membrane calibration (paper section 3.2): the DEM stiffness of an 8 mm x 4 mm strip of the
// bonded lattice approaches the plane-stress theory of docs/membrane.md as the lattice is refined.
#include <granulartriax/material/presets.hpp>
#include <granulartriax/membrane/membrane.hpp>
#include <granulartriax/membrane/strip_tensile.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace granulartriax;

namespace {
membrane::strip_tensile_result pull(double particle_radius, double k_t = 150) {
  auto p = material::paper_table_1();
  membrane::strip_tensile_params q;
  q.strip.particle_radius = particle_radius;
  q.strip.material = p.membrane;
  q.law = {.normal_stiffness = 300, .tangential_stiffness = k_t};
  return membrane::strip_tensile(p.table, q);
}
}  // namespace

TEST_CASE("membrane strip: the DEM stiffness converges to E t W / L as r_m shrinks",
          "[numeric][membrane][strip]") {
  // E t = 2 sqrt(3) k_n (k_n + k_t) / (3 k_n + k_t) = 445.4 N/m for the paper's 300 and 150 N/m.
  std::vector<double> errors;
  for (double r : {0.5e-3, 0.25e-3, 0.125e-3, 0.0625e-3}) {
    const auto res = pull(r);
    const double error = res.stiffness / res.derived_stiffness - 1;
    const double nominal_error = res.stiffness / res.nominal_stiffness - 1;
    INFO("r_m = " << r * 1e3 << " mm: " << res.layout.particles << " particles, " << res.bonds
                  << " bonds; K = " << res.stiffness << " N/m, theory for the lattice's "
                  << res.layout.width * 1e3 << " x " << res.layout.gauge_length * 1e3 << " mm: "
                  << res.derived_stiffness << " N/m, for 4 x 8 mm: " << res.nominal_stiffness << " N/m");
    // At rest the two grips carry the same force: the strip has settled.
    CHECK(res.reaction == Approx(res.force).epsilon(1e-4));
    CHECK(res.extension == Approx(1e-3 * res.layout.gauge_length).epsilon(1e-9));
    // The pull curve is straight and quasi-static: its slope is the static stiffness.
    CHECK(res.loading_stiffness == Approx(res.stiffness).epsilon(0.01));
    CHECK(std::abs(error) < 0.03);
    errors.push_back(std::abs(error));
    if (r < 0.1e-3) CHECK(std::abs(nominal_error) < 0.03);  // the lattice fills 4 x 8 mm closely
  }
  // The edge effect shrinks with the lattice spacing.
  for (std::size_t k = 1; k < errors.size(); ++k) CHECK(errors[k] < errors[k - 1]);
  CHECK(errors.back() < 0.005);
}

TEST_CASE("membrane strip: the stiffness follows k_t as the theory says (nu from 1/3 to 0)",
          "[numeric][membrane][strip]") {
  for (double k_t : {0.0, 75.0, 300.0}) {
    const auto res = pull(0.125e-3, k_t);
    INFO("k_t = " << k_t << " N/m: K = " << res.stiffness << " N/m, theory " << res.derived_stiffness
                  << " N/m");
    CHECK(res.stiffness == Approx(res.derived_stiffness).epsilon(0.03));
  }
}
