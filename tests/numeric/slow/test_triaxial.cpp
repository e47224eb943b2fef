// SPDX-License-Identifier: MIT
// A small triaxial test end to end (about 100 beads of 3 mm in a 12 mm membrane of 900
// particles), checked against physics rather than against itself: the confinement reaches P and
// the specimen equilibrium, the deviatoric load is positive and rises at the start of shearing,
// the recorded platen force equals the Hertz forces of the particles touching the platen
// (recomputed here from eq. 1 and 3), and every grain stays inside the membrane.
#include <granulartriax/confinement/confinement.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace granulartriax;

namespace {
using paper_protocol = triaxial::triaxial_protocol<confinement::radial_body_force>;
}

namespace {

triaxial::triaxial_params small_test() {
  triaxial::triaxial_params p;
  p.specimen.mould_radius = 6e-3;
  p.specimen.amount = 20e-3;
  p.specimen.seed = 3;
  p.youngs_scale = 0.01;
  p.pour = {.energy_ratio = 1e-4, .min_time = 0.05, .max_time = 1.0, .check_every = 200};
  p.ramp_time = 0.05;
  p.hold_time = 0.01;
  p.max_hold_time = 0.5;
  p.rate_scale = 120;  // 10 mm/s
  p.stroke = 1e-3;
  p.records_per_stage = 50;
  p.snapshot_strokes = {};
  p.threads = 1;
  return p;
}

/// Normal force of a sphere on a plane from eq. 1 and 3 of the paper, written out here:
/// F = 4/3 E* sqrt(R d) d - 2 sqrt(5/6) beta sqrt(S_n m) v_n, S_n = 2 E* sqrt(R d),
/// beta = ln e / sqrt(ln^2 e + pi^2), E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2).
real hertz_plane_force(real radius, real overlap, real mass, real approach_speed, const material::material& a,
                       const material::material& b, real restitution) {
  const real e_star = 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                           (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  const real root = std::sqrt(radius * overlap);
  const real s_n = 2 * e_star * root;
  const real ln_e = std::log(restitution);
  const real beta = ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  return 4.0 / 3.0 * e_star * root * overlap -
         2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(s_n * mass) * approach_speed;
}

}  // namespace

TEST_CASE("a small triaxial test confines to P, reaches equilibrium and shears under P") {
  const triaxial::triaxial_params p = small_test();
  paper_protocol t(p);
  t.consolidate();
  INFO("grains " << t.summary().grains << ", h0 " << t.summary().initial_height);
  REQUIRE(t.summary().grains > 60);
  REQUIRE(t.summary().packing_fraction > 0.4);
  REQUIRE(t.summary().packing_fraction < 0.64);
  t.build_membrane();
  REQUIRE(t.summary().membrane_particles > 500);
  t.confine();  // throws convergence_error without equilibrium

  const auto& rows = t.rows();
  REQUIRE(!rows.empty());
  const triaxial::record_row& end_of_confine = rows.back();
  CHECK(end_of_confine.applied_pressure == Approx(p.pressure));
  CHECK(end_of_confine.unbalanced_force_ratio <= p.equilibrium_ratio);
  // Isotropic: the axial stress on the top platen equals P (the servo's tolerance, 2 %).
  CHECK(end_of_confine.top_force / t.area() == Approx(p.pressure).epsilon(0.02));
  // The bottom platen carries the same plus the specimen's weight (and the membrane's part).
  CHECK(end_of_confine.bottom_force > end_of_confine.top_force * 0.98);

  // The record's peak overlap covers the steps since the row before, this one included: at
  // least the worst overlap of the present positions, found here over all pairs and the platens
  // (no cylinder is left after the mould is taken away); and below the fault bound.
  {
    const auto& s = t.sim().particles();
    REQUIRE(t.sim().cylinders() == 0);
    real worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        const real gap = (s.position(i) - s.position(j)).norm() - s.radius[i] - s.radius[j];
        if (gap < 0) worst = std::max(worst, -gap / std::min(s.radius[i], s.radius[j]));
      }
      for (std::size_t w = 0; w < t.sim().planes(); ++w)
        worst = std::max(worst, (s.radius[i] - t.sim().plane(w).distance(s.position(i))) / s.radius[i]);
    }
    INFO("worst overlap now " << worst << ", the row's peak " << end_of_confine.peak_overlap_ratio);
    REQUIRE(worst > 0);
    CHECK(end_of_confine.peak_overlap_ratio >= worst * (1 - 1e-9));
    CHECK(end_of_confine.peak_overlap_ratio < 0.2);  // simulation_params::max_overlap
    CHECK(t.summary().peak_overlap_ratio >= end_of_confine.peak_overlap_ratio);
  }

  // The free membrane is in equilibrium: the grains pushing it out balance the body force, the
  // bonds and the membrane's own contacts (its inertia is the residual); and the body force is
  // eq. 6-8 written out here: F = (h/h0) (r_t/r_s) F_c / N_p on each free particle, F_c = P 2 pi
  // r_0 h0 (r_0 the specimen's surface, r_s = r_0 + r_m the membrane centres), N_p all of them.
  {
    const triaxial::membrane_balance b = t.membrane_force_balance();
    INFO("grain contacts " << b.contact_outward << " N, confinement " << b.confinement_inward << " N, bonds "
                           << b.bond_inward << " N, membrane self-contacts " << b.self_contact_inward
                           << " N, rings " << b.ring_contact_outward << " N; " << b.free_particles
                           << " free, " << b.ring_particles << " clamped");
    REQUIRE(b.free_particles > 0);
    CHECK(std::abs(b.residual()) < 0.01 * b.contact_outward);
    const auto& s = t.sim().particles();
    real rho = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if ((s.groups[i] & storage::group_membrane) && !(s.groups[i] & storage::group_fixed))
        rho += std::hypot(s.position.x[i] - p.specimen.centre_x, s.position.y[i] - p.specimen.centre_y);
    const real h = t.sim().plane(paper_protocol::top_platen).point.z() -
                   t.sim().plane(paper_protocol::bottom_platen).point.z();
    const real r0 = std::sqrt(t.area() / std::numbers::pi_v<real>), rs = r0 + p.membrane_particle_radius;
    const real n_p = static_cast<real>(b.free_particles + b.ring_particles);
    CHECK(b.confinement_inward ==
          Approx(p.pressure * 2 * std::numbers::pi_v<real> * r0 * h * rho / (rs * n_p)).epsilon(1e-9));
  }

  // The recorded platen force is the sum of the Hertz forces of what touches the platen.
  {
    const auto& s = t.sim().particles();
    const auto& top = t.sim().plane(paper_protocol::top_platen);
    const auto& mats = t.materials();
    real sum = 0;
    std::size_t touching = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const real overlap = s.radius[i] - (top.point.z() - s.position.z[i]);
      if (overlap <= 0) continue;
      ++touching;
      const material::material_id m = s.material[i];
      const real restitution = 0.5;  // glass-plate and membrane-plate pairs (Table 1)
      // Approach speed of the particle towards the platen (the platen moves too).
      const real v_n = s.velocity.z[i] - top.velocity.z();
      sum += hertz_plane_force(s.radius[i], overlap, s.mass(i), v_n, mats.table[m],
                               mats.table[mats.loading_plate], restitution);
    }
    INFO(touching << " particles touch the top platen");
    REQUIRE(touching > 5);
    // The kernel saw the velocities half a kick earlier; at equilibrium the damping part is tiny.
    CHECK(t.sim().plane_load(paper_protocol::top_platen).force.z() == Approx(sum).epsilon(0.01));
  }

  // The lattice held together under the pressure: every bond shorter than twice its rest length.
  // The gap such a bond leaves between two membrane particles, d - 2 r_m <= 1 mm, is a third of
  // the grain diameter (3 mm), so no grain can pass. Single bonds do stretch by half where the
  // membrane sinks into a surface void between beads of this small, loose specimen (about 100
  // beads): 1.5 times at the end of confinement, 1.6 times during shear, depending on the
  // realisation. The bond formation radius, 1.5 (r_i + r_j), is no bound for them.
  {
    const auto& s = t.sim().particles();
    REQUIRE(t.bonds().size() == t.summary().bonds);
    real stretch_sum = 0, worst = 0;
    for (std::size_t b = 0; b < t.bonds().size(); ++b) {
      const index_t i = t.bonds().i(b), j = t.bonds().j(b);
      const real stretch = (s.position(i) - s.position(j)).norm() / t.bonds().rest_length(b);
      stretch_sum += stretch;
      worst = std::max(worst, stretch);
    }
    INFO("longest bond " << worst << " times its rest length, mean "
                         << stretch_sum / static_cast<real>(t.bonds().size()));
    CHECK(worst < 2.0);
  }

  t.shear();
  std::vector<triaxial::record_row> shear;
  for (const auto& r : rows)
    if (r.at == triaxial::stage::shear) shear.push_back(r);
  REQUIRE(shear.size() >= 20);
  // The first row is the start of shearing: q about 0 (isotropic); then positive and rising.
  CHECK(std::abs(shear.front().deviatoric_stress) < 0.05 * p.pressure);
  CHECK(shear.back().stroke == Approx(p.stroke).epsilon(0.01));
  CHECK(shear.back().inertial_number < 1e-3);
  // The confinement held at P through the shear.
  for (const auto& r : shear) CHECK(r.applied_pressure == Approx(p.pressure));

  // No grain outside the membrane: every grain centre lies inside the outermost membrane particle.
  const auto& s = t.sim().particles();

  real outer = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.groups[i] & storage::group_membrane)
      outer = std::max(outer, std::hypot(s.position.x[i], s.position.y[i]));
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.groups[i] & storage::group_glass) REQUIRE(std::hypot(s.position.x[i], s.position.y[i]) < outer);
}

TEST_CASE("over three realisations of the small triaxial test the deviatoric load rises") {
  // In a 96-grain specimen the load drops by half at a slip now and then, and a realisation may
  // carry next to nothing for the first third of the stroke (seed 3 does: its load stays within
  // 0.2 N of zero until 0.3 mm). The mean over seeds 3, 4 and 5, row by row, is the
  // specimen's response: over the first 1 % of axial strain (0.2 mm of stroke) its least-squares
  // slope against the stroke is positive and its mean over the second half of that range above
  // zero, and at the end of the stroke it carries more than 0.2 P A.
  std::vector<std::vector<triaxial::record_row>> runs;
  real area = 0, pressure = 0;
  for (unsigned seed : {3u, 4u, 5u}) {
    triaxial::triaxial_params p = small_test();
    p.specimen.seed = seed;
    paper_protocol t(p);
    t.run();
    std::vector<triaxial::record_row> shear;
    for (const auto& r : t.rows())
      if (r.at == triaxial::stage::shear) shear.push_back(r);
    REQUIRE(shear.size() >= 20);
    INFO("seed " << seed << ": " << shear.back().deviatoric_load << " N at the end of the stroke");
    CHECK(shear.back().deviatoric_load > 0.1 * p.pressure * t.area());  // each carries load
    runs.push_back(shear);
    area = t.area();
    pressure = p.pressure;
  }
  std::size_t rows = runs[0].size();
  for (const auto& r : runs) rows = std::min(rows, r.size());
  std::vector<real> stroke(rows, 0), load(rows, 0);
  for (std::size_t k = 0; k < rows; ++k) {
    for (const auto& r : runs) {
      stroke[k] += r[k].stroke / static_cast<real>(runs.size());
      load[k] += r[k].deviatoric_load / static_cast<real>(runs.size());
    }
  }
  const std::size_t early = rows / 5;
  real ms = 0, mq = 0;
  for (std::size_t k = 0; k <= early; ++k) {
    ms += stroke[k];
    mq += load[k];
  }
  ms /= static_cast<real>(early + 1);
  mq /= static_cast<real>(early + 1);
  real sq = 0, ss = 0, later = 0;
  for (std::size_t k = 0; k <= early; ++k) {
    sq += (stroke[k] - ms) * (load[k] - mq);
    ss += (stroke[k] - ms) * (stroke[k] - ms);
  }
  for (std::size_t k = early / 2; k <= early; ++k) later += load[k];
  later /= static_cast<real>(early - early / 2 + 1);
  INFO("mean slope " << sq / ss << " N/m, mean load " << later << " N over rows " << early / 2 << "-" << early
                     << ", at the end " << load.back() << " N");
  CHECK(sq / ss > 0);
  CHECK(later > 0);
  CHECK(load.back() > 0.2 * pressure * area);
}

TEST_CASE("a grain that leaves the membrane stops the run, naming the grain and the step") {
  triaxial::triaxial_params p = small_test();
  paper_protocol t(p);
  t.consolidate();
  t.build_membrane();
  auto& s = t.sim().particles();
  std::size_t grain = 0;
  while (!(s.groups[grain] & storage::group_glass)) ++grain;
  s.position.x[grain] = 0.02;  // far outside the 6.5 mm membrane
  try {
    t.check_leaks();
    FAIL("no leak reported");
  } catch (const instability_error& e) {
    const std::string what = e.what();
    CHECK(what.find("grain " + std::to_string(s.id[grain])) != std::string::npos);
    CHECK(what.find("at step") != std::string::npos);
  }
}

TEST_CASE("the small triaxial test confines with the follower pressure and with the servo cylinder too") {
  auto check = [&]<class Confinement>(std::type_identity<Confinement>, const char* name) {
    const triaxial::triaxial_params p = small_test();
    triaxial::triaxial_protocol<Confinement> t(p);
    t.consolidate();
    t.build_membrane();
    t.confine();
    const triaxial::record_row& r = t.rows().back();
    INFO(name << ": applied " << r.applied_pressure << " Pa, axial " << r.top_force / t.area() << " Pa");
    // The servo reports the pressure its wall measures; the follower pressure the ramped target.
    CHECK(r.applied_pressure == Approx(p.pressure).epsilon(0.02));
    CHECK(r.top_force / t.area() == Approx(p.pressure).epsilon(0.02));
    CHECK(r.unbalanced_force_ratio <= p.equilibrium_ratio);
    const triaxial::membrane_balance b = t.membrane_force_balance();
    INFO("grain contacts " << b.contact_outward << " N, confinement " << b.confinement_inward << " N, bonds "
                           << b.bond_inward << " N, membrane self-contacts " << b.self_contact_inward
                           << " N");
    CHECK(b.confinement_inward > 0);
    CHECK(std::abs(b.residual()) < 0.01 * b.contact_outward);
  };
  check(std::type_identity<confinement::follower_pressure>{}, "follower_pressure");
  check(std::type_identity<confinement::servo_cylinder>{}, "servo_cylinder");
}
