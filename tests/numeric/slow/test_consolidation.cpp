// SPDX-License-Identifier: MIT
// The consolidated specimen against statics: at rest, the bottom platen, the mould and the top
// platen together carry the grains' weight, and the mould's share, friction, is at most the
// wall friction coefficient of Table 1 (0.1, glass on plate) times the mould's radial load (the
// bound of Janssen's analysis). The densified pour (pour_friction_scale) ends with Table 1's
// friction restored. Seconds each in a release build: not repeated under the sanitizers.
#include <granulartriax/confinement/radial_body_force.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;

namespace {

/// A small specimen (3 mm beads, 10 mm mould radius, about 20 mm high), glass softened 100x.
triaxial::triaxial_params small_specimen(real pour_friction_scale) {
  triaxial::triaxial_params p;
  p.specimen.mould_radius = 10e-3;
  p.specimen.amount = 20e-3;
  p.specimen.seed = 3;
  p.youngs_scale = 0.01;
  p.pour = {.energy_ratio = 1e-4, .min_time = 0.05, .max_time = 2.0, .check_every = 100};
  p.platen_settle = {.energy_ratio = 1e-4, .min_time = 0.01, .max_time = 1.0, .check_every = 100};
  p.pour_friction_scale = pour_friction_scale;
  p.threads = 1;
  return p;
}

}  // namespace

TEST_CASE("consolidated specimen: the walls carry the weight, the mould at most 0.1 times its radial load") {
  const real scale = GENERATE(1.0, 0.35);
  CAPTURE(scale);
  const auto p = small_specimen(scale);
  triaxial::triaxial_protocol<confinement::radial_body_force> t(p);
  t.consolidate();
  const auto& m = t.summary();
  const auto& s = t.sim().particles();
  real weight = 0;  // [N], from the grains' radii and the density of glass in Table 1
  for (std::size_t i = 0; i < s.size(); ++i)
    weight += 2500 * 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[i], 3) * 9.81;
  const real R = p.specimen.mould_radius;
  const real bottom = m.consolidated_axial_stress * std::numbers::pi * R * R;                      // [N]
  const real radial = m.consolidated_radial_stress * 2 * std::numbers::pi * R * m.initial_height;  // [N]
  // The walls' loads are the grains' forces on them: at rest they add up to the weight, downward
  // (within 2 %: the settle's energy criterion leaves the pile rocking a little).
  const auto& bottom_load = t.sim().plane_load(0);
  const auto& top_load = t.sim().plane_load(1);
  const auto& mould_load = t.sim().cylinder_load(0);
  INFO("weight " << weight << " N; axial loads: bottom " << bottom_load.force.z() << " N, top "
                 << top_load.force.z() << " N, mould " << mould_load.force.z()
                 << " N; the mould's radial load " << radial << " N");
  REQUIRE(radial > 0);
  // The summary's axial stress, over the platen's area, is the bottom platen's share.
  CHECK(bottom - top_load.force.z() - mould_load.force.z() == Approx(weight).margin(0.02 * weight));
  // Coulomb at each wall contact: the friction is at most 0.1 of its normal force.
  CHECK(std::abs(mould_load.force.z()) <= 0.1 * radial * 1.001);
  // Table 1 again for the rest of the test: glass-glass 0.5 and 0.01, glass-plate 0.1 and 0.01.
  const auto& table = t.sim().materials();
  CHECK(table.pair(0, 0).static_friction == 0.5);
  CHECK(table.pair(0, 0).rolling_friction == 0.01);
  CHECK(table.pair(0, 2).static_friction == 0.1);
  CHECK(table.pair(0, 2).rolling_friction == 0.01);
}

TEST_CASE("consolidated specimen: a pour at lowered friction packs the bulk denser") {
  triaxial::triaxial_protocol<confinement::radial_body_force> loose(small_specimen(1));
  loose.consolidate();
  triaxial::triaxial_protocol<confinement::radial_body_force> dense(small_specimen(0.1));
  dense.consolidate();
  INFO("bulk " << loose.summary().bulk_packing_fraction << " at Table 1's friction, "
               << dense.summary().bulk_packing_fraction << " at a tenth of it");
  // At the paper's size 0.57-0.58 at Table 1's friction against 0.60 at 0.35 of it
  // (docs/triaxial.md, "Packing"); here, in a mould 6.7 diameters across, 0.59 against 0.63 at a
  // tenth of it.
  CHECK(dense.summary().bulk_packing_fraction > loose.summary().bulk_packing_fraction + 0.02);
  CHECK(dense.summary().initial_height < loose.summary().initial_height);
}
